in vec3 v_world;
in vec3 v_normal;
in vec4 v_color;
in float v_opacity;  // 1 for solid actors; < 1 for ghosts (blended, destination alpha kept)
out vec4 o_color;

void main() {
    vec3 n = normalize(v_normal);
    o_color = vec4(Shade(v_color.rgb, v_world, n, 48.0, v_color.a), v_opacity);
}
