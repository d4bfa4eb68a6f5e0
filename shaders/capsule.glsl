// Capsule geometry shared by the actor and shadow programs (both stages). A capsule here is a
// round cone: the union of the spheres centred along the segment start..end whose radius goes
// linearly from the start's to the end's (equal radii: a plain capsule; coinciding ends: a
// sphere). Its surface is the two end spheres joined by a cone tangent to both. Units are
// metres. Bones sharing a joint share its radius, so their end spheres coincide there and the
// limb's surface runs on smoothly through the joint.
//
// The mesh is a coarse unit sphere split at z = 0; each vertex belongs to the end its
// hemisphere faces (end: 0 = start, 1 = end) and is moved there, scaled by that end's radius.
// The mesh only has to cover the round cone: the fragment shaders find the exact surface from
// the ray (RoundConeHit) and the pixel's coverage from the ray's gap to the axis
// (RaySegmentGap), so silhouettes are round and normals exact whatever the tessellation.
// The inscribed mesh reaches in to u_mesh_inflate^-1 of the radius between its vertices, so
// its vertices are pushed out to radius * u_mesh_inflate (the renderer computes it from the
// tessellation), and further by 1 / cos(lean) where the cone leans (a cone's cross-section at
// an end sphere's centre is wider than the sphere by that factor).
uniform float u_mesh_inflate;

// sin of the cone's lean: (start radius - end radius) / length; the renderer keeps the radii
// within half the length of each other, so it stays within [-0.5, 0.5].
float ConeLean(vec4 start_radius, vec4 end_radius) {
    float len = length(end_radius.xyz - start_radius.xyz);
    return len > 1e-6 ? clamp((start_radius.w - end_radius.w) / len, -0.5, 0.5) : 0.0;
}

// Places a mesh vertex; `normal` receives its unit direction from the axis. `extra_m` widens
// the round cone further (metres, e.g. one pixel's footprint for the coverage ramp).
vec3 CapsuleVertex(vec3 unit, float end, vec4 start_radius, vec4 end_radius, float extra_m,
                   out vec3 normal) {
    vec3 axis = end_radius.xyz - start_radius.xyz;
    float len = length(axis);
    vec3 w = len > 1e-6 ? axis / len : vec3(0.0, 1.0, 0.0);
    vec3 helper = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(helper, w));
    vec3 v = cross(w, u);
    normal = u * unit.x + v * unit.y + w * unit.z;
    float lean = ConeLean(start_radius, end_radius);
    float radius = mix(start_radius.w, end_radius.w, end) * inversesqrt(1.0 - lean * lean);
    return mix(start_radius.xyz, end_radius.xyz, end) + normal * (radius * u_mesh_inflate + extra_m);
}

// Closest approach of the ray origin + t * dir (dir unit) to the segment a..b: returns the
// distance between them; `t` and `s` (0..1 along the segment) receive where it happens.
float RaySegmentGap(vec3 origin, vec3 dir, vec3 a, vec3 b, out float t, out float s) {
    vec3 axis = b - a;
    vec3 from_a = origin - a;
    float axis_dir = dot(axis, dir);
    float axis_len2 = dot(axis, axis);
    float dir_from = dot(dir, from_a);
    float denom = axis_len2 - axis_dir * axis_dir;  // |axis|^2 sin^2(angle), >= 0
    s = denom > 1e-12 ? clamp((dot(axis, from_a) - axis_dir * dir_from) / denom, 0.0, 1.0)
                      : (axis_len2 > 1e-12 ? clamp(dot(axis, from_a) / axis_len2, 0.0, 1.0) : 0.0);
    // For a fixed s the nearest ray point is exact, and the gap is convex in s, so clamping s
    // first gives the true minimum.
    t = s * axis_dir - dir_from;
    return length(from_a + t * dir - s * axis);
}

// Where the ray origin + t * dir (dir unit) first meets the sphere at `centre` of `radius`,
// from outside: t, or a negative number when it misses.
float SphereEntry(vec3 origin, vec3 dir, vec3 centre, float radius) {
    vec3 from_c = origin - centre;
    float b = dot(dir, from_c);
    float disc = b * b - (dot(from_c, from_c) - radius * radius);
    return disc < 0.0 ? -1.0 : -b - sqrt(disc);
}

// Where the line origin + t * dir (dir unit) first meets the round cone (the origin is outside
// it); false if it misses. `normal` receives the unit surface normal there.
//
// With w the unit axis, x = (p - a).w the distance along it, rho the distance from it and
// sin(phi) = ConeLean, the cone tangent to both end spheres is x sin(phi) + rho cos(phi) = r_a,
// its part between the tangent circles being where u = x cos(phi) - rho sin(phi) is in
// [0, |b - a| cos(phi)], on the nappe where r_a - x sin(phi) >= 0. Squared, that is a quadric in
// t; (-B - sqrt(B^2 - A C)) / A is where the line enters its inside for either sign of A. A ray
// that meets no part of the cone's side enters by an end sphere, and then by the nearer one.
bool RoundConeHit(vec3 origin, vec3 dir, vec4 start_radius, vec4 end_radius, out float t,
                  out vec3 normal) {
    vec3 a = start_radius.xyz;
    vec3 b = end_radius.xyz;
    float ra = start_radius.w;
    t = 0.0;
    normal = vec3(0.0, 1.0, 0.0);
    float len = length(b - a);
    if (len > 1e-6) {
        vec3 w = (b - a) / len;
        float sin_phi = ConeLean(start_radius, end_radius);
        float cos2 = 1.0 - sin_phi * sin_phi;
        vec3 from_a = origin - a;
        float x0 = dot(from_a, w);
        float xd = dot(dir, w);
        vec3 q0 = from_a - x0 * w;  // the parts across the axis
        vec3 qd = dir - xd * w;
        float e0 = ra - x0 * sin_phi;
        float e1 = -xd * sin_phi;
        float qa = cos2 * dot(qd, qd) - e1 * e1;
        float qb = cos2 * dot(q0, qd) - e0 * e1;
        float qc = cos2 * dot(q0, q0) - e0 * e0;
        float disc = qb * qb - qa * qc;
        if (disc >= 0.0 && abs(qa) > 1e-9) {
            float t_side = (-qb - sqrt(disc)) / qa;
            vec3 q = q0 + t_side * qd;
            float rho = length(q);
            float x = x0 + t_side * xd;
            float cos_phi = sqrt(cos2);
            float u = x * cos_phi - rho * sin_phi;
            if (e0 + e1 * t_side >= 0.0 && u >= 0.0 && u <= len * cos_phi && rho > 1e-9) {
                t = t_side;
                normal = sin_phi * w + cos_phi * (q / rho);
                return true;
            }
        }
    }
    float ta = SphereEntry(origin, dir, a, ra);
    float tb = len > 1e-6 ? SphereEntry(origin, dir, b, end_radius.w) : -1.0;
    bool use_a = ta >= 0.0 && (tb < 0.0 || ta <= tb);
    if (!use_a && tb < 0.0) return false;
    t = use_a ? ta : tb;
    normal = (origin + t * dir - (use_a ? a : b)) / (use_a ? ra : end_radius.w);
    return true;
}

// The eye ray through a window position: its direction is u_pixel_ray * (x, y, 1), x and y in
// pixels (a pixel's centre at + 0.5), the view's rotation and projection inverted (the renderer's
// PixelRayMatrix): the same bits whatever triangles brought the fragment.
uniform mat3 u_pixel_ray;

vec3 PixelRay(vec2 px) { return normalize(u_pixel_ray * vec3(px, 1.0)); }
