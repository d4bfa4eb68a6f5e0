// A procedural checker (1 m squares in two tones), box-filtered by its screen footprint so it
// never aliases, or a mipmapped texture (FLOOR_TEXTURED), fading into the sky's horizon colour
// with distance so the floor has no edge. The floor's normal is +y everywhere, so its lighting
// is two constants from the CPU: the factor in sunlight and the factor in shadow (hemisphere
// ambient only). That keeps the pass that covers most of the frame cheap: no pow, no
// normalisation. The FLOOR_SHADOWED variant, drawn just where the casters' shadows and
// occlusion can reach, reads them from the floor light map (floor_light.frag): one bilinear
// lookup for the sun's visibility and the sky's.
in vec3 v_world;
out vec4 o_color;

uniform vec3 u_floor_color_a;
uniform vec3 u_floor_color_b;
uniform vec3 u_horizon_color;
uniform vec3 u_floor_lit;      // ambient + sun * max(dot(up, sun), 0)
uniform vec3 u_floor_shadow;   // ambient
uniform float u_fade_start;    // metres from the eye
uniform float u_fade_end;
#if FLOOR_SHADOWED
uniform sampler2D u_floor_light;    // r: sun visibility, a: ambient visibility
uniform vec2 u_floor_light_origin;  // floor (x, z) at the map's texel (0, 0) corner (m)
uniform float u_floor_light_scale;  // 1 / the floor metres the whole map spans
#endif
#if FLOOR_TEXTURED
uniform sampler2D u_floor_texture;  // sRGB texture (sampled as linear), mipmapped
uniform float u_floor_tile;         // metres per repeat
#endif

float FilteredChecker(vec2 p) {
    vec2 w = max(fwidth(p), vec2(1e-4));
    // Integral of the square wave over the footprint (analytic box filter).
    vec2 i = 2.0 * (abs(fract((p - 0.5 * w) * 0.5) - 0.5) - abs(fract((p + 0.5 * w) * 0.5) - 0.5)) / w;
    return 0.5 - 0.5 * i.x * i.y;
}

void main() {
#if FLOOR_TEXTURED
    vec3 albedo = texture(u_floor_texture, v_world.xz / u_floor_tile).rgb;
#else
    vec3 albedo = mix(u_floor_color_a, u_floor_color_b, FilteredChecker(v_world.xz));
#endif
#if FLOOR_SHADOWED
    vec4 light = texture(u_floor_light, (v_world.xz - u_floor_light_origin) * u_floor_light_scale);
    vec3 lit = albedo * (u_floor_shadow * light.a + (u_floor_lit - u_floor_shadow) * light.r);
#else
    vec3 lit = albedo * u_floor_lit;
#endif
    vec3 d = u_eye - v_world;
    float fade = smoothstep(u_fade_start * u_fade_start, u_fade_end * u_fade_end, dot(d, d));
    o_color = vec4(mix(lit, u_horizon_color, fade), 1.0);
}
