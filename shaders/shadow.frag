// The exact round cone along the sun's (parallel) ray through the fragment: round shadows from the
// coarse mesh, at the true surface's depth.
in vec3 v_world;
flat in vec4 v_start;
flat in vec4 v_end;

uniform mat4 u_view_proj;  // world -> light clip space (orthographic)
uniform vec3 u_light_dir;  // unit direction the light travels (world)

void main() {
    float t;
    vec3 n;
    if (!RoundConeHit(v_world, u_light_dir, v_start, v_end, t, n)) discard;
    gl_FragDepth = (u_view_proj * vec4(v_world + t * u_light_dir, 1.0)).z * 0.5 + 0.5;
}
