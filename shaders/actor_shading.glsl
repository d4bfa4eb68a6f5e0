// The lit surface of a round cone (capsule.glsl) along an eye ray, shared by the actor passes
// and the deferred shading of covered pixels (actor_deferred.frag). Included after
// capsule.glsl and common.glsl.

// Where the eye ray u_eye + t * dir (dir unit) meets the round cone; `normal` receives the unit
// normal there. `t_gap` and `s_gap` are the ray's closest approach to the axis (RaySegmentGap):
// where the pixel's centre just misses, the grazing point nearest its ray stands for the surface.
vec3 RoundConeSurface(vec3 dir, vec4 start, vec4 end, float t_gap, float s_gap, out vec3 normal) {
    float t_hit;
    if (!RoundConeHit(u_eye, dir, start, end, t_hit, normal)) {
        t_hit = t_gap;
        normal = normalize(u_eye + t_gap * dir - mix(start.xyz, end.xyz, s_gap));
    }
    return u_eye + t_hit * dir;
}

// The lit colour of surface point `p` with normal `n` of a round cone whose colour is `color`
// (rgb, a: specular strength), near its start `start_color` (rgb, a: the blend's length in
// metres, 0: none; see scene::Capsule).
vec3 ShadeRoundCone(vec3 p, vec3 n, vec4 start, vec4 end, vec4 color, vec4 start_color) {
    vec3 axis = end.xyz - start.xyz;
    float along = dot(p - start.xyz, axis) * inversesqrt(max(dot(axis, axis), 1e-12));
    float own = start_color.a > 0.0 ? smoothstep(0.3 * start.w, 0.3 * start.w + start_color.a, along)
                                    : 1.0;
    return Shade(mix(start_color.rgb, color.rgb, own), p, n, 48.0, color.a);
}
