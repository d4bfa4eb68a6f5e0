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

#if EDGE_RING
// The edge ring (analytic antialiasing): instead of the mesh, a band along the capsule's outline
// on screen, from half a pixel inside to half a pixel outside it and a margin, so that only the
// partly covered pixels and a few more get fragments. a_unit is (cos, sin) of the sample's angle
// around its end's cap on screen and (z) 0 on the band's inner edge, 1 on its outer; a_end the
// end (0 or 1), or for a sample on a side where along the axis it is. Each sample's point is
// found on the screen line from there, where the coverage ramp (actor.frag) reaches that edge.
uniform float u_ring_step;  // radians between a cap's samples
uniform vec2 u_viewport;    // the image, pixels

// The signed distance (metres, at the ray's closest approach to the axis) of the eye ray through
// pixel position `px` outside the round cone widened by `widen` pixel footprints.
float RingGap(vec2 px, float widen) {
    vec3 dir = PixelRay(px);
    float t, s;
    float gap = RaySegmentGap(u_eye, dir, i_start.xyz, i_end.xyz, t, s);
    float footprint = u_pixel_per_m * t * dot(dir, u_view_forward);
    return gap - mix(i_start.w, i_end.w, s) - widen * footprint;
}

// How far along `dir` (pixels) from `origin` (on the capsule's axis on screen) the widened round
// cone's outline is: the outer edge (widen > 0) errs outward and the inner inward (0 where the
// capsule is thinner than the inner edge's widening takes away). The gap grows along the line
// (the renderer keeps capsules seen end-on, where it need not, to the mesh's edges).
float RingReach(vec2 origin, vec2 dir, float widen, float most) {
    if (RingGap(origin, widen) >= 0.0) return 0.0;
    float inside = 0.0, outside = most;
    for (int i = 0; i < 16; ++i) {
        float mid = 0.5 * (inside + outside);
        if (RingGap(origin + mid * dir, widen) < 0.0) inside = mid; else outside = mid;
    }
    return widen > 0.0 ? outside : inside;
}

vec2 WindowOf(vec4 clip) { return (clip.xy / clip.w * 0.5 + 0.5) * u_viewport; }

void main() {
    v_start = i_start;
    v_end = i_end;
    v_color = i_color;
    v_opacity = i_extra.x;
    v_index = i_extra.y;
    v_start_color = i_start_color;
    // The renderer draws rings only for the capsules whose edges are the ring's (StageCapsules).
    vec4 clip_a = u_view_proj * vec4(i_start.xyz, 1.0);
    vec4 clip_b = u_view_proj * vec4(i_end.xyz, 1.0);
    vec2 a = WindowOf(clip_a), b = WindowOf(clip_b);
    float len = length(b - a);
    vec2 along = len > 1e-3 ? (b - a) / len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    // The end's cap turns the other way round; a side sample (a_end between 0 and 1, a_unit.x 0)
    // searches straight across from its point on the axis.
    bool end_cap = a_end > 0.999;
    vec2 origin = mix(a, b, a_end);
    vec2 dir = end_cap ? a_unit.x * along - a_unit.y * across
                       : -a_unit.x * along + a_unit.y * across;
    float radius_px = max(i_start.w / (u_pixel_per_m * clip_a.w),
                          i_end.w / (u_pixel_per_m * clip_b.w));
    // The band's edges are chords between samples: the outer one lies inside the true outline by
    // up to the sag of a circle of the capsule's radius (an off-centre sphere's ellipse a quarter
    // wider) over a step, and of the cone's lean on the sides.
    float lean = ConeLean(i_start, i_end);
    float sag = 1.25 * radius_px * (1.0 - cos(0.5 * u_ring_step) + 1.0 - sqrt(1.0 - lean * lean));
    float widen = a_unit.z > 0.5 ? 0.75 + sag : -0.75;
    float reach = RingReach(origin, dir, widen, len + 2.5 * radius_px + 8.0);
    vec3 ray = PixelRay(origin + reach * dir);
    float t, s;
    RaySegmentGap(u_eye, ray, i_start.xyz, i_end.xyz, t, s);
    v_world = u_eye + t * ray;
    gl_Position = u_view_proj * vec4(v_world, 1.0);
    gl_Position.z = EdgeDepth(v_world) * gl_Position.w;
}
#else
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
#endif
