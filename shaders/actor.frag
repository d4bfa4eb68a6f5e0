// Ray-traced round-cone surface on the mesh's fragments (capsule.glsl): exact position and
// normal for lighting, and (analytic antialiasing) the pixel's exact coverage of the capsule.
//
// ACTOR_PASS (a #define: one program per pass) says which fragments this program keeps:
//  0 every fragment, shaded opaque, at its true depth (hardware multisampling: the mesh's own
//    edges are the antialiased silhouette);
//  1 the pixels the capsule covers fully, at the true surface's depth, with stencil 1, into
//    the main depth and the winner target: the index of the capsule whose surface is nearest,
//    not whose coarse mesh is (where two capsules cross, their meshes' depths would pick the
//    winner by facet, a stair-stepped crease); actor_deferred.frag then shades each covered
//    pixel once, as its winner;
//  2 the partly covered pixels, alpha = coverage, blended over them (with EDGE_RING the fragments
//    come from a band along each outline on screen, actor.vert, not from the mesh): tested LESS
//    before the shader runs at a depth (actor.vert) behind the capsule's surface where it covers
//    a pixel fully, and in front of it where it covers one partly, so that pass 1's depths reject
//    its interior; then against that true depth itself (u_winner_depth, the same buffer: this pass
//    writes no depth), with ties to the winner (capsules sharing a joint's sphere);
//  3 a ghost's colour over its pass-4 depth, alpha = coverage x opacity, tested LEQUAL first;
//  4 a ghost's depth wherever it covers at least half a pixel (or half what it can): its
//    nearest surface there is the one pass 3 blends, so where ghost capsules overlap (a trail's
//    segments at their joints, even at their edges) a pixel takes one layer, not two; a fainter
//    edge in front of another ghost still lets it show through.
// Passes 2 and 3 write no depth (an uncovered fragment has alpha 0 and blends to exactly what
// was there), so llvmpipe depth tests them before they run: on llvmpipe a discard or a branch
// saves no work, only a test before the shader does.
#if ACTOR_PASS == 2 || ACTOR_PASS == 3
layout(early_fragment_tests) in;
#endif
in vec3 v_world;
flat in vec4 v_start;    // xyz start (m), w its radius (m)
flat in vec4 v_end;      // xyz end (m), w its radius (m)
flat in vec4 v_color;
flat in float v_opacity;  // 1 solid; < 1 ghosts, blended with destination alpha kept
flat in vec4 v_start_color;  // rgb near the start, a: blend length (m; 0 none)
flat in float v_index;       // this instance's index in the instance buffer
#if ACTOR_PASS == 1
out uint o_winner;
#else
#if ACTOR_PASS == 2
// The main depth as the winner pass left it: the true surfaces' at the covered pixels, the
// background's elsewhere.
uniform sampler2D u_winner_depth;
#if EDGE_RING
// The winner pass's capsule index at each pixel (0xFFFF: none).
uniform usampler2D u_winner;
#endif
// Window depths closer than this (four steps of the 24-bit depth buffer) tie.
const float kTieDepth = 4.0 / 16777216.0;
#endif
out vec4 o_color;
#endif

uniform mat4 u_view_proj;
uniform vec3 u_view_forward;
uniform float u_pixel_per_m;  // 0: coverage is 1 inside the capsule, 0 outside (no ramp)

// The window depth of world point `p` (passes 0 and 1 write their surface's).
float WindowDepth(vec3 p) {
    vec4 clip = u_view_proj * vec4(p, 1.0);
    return clip.z / clip.w * 0.5 + 0.5;
}

void main() {
#if EDGE_RING
    // From the pixel itself, so that the result does not depend on the ring's triangles.
    vec3 dir = PixelRay(gl_FragCoord.xy);
#else
    vec3 dir = normalize(v_world - u_eye);
#endif
    float t, s;
    float gap = RaySegmentGap(u_eye, dir, v_start.xyz, v_end.xyz, t, s);
    float coverage = 1.0;
#if ACTOR_PASS >= 1
    // A box filter across a straight edge: the pixel's footprint at the closest approach,
    // against the radius there (a round cone's taper is gentle: its edge is near that circle).
    float footprint = u_pixel_per_m * t * dot(dir, u_view_forward);
    float radius = mix(v_start.w, v_end.w, s);
    coverage = footprint > 0.0 ? clamp((radius - gap) / footprint + 0.5, 0.0, 1.0)
                               : float(gap < radius);
#if ACTOR_PASS == 1
    if (coverage < 1.0) discard;
#elif ACTOR_PASS == 2 && !EDGE_RING
    // A capsule that covers the pixel and is nearest is its winner, shaded already.
    if (coverage >= 1.0) discard;
#elif ACTOR_PASS == 4
    // Half of what this capsule can cover at most: a tube thinner than a pixel (a distant
    // trail) never covers all of one.
    float most = footprint > 0.0 ? min(1.0, 2.0 * radius / footprint) : 1.0;
    if (coverage < 0.5 * most) discard;
#endif
#endif
#if ACTOR_PASS == 4
    o_color = vec4(0.0);
#else
    vec3 n;
    vec3 p = RoundConeSurface(dir, v_start, v_end, t, s, n);
#if ACTOR_PASS == 1
    gl_FragDepth = WindowDepth(p);
    o_winner = uint(v_index);
#else
#if ACTOR_PASS == 0
    gl_FragDepth = WindowDepth(p);
#elif ACTOR_PASS == 2
    // The test before the shader was conservative; an edge behind the covered pixel's true
    // surface (a neck's outline under the head) must not blend over it, nor one that only
    // ties with it within kTieDepth (its winner's own sphere, drawn by another bone).
    if (WindowDepth(p) >= texelFetch(u_winner_depth, ivec2(gl_FragCoord.xy), 0).r - kTieDepth) {
        discard;
    }
#if EDGE_RING
    // Nor over its own covered pixel (shaded already), told by the winner's index: the ring's ray
    // (from the pixel) differs from the winner pass's (from the mesh) in its last bits, and where
    // the surface is steep their depths by more than a tie. So its coverage may be 1 where the
    // winner pass's fell just short; such a pixel has another winner or none, and is drawn here
    // (the mesh's edges, on the winner pass's triangles, discard coverage 1 instead).
    if (texelFetch(u_winner, ivec2(gl_FragCoord.xy), 0).r == uint(v_index)) discard;
#endif
#endif
    o_color = vec4(ShadeRoundCone(p, n, v_start, v_end, v_color, v_start_color),
                   v_opacity * coverage);
#endif
#endif
}
