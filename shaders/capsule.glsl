// Shared by actor.vert and shadow.vert: places a vertex of the unit capsule mesh. The mesh is a
// unit sphere split at z = 0; each vertex belongs to the end its hemisphere faces (a_end: 0 =
// start, 1 = end) and is moved there, so a capsule of any length keeps round ends and exact
// normals. A sphere is a capsule whose ends coincide. Returns the world position; `normal`
// receives the unit normal.
vec3 CapsuleVertex(vec3 unit, float end, vec4 start_radius, vec3 end_point, out vec3 normal) {
    vec3 axis = end_point - start_radius.xyz;
    float len = length(axis);
    vec3 w = len > 1e-6 ? axis / len : vec3(0.0, 1.0, 0.0);
    vec3 helper = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(helper, w));
    vec3 v = cross(w, u);
    normal = u * unit.x + v * unit.y + w * unit.z;
    return mix(start_radius.xyz, end_point, end) + normal * start_radius.w;
}
