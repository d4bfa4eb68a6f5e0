// Capsules (bones) and spheres (joints, ball) in one instanced draw. The mesh is a unit sphere
// split at z = 0; each vertex belongs to the end its hemisphere faces (a_end: 0 = start, 1 = end)
// and is moved there, so a capsule of any length keeps round ends and exact normals. A sphere is
// a capsule whose ends coincide.
layout(location = 0) in vec3 a_unit;      // unit-sphere position = normal
layout(location = 1) in float a_end;
layout(location = 2) in vec4 i_start;     // xyz start (m), w radius (m)
layout(location = 3) in vec4 i_end;       // xyz end (m)
layout(location = 4) in vec4 i_color;     // linear albedo, a: specular strength

uniform mat4 u_view_proj;

out vec3 v_world;
out vec3 v_normal;
out vec4 v_color;

void main() {
    vec3 axis = i_end.xyz - i_start.xyz;
    float len = length(axis);
    vec3 w = len > 1e-6 ? axis / len : vec3(0.0, 1.0, 0.0);
    vec3 helper = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(helper, w));
    vec3 v = cross(w, u);
    vec3 n = u * a_unit.x + v * a_unit.y + w * a_unit.z;
    vec3 base = mix(i_start.xyz, i_end.xyz, a_end);
    v_world = base + n * i_start.w;
    v_normal = n;
    v_color = i_color;
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
