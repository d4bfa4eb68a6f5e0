// Depth of the casters (actors, ball) from the sun, with the shadow mesh and instancing.
layout(location = 0) in vec3 a_unit;
layout(location = 1) in float a_end;
layout(location = 2) in vec4 i_start;
layout(location = 3) in vec4 i_end;

uniform mat4 u_view_proj;

void main() {
    vec3 normal;
    gl_Position = u_view_proj * vec4(CapsuleVertex(a_unit, a_end, i_start, i_end, 0.0, normal), 1.0);
}
