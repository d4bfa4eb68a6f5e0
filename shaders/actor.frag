// Ray-traced capsule surface on the mesh's fragments: exact position and normal for lighting,
// and (analytic antialiasing) the pixel's exact coverage of the capsule.
//
// ACTOR_PASS (a #define: one program per pass) says which fragments this program keeps:
//  0 every fragment, shaded opaque (hardware multisampling: the mesh's own edges are the
//    antialiased silhouette);
//  1 the pixels the capsule covers fully, depth only (no colour): the nearest covered capsule
//    wins each pixel;
//  2 shading of what pass 1 left, tested EQUAL before the shader runs: each visible pixel is
//    shaded once, whatever the overdraw (a fragment of another capsule whose mesh has the same
//    depth there, as meshes sharing a vertex do, is discarded unless it covers the pixel too);
//  3 the partly covered pixels, alpha = coverage, blended over passes 1-2 and tested LESS
//    before the shader runs (the interiors pass 1 wrote have the same depth and fail);
//  4 a ghost's colour over its pass-1 depth, alpha = coverage x opacity, tested LEQUAL first.
// Passes 2-4 write no depth, so testing before the shader gives what testing after would.
// Passes 3 and 4 discard nothing: an uncovered fragment has alpha 0 and blends to exactly what
// was there, and a shader with no discard is one llvmpipe can depth test before it runs.
#if ACTOR_PASS >= 2
layout(early_fragment_tests) in;
#endif
in vec3 v_world;
flat in vec4 v_start;
flat in vec4 v_end;  // w: opacity (1 solid; < 1 ghosts, blended with destination alpha kept)
flat in vec4 v_color;
out vec4 o_color;

uniform vec3 u_view_forward;
uniform float u_pixel_per_m;  // 0: coverage is 1 inside the capsule, 0 outside (no ramp)

void main() {
    vec3 dir = normalize(v_world - u_eye);
    float t, s;
    float gap = RaySegmentGap(u_eye, dir, v_start.xyz, v_end.xyz, t, s);
    float coverage = 1.0;
#if ACTOR_PASS >= 1
    // A box filter across a straight edge: the pixel's footprint at the closest approach.
    float footprint = u_pixel_per_m * t * dot(dir, u_view_forward);
    coverage = footprint > 0.0 ? clamp((v_start.w - gap) / footprint + 0.5, 0.0, 1.0)
                               : float(gap < v_start.w);
#if ACTOR_PASS <= 2
    if (coverage < 1.0) discard;
#endif
#endif
#if ACTOR_PASS == 1
    o_color = vec4(0.0);
    return;
#endif
    float t_hit;
    vec3 n;
    if (!CapsuleHit(u_eye, dir, v_start, v_end.xyz, t_hit, n)) {
        // The pixel's centre just misses: light it as the grazing point nearest its ray.
        t_hit = t;
        n = normalize(u_eye + t * dir - mix(v_start.xyz, v_end.xyz, s));
    }
    vec3 p = u_eye + t_hit * dir;
    o_color = vec4(Shade(v_color.rgb, p, n, 48.0, v_color.a), v_end.w * coverage);
}
