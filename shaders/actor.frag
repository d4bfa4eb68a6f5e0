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
#if ACTOR_PASS == 2 || ACTOR_PASS == 3
// Passes 2 and 3 test depth themselves, against a copy of pass 1's (the true surfaces' depths).
uniform sampler2D u_solid_depth;
#endif
in vec3 v_world;
flat in vec4 v_start;    // xyz start (m), w its radius (m)
flat in vec4 v_end;      // xyz end (m), w its radius (m)
flat in vec4 v_color;
flat in float v_opacity;  // 1 solid; < 1 ghosts, blended with destination alpha kept
flat in vec4 v_start_color;  // rgb near the start, a: blend length (m; 0 none)
out vec4 o_color;

uniform mat4 u_view_proj;
uniform vec3 u_view_forward;
uniform float u_pixel_per_m;  // 0: coverage is 1 inside the capsule, 0 outside (no ramp)

// The window depth of world point `p`: every pass writes its surface's true depth, so the
// nearest surface wins each pixel, not the nearest of the coarse meshes around them.
float WindowDepth(vec3 p) {
    vec4 clip = u_view_proj * vec4(p, 1.0);
    return clip.z / clip.w * 0.5 + 0.5;
}

void main() {
    vec3 dir = normalize(v_world - u_eye);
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
#if ACTOR_PASS <= 2
    if (coverage < 1.0) discard;
#elif ACTOR_PASS == 3
    if (coverage >= 1.0 || coverage <= 0.0) discard;  // interiors are passes 1-2's
#else
    if (coverage <= 0.0) discard;
#endif
#endif
    precise float t_hit;
    vec3 n;
    if (!RoundConeHit(u_eye, dir, v_start, v_end, t_hit, n)) {
        // The pixel's centre just misses: light it as the grazing point nearest its ray.
        t_hit = t;
        n = normalize(u_eye + t * dir - mix(v_start.xyz, v_end.xyz, s));
    }
    precise vec3 p = u_eye + t_hit * dir;
    float depth = WindowDepth(p);
#if ACTOR_PASS == 2 || ACTOR_PASS == 3
    // Pass 1 left the nearest covered surface's depth (24-bit): pass 2 shades its own winner
    // (within a depth step), pass 3 blends only in front of it.
    float solid = texelFetch(u_solid_depth, ivec2(gl_FragCoord.xy), 0).r;
#if ACTOR_PASS == 2
    if (abs(depth - solid) > 1.5 / 16777215.0) discard;
#else
    if (depth >= solid) discard;
#endif
#else
    gl_FragDepth = depth;
#endif
#if ACTOR_PASS == 1
    o_color = vec4(0.0);
    return;
#endif
    // The colour of the part this one starts from, blended to its own past the joint sphere.
    vec3 axis = v_end.xyz - v_start.xyz;
    float along = dot(p - v_start.xyz, axis) * inversesqrt(max(dot(axis, axis), 1e-12));
    float own = v_start_color.a > 0.0
                    ? smoothstep(0.3 * v_start.w, 0.3 * v_start.w + v_start_color.a, along)
                    : 1.0;
    vec3 albedo = mix(v_start_color.rgb, v_color.rgb, own);
    o_color = vec4(Shade(albedo, p, n, 48.0, v_color.a), v_opacity * coverage);
}
