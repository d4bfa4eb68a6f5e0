// The sky behind everything. SKY_MODE 0: analytic (a zenith-to-horizon gradient below which the
// ground colour fades in, and a sun disc with a soft glow; no textures, a handful of instructions
// per pixel). 1: an equirectangular panorama (longitude along x from -z through +x, latitude
// along y, top row straight up). 2: a cubemap of six faces. Image skies hold linear light. The
// mode is compiled in (the renderer defines it), not a uniform: see Build in renderer.cpp.
// This pixel's point on the far plane relative to the eye (homogeneous; xyz along its view
// direction): the renderer gives the sky the view's rotation alone (SkyInverseViewProjection),
// so a camera that moves without turning sees the same sky, pixel for pixel.
noperspective in vec4 v_far_point;
out vec4 o_color;

uniform vec3 u_sun_dir;
uniform vec3 u_zenith_color;
uniform vec3 u_horizon_color;
uniform vec3 u_ground_color;
uniform vec3 u_sun_disc_color;
#if SKY_MODE == 1
uniform sampler2D u_sky_panorama;
#elif SKY_MODE == 2
uniform samplerCube u_sky_cube;
#endif

const float kPi = 3.14159265358979;

void main() {
    // No division by w: with the view's rotation alone its w is 1 / far everywhere (the inverse
    // projection's last row), positive, and made of two entries that nearly cancel, which the
    // renderer's 16-bit rounding of the matrix would take to 0 beyond a far plane of 4 km.
    vec3 dir = normalize(v_far_point.xyz);
#if SKY_MODE == 1
    vec2 uv = vec2(atan(dir.x, -dir.z) / (2.0 * kPi) + 0.5, acos(clamp(dir.y, -1.0, 1.0)) / kPi);
    o_color = vec4(textureLod(u_sky_panorama, uv, 0.0).rgb, 1.0);
#elif SKY_MODE == 2
    o_color = vec4(texture(u_sky_cube, dir).rgb, 1.0);
#else
    float up = dir.y;
    vec3 sky = mix(u_horizon_color, u_zenith_color, pow(clamp(up, 0.0, 1.0), 0.6));
    // Below the horizon only the far floor's edge shows, and the floor fades into the horizon
    // colour there: the ground colour comes in only well below, so the edge does not show.
    vec3 below = mix(u_horizon_color, u_ground_color, smoothstep(0.1, 0.4, -up));
    vec3 color = up >= 0.0 ? sky : below;
    float cos_sun = dot(dir, u_sun_dir);
    float glow = max(cos_sun, 0.0);  // glow^64 by squaring: six multiplies, not a pow
    glow *= glow;
    glow *= glow;
    glow *= glow;
    glow *= glow;
    glow *= glow;
    glow *= glow;
    color += u_sun_disc_color * (smoothstep(0.9995, 0.9998, cos_sun) * 8.0 + glow * 0.25);
    o_color = vec4(color, 1.0);
#endif
}
