// Depth of the casters (actors, ball) from the sun, with the actor mesh and instancing.
layout(location = 0) in vec3 a_unit;
layout(location = 1) in float a_end;
layout(location = 2) in vec4 i_start;
layout(location = 3) in vec4 i_end;

uniform mat4 u_view_proj;

out vec3 v_world;
flat out vec4 v_start;
flat out vec4 v_end;

void main() {
    vec3 normal;
    v_world = CapsuleVertex(a_unit, a_end, i_start, i_end, 0.0, normal);
    v_start = i_start;
    v_end = i_end;
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
