// A floor quad on y = 0: u_floor_half_extent metres each way (x, z) around u_floor_center. The
// whole floor for the background, or the part under the shadow map for each frame.
uniform mat4 u_view_proj;
uniform vec2 u_floor_center;
uniform vec2 u_floor_half_extent;

out vec3 v_world;

void main() {
    vec2 corner = vec2((gl_VertexID & 1) == 0 ? -1.0 : 1.0, (gl_VertexID & 2) == 0 ? -1.0 : 1.0);
    v_world = vec3(u_floor_center.x + corner.x * u_floor_half_extent.x, 0.0,
                   u_floor_center.y + corner.y * u_floor_half_extent.y);
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
