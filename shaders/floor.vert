// A floor quad on y = 0 from its four (x, z) corners in triangle-strip order: the whole floor
// for the background, or the part where shadows can fall for each frame.
uniform mat4 u_view_proj;
uniform vec2 u_floor_corners[4];

out vec3 v_world;

void main() {
    vec2 corner = u_floor_corners[gl_VertexID];
    v_world = vec3(corner.x, 0.0, corner.y);
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
