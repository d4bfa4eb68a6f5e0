// Capsules (bones) and spheres (joints, ball) in one instanced draw. The mesh only brings
// fragments; actor.frag finds the exact surface (see capsule.glsl).
layout(location = 0) in vec3 a_unit;      // unit-sphere position = normal
layout(location = 1) in float a_end;
layout(location = 2) in vec4 i_start;     // xyz start (m), w its radius (m)
layout(location = 3) in vec4 i_end;       // xyz end (m), w its radius (m)
layout(location = 4) in vec4 i_color;     // linear albedo, a: specular strength
layout(location = 5) in vec2 i_extra;     // x opacity (1 solid; < 1 ghosts), y instance index
layout(location = 6) in vec4 i_start_color;  // rgb near the start, a: blend length (m; 0 none)

uniform mat4 u_view_proj;
uniform vec3 u_eye;
uniform vec3 u_view_forward;  // unit view direction (world)
uniform float u_pixel_per_m;  // one pixel's height (m) at 1 m view depth; 0: no coverage ramp

out vec3 v_world;
flat out vec4 v_start;  // as i_start
flat out vec4 v_end;    // as i_end
flat out vec4 v_color;
flat out float v_opacity;
flat out float v_index;
flat out vec4 v_start_color;

// The coverage passes draw the same triangles twice and rely on equal depths.
invariant gl_Position;

void main() {
    // Widened by one pixel, so that every pixel the coverage ramp reaches gets a fragment.
    vec3 center = mix(i_start.xyz, i_end.xyz, a_end);
    float pixel_m = u_pixel_per_m * max(dot(center - u_eye, u_view_forward), 1e-3);
    vec3 normal;
    v_world = CapsuleVertex(a_unit, a_end, i_start, i_end, pixel_m, normal);
    v_start = i_start;
    v_end = i_end;
    v_color = i_color;
    v_opacity = i_extra.x;
    v_index = i_extra.y;
    v_start_color = i_start_color;
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
