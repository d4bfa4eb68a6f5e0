// Capsules (bones) and spheres (joints, ball) in one instanced draw (see capsule.glsl).
layout(location = 0) in vec3 a_unit;      // unit-sphere position = normal
layout(location = 1) in float a_end;
layout(location = 2) in vec4 i_start;     // xyz start (m), w radius (m)
layout(location = 3) in vec4 i_end;       // xyz end (m), w opacity
layout(location = 4) in vec4 i_color;     // linear albedo, a: specular strength

uniform mat4 u_view_proj;

out vec3 v_world;
out vec3 v_normal;
out vec4 v_color;
out float v_opacity;

void main() {
    v_world = CapsuleVertex(a_unit, a_end, i_start, i_end.xyz, v_normal);
    v_color = i_color;
    v_opacity = i_end.w;
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
