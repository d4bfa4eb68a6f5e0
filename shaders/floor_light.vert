// The floor light map (floor_light.frag): one quad per caster, the rectangle of the floor its
// shadow and occlusion can reach, drawn in the map's floor-aligned orthographic view.
layout(location = 2) in vec4 i_start;  // xyz start (m), w its radius (m)
layout(location = 3) in vec4 i_end;    // xyz end (m), w its radius (m)
layout(location = 7) in vec4 i_reach;  // the floor it reaches: x0, z0, x1, z1 (m)

uniform vec2 u_map_origin;  // floor (x, z) at the viewport's corner (m)
uniform vec2 u_map_size;    // floor metres the viewport spans along x and z

out vec2 v_floor;  // floor x, z (m)
flat out vec4 v_start;
flat out vec4 v_end;

void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    v_floor = mix(i_reach.xy, i_reach.zw, corner);
    v_start = i_start;
    v_end = i_end;
    gl_Position = vec4((v_floor - u_map_origin) / u_map_size * 2.0 - 1.0, 0.0, 1.0);
}
