// Capsule geometry shared by the actor and shadow programs (both stages). A capsule is the set
// of points within `radius` of the segment start..end; a sphere is a capsule whose ends
// coincide. Units are metres.
//
// The mesh is a coarse unit sphere split at z = 0; each vertex belongs to the end its
// hemisphere faces (end: 0 = start, 1 = end) and is moved there. The mesh only has to cover
// the capsule: the fragment shaders find the exact surface from the ray (CapsuleHit) and the
// pixel's coverage from the ray's gap to the axis (RaySegmentGap), so silhouettes are round and
// normals exact whatever the tessellation.
// The inscribed mesh reaches in to u_mesh_inflate^-1 of the radius between its vertices, so
// its vertices are pushed out to radius * u_mesh_inflate (the renderer computes it from the
// tessellation).
uniform float u_mesh_inflate;

// Places a mesh vertex; `normal` receives its unit direction from the axis. `extra_m` widens
// the capsule further (metres, e.g. one pixel's footprint for the coverage ramp).
vec3 CapsuleVertex(vec3 unit, float end, vec4 start_radius, vec3 end_point, float extra_m,
                   out vec3 normal) {
    vec3 axis = end_point - start_radius.xyz;
    float len = length(axis);
    vec3 w = len > 1e-6 ? axis / len : vec3(0.0, 1.0, 0.0);
    vec3 helper = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(helper, w));
    vec3 v = cross(w, u);
    normal = u * unit.x + v * unit.y + w * unit.z;
    return mix(start_radius.xyz, end_point, end) +
           normal * (start_radius.w * u_mesh_inflate + extra_m);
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

// Where the line origin + t * dir (dir unit) first meets the capsule (the smaller root; the
// origin is outside it); false if it misses. `normal` receives the unit surface normal there.
bool CapsuleHit(vec3 origin, vec3 dir, vec4 start_radius, vec3 end_point, out float t,
                out vec3 normal) {
    vec3 a = start_radius.xyz;
    float r = start_radius.w;
    vec3 axis = end_point - a;
    float axis_len2 = dot(axis, axis);
    t = 0.0;
    normal = vec3(0.0, 1.0, 0.0);
    // The cylinder body first (when the capsule has one): |(p - a) x axis|^2 = r^2 |axis|^2.
    if (axis_len2 > 1e-12) {
        vec3 from_a = origin - a;
        float axis_dir = dot(axis, dir);
        float axis_from = dot(axis, from_a);
        float qa = axis_len2 - axis_dir * axis_dir;
        float qb = axis_len2 * dot(dir, from_a) - axis_from * axis_dir;
        float qc = axis_len2 * dot(from_a, from_a) - axis_from * axis_from - r * r * axis_len2;
        float disc = qb * qb - qa * qc;
        if (disc < 0.0) return false;  // the ray passes wider than the body: misses the caps too
        if (qa > 1e-12) {
            float t_body = (-qb - sqrt(disc)) / qa;
            float along = axis_from + t_body * axis_dir;  // (hit - a) . axis
            if (along > 0.0 && along < axis_len2) {
                t = t_body;
                vec3 p = from_a + t * dir;
                normal = (p - axis * (along / axis_len2)) / r;
                return true;
            }
            // Past the body's ends: the hit, if any, is on the cap at that end.
            if (along >= axis_len2) a = end_point;
        } else if (axis_dir < 0.0) {
            a = end_point;  // along the axis, from beyond the end: the end cap is met first
        }
    }
    // A sphere (a cap, or a capsule whose ends coincide).
    vec3 from_c = origin - a;
    float b = dot(dir, from_c);
    float disc = b * b - (dot(from_c, from_c) - r * r);
    if (disc < 0.0) return false;
    t = -b - sqrt(disc);
    normal = (from_c + t * dir) / r;
    return true;
}
