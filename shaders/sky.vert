// A full-screen triangle at the far plane; the depth test (LEQUAL) leaves only uncovered pixels.
// Each corner's point on the far plane, homogeneous: it is linear in screen space, so
// interpolated without perspective it gives every pixel's far point for one division. In world
// space for the deferred shading; relative to the eye for the sky (u_inv_view_proj then lacks
// the view's translation).
uniform mat4 u_inv_view_proj;
noperspective out vec4 v_far_point;
void main() {
    vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
    v_far_point = u_inv_view_proj * vec4(p, 1.0, 1.0);
    gl_Position = vec4(p, 1.0, 1.0);
}
