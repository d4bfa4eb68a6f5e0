// Shading of the fully covered pixels, once each: the winner pass (actor.frag, ACTOR_PASS 2)
// left in u_winner the index of the capsule whose true surface is nearest at each pixel, and
// the stencil marks the covered pixels (tested before this shader runs). Drawn as one
// screen triangle (sky.vert), scissored to the actors' rectangle.
layout(early_fragment_tests) in;
noperspective in vec4 v_far_point;  // this pixel's point on the far plane (world, homogeneous)
out vec4 o_color;

// The renderer's instance buffer (renderer.cpp's Instance), std430.
struct CapsuleInstance {
    vec4 start;        // xyz start (m), w its radius (m)
    vec4 end;          // xyz end (m), w its radius (m)
    vec4 color;        // linear albedo, a: specular strength
    vec4 start_color;  // rgb near the start, a: blend length (m; 0 none)
    vec4 extra;        // x opacity, y this instance's index
};
layout(std430, binding = 0) readonly buffer Capsules {
    CapsuleInstance u_capsules[];
};
uniform usampler2D u_winner;

void main() {
    CapsuleInstance c = u_capsules[texelFetch(u_winner, ivec2(gl_FragCoord.xy), 0).r];
    vec3 dir = normalize(v_far_point.xyz / v_far_point.w - u_eye);
    float t, s;
    RaySegmentGap(u_eye, dir, c.start.xyz, c.end.xyz, t, s);
    vec3 n;
    vec3 p = RoundConeSurface(dir, c.start, c.end, t, s, n);
    o_color = vec4(ShadeRoundCone(p, n, c.start, c.end, c.color, c.start_color), 1.0);
}
