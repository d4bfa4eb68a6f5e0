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

// The winner and edge passes must agree on each pixel's coverage (a pixel the winner pass takes
// as covered is not the edge pass's to blend, and one it leaves is): the same triangles, with
// the same positions to interpolate (without this the frames move).
invariant gl_Position;

#if ACTOR_PASS == 2
// The edge pass's depth (NDC) at this vertex, for the test before its shader against the
// winner pass's true depths: on this vertex's eye ray, in front of the closest approach to the
// axis by the chord of a ray two pixel footprints inside the surface, sqrt(r^2 - (r - 2 fp)^2)
// ~ 2 sqrt(r fp), lengthened by 1 / sin(the ray's angle to the axis) as a cylinder's is, at
// most the capsule's length. So it lies in front of the surface wherever the capsule covers a
// pixel partly (measured: a chord of one footprint is not enough; with two, four clips' frames
// equal those of the plain mesh depth), and behind it a few pixels inside its outline, where
// the winner pass's depth rejects the fragment before it is shaded.
float EdgeDepth(vec3 vertex) {
    vec3 dir = normalize(vertex - u_eye);
    float t, s;
    RaySegmentGap(u_eye, dir, i_start.xyz, i_end.xyz, t, s);
    vec3 axis = i_end.xyz - i_start.xyz;
    float len = length(axis);
    float sin_axis = len > 1e-6 ? length(cross(dir, axis / len)) : 1.0;
    float footprint = u_pixel_per_m * max(t * dot(dir, u_view_forward), 0.0);
    float radius = max(i_start.w, i_end.w);
    float chord = min(2.0 * sqrt(radius * footprint) / max(sin_axis, 1e-3), len + 2.0 * radius);
    vec4 clip = u_view_proj * vec4(u_eye + max(t - chord, 0.0) * dir, 1.0);
    return clip.w > 0.0 ? clamp(clip.z / clip.w, -1.0, 1.0) : -1.0;
}
#endif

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
#if ACTOR_PASS == 2
    // Only inside the depth range, so the same triangles are clipped.
    if (abs(gl_Position.z) <= gl_Position.w) gl_Position.z = EdgeDepth(v_world) * gl_Position.w;
#endif
}
