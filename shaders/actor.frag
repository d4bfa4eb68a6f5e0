// Ray-traced capsule surface on the mesh's fragments: exact position and normal for lighting,
// and (analytic antialiasing) the pixel's exact coverage of the capsule.
in vec3 v_world;
flat in vec4 v_start;
flat in vec4 v_end;  // w: opacity (1 solid; < 1 ghosts, blended with destination alpha kept)
flat in vec4 v_color;
out vec4 o_color;

uniform vec3 u_view_forward;
uniform float u_pixel_per_m;  // 0: coverage is 1 inside the capsule, 0 outside (no ramp)
// 0: every fragment, opaque (hardware multisampling: the mesh's own edges are antialiased).
// 1: only pixels the capsule covers fully; opaque, depth written.
// 2: only partly covered pixels; alpha = coverage (blended over what pass 1 left).
// 3: every covered pixel; alpha = coverage x opacity (a ghost's colour over its depth pass).
uniform int u_coverage_pass;

void main() {
    vec3 dir = normalize(v_world - u_eye);
    float t, s;
    float gap = RaySegmentGap(u_eye, dir, v_start.xyz, v_end.xyz, t, s);
    float coverage = 1.0;
    if (u_coverage_pass != 0) {
        // A box filter across a straight edge: the pixel's footprint at the closest approach.
        float footprint = u_pixel_per_m * t * dot(dir, u_view_forward);
        coverage = footprint > 0.0 ? clamp((v_start.w - gap) / footprint + 0.5, 0.0, 1.0)
                                   : float(gap < v_start.w);
        if (coverage <= 0.0 || (u_coverage_pass == 1 && coverage < 1.0) ||
            (u_coverage_pass == 2 && coverage >= 1.0)) {
            discard;
        }
    }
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
