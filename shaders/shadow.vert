// Depth of the casters (actors, ball) from the sun, with the actor mesh and instancing.
layout(location = 0) in vec3 a_unit;
layout(location = 1) in float a_end;
layout(location = 2) in vec4 i_start;
layout(location = 3) in vec4 i_end;

uniform mat4 u_view_proj;

void main() {
    vec3 axis = i_end.xyz - i_start.xyz;
    float len = length(axis);
    vec3 w = len > 1e-6 ? axis / len : vec3(0.0, 1.0, 0.0);
    vec3 helper = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(helper, w));
    vec3 v = cross(w, u);
    vec3 n = u * a_unit.x + v * a_unit.y + w * a_unit.z;
    vec3 p = mix(i_start.xyz, i_end.xyz, a_end) + n * i_start.w;
    gl_Position = u_view_proj * vec4(p, 1.0);
}
