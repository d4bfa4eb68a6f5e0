// How much sun and sky one caster (a round cone, capsule.glsl) leaves a point of the floor, in
// closed form, so the floor's shadows are soft, exact in shape and free of any map's texels:
//  r: sun visibility. The sun is a disc of angular radius atan(u_sun_tan); seen across the ray
//     from the point toward the sun, at the caster's closest approach (distance t along the
//     ray), the sun spans +-t * u_sun_tan and the caster +-r about its axis, `gap` off the ray.
//     The fraction of that light interval the caster's interval covers is the occlusion (exact
//     for a long caster across the sun, eased by a smoothstep), so the penumbra widens with the
//     distance to the caster and a caster thinner than it never casts a full umbra.
//  a: ambient visibility. The caster as the sphere on its axis nearest the point: a sphere of
//     radius r at distance d, at angle theta from the floor's normal, hides cos(theta) r^2 / d^2
//     of the sky (its form factor), faded to 0 at u_ao_reach radii so its quad bounds it.
// The renderer multiplies the casters' results into the map, as for independent occluders: a
// point any caster hides fully stays dark, and where two penumbras overlap they darken each
// other (a minimum instead leaves light seams where the shadows of two limbs meet).
in vec2 v_floor;
flat in vec4 v_start;
flat in vec4 v_end;
out vec4 o_light;

uniform vec3 u_sun_dir;     // unit, toward the sun
uniform float u_sun_tan;    // tan of the sun's angular radius
uniform float u_ao_reach;   // radii within which a caster occludes the sky
uniform float u_ao_strength;

float SunOcclusion(vec3 p) {
    float t, s;
    float gap = RaySegmentGap(p, u_sun_dir, v_start.xyz, v_end.xyz, t, s);
    if (t <= 0.0) return 0.0;  // the caster is not between the point and the sun
    float r = mix(v_start.w, v_end.w, s);
    float w = max(t * u_sun_tan, 1e-5);
    float covered = clamp(min(w, gap + r) - max(-w, gap - r), 0.0, 2.0 * w) / (2.0 * w);
    return smoothstep(0.0, 1.0, covered);
}

float SkyOcclusion(vec3 p) {
    vec3 axis = v_end.xyz - v_start.xyz;
    float s = clamp(dot(p - v_start.xyz, axis) / max(dot(axis, axis), 1e-12), 0.0, 1.0);
    vec3 d = v_start.xyz + s * axis - p;
    float r = mix(v_start.w, v_end.w, s);
    float d2 = max(dot(d, d), r * r);
    float form = max(d.y, 0.0) * inversesqrt(d2) * r * r / d2;
    float fade = clamp(1.0 - d2 / (u_ao_reach * u_ao_reach * r * r), 0.0, 1.0);
    return min(form, 1.0) * fade * fade * u_ao_strength;
}

void main() {
    vec3 p = vec3(v_floor.x, 0.0, v_floor.y);
    o_light = vec4(vec3(1.0 - SunOcclusion(p)), 1.0 - SkyOcclusion(p));
}
