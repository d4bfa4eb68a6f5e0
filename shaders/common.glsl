// Shared by the lit programs. Linear lighting; the framebuffer encodes sRGB on write.
// Included by the renderer before each lit fragment shader.

uniform vec3 u_sun_dir;          // unit vector toward the sun (world)
uniform vec3 u_sun_color;        // linear radiance scale
uniform vec3 u_sky_color;        // hemisphere ambient from above (linear)
uniform vec3 u_ground_color;     // hemisphere ambient from below (linear)
uniform vec3 u_eye;              // camera position (world, metres)
uniform mat4 u_light_vp;         // world -> light clip space of the shadow map
uniform float u_shadow_texel;    // 1 / shadow map size
uniform float u_shadow_bias;     // depth bias in the map's depth units (a few mm)
uniform sampler2DShadow u_shadow_map;

// Fraction of sunlight reaching `p` (1 = lit). The map spans just the casters (with a margin
// left clear, so lookups clamped at its edge read "lit"); its depth range too, and a receiver
// beyond it (the floor) compares at depth 1 (fixed-point depth clamps), so it is shadowed
// wherever a caster was drawn. Callers only draw where shadows can fall (the renderer's floor
// decal) or need them (the casters themselves): no branch here, since llvmpipe would run the
// lookups under an untaken branch anyway.
// `ndl` is dot(n, sun): the normal offset against acne grows from 1 cm facing the sun to 3 cm
// at grazing light, where a map texel spans most depth.
float SunVisibility(vec3 p, vec3 n, float ndl) {
    vec4 lp = u_light_vp * vec4(p + n * (0.01 + 0.02 * (1.0 - ndl)), 1.0);
    vec3 uvz = lp.xyz / lp.w * 0.5 + 0.5;
    float z = uvz.z - u_shadow_bias;
#if defined(SHADOW_LOOKUPS) && SHADOW_LOOKUPS == 1
    // One (hardware 2x2 PCF): for the edges' partly covered pixels, blended by their coverage
    // over pixels shaded with four. On shoot.amc at 720p it saves 0.3 CPU-ms a frame, and 4 pixels
    // a frame move by more than 8 of 255 (the clip's frames 75.9 dB PSNR against four lookups).
    return texture(u_shadow_map, vec3(uvz.xy, z));
#else
    // Four bilinear-filtered comparisons (hardware 2x2 PCF each) on a rotated grid: a 4x4-texel
    // soft edge for four lookups.
    float s = 0.0;
    s += texture(u_shadow_map, vec3(uvz.xy + vec2(-0.7, -1.6) * u_shadow_texel, z));
    s += texture(u_shadow_map, vec3(uvz.xy + vec2(1.6, -0.7) * u_shadow_texel, z));
    s += texture(u_shadow_map, vec3(uvz.xy + vec2(0.7, 1.6) * u_shadow_texel, z));
    s += texture(u_shadow_map, vec3(uvz.xy + vec2(-1.6, 0.7) * u_shadow_texel, z));
    return s * 0.25;
#endif
}

// Blinn-Phong sun plus hemispherical ambient, all linear.
vec3 Shade(vec3 albedo, vec3 p, vec3 n, float shininess, float specular) {
    vec3 v = normalize(u_eye - p);
    float ndl = max(dot(n, u_sun_dir), 0.0);
    // Near the terminator the sun's own falloff shades the surface: the map's stair-stepped
    // edge of the surface shadowing itself fades out there.
    float visibility = ndl > 0.0 ? mix(1.0, SunVisibility(p, n, ndl), smoothstep(0.0, 0.25, ndl))
                                 : 0.0;
    vec3 h = normalize(u_sun_dir + v);
    float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), shininess) * specular : 0.0;
    vec3 ambient = mix(u_ground_color, u_sky_color, n.y * 0.5 + 0.5);
    return albedo * (ambient + u_sun_color * ndl * visibility) + u_sun_color * spec * visibility;
}
