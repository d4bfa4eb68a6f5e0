// Shading of the fully covered pixels, once each: the winner pass (actor.frag, ACTOR_PASS 1)
// left in u_winner the index of the capsule whose true surface is nearest at each pixel, and
// the stencil marks the covered pixels (tested before this shader runs). Drawn as one
// screen triangle (sky.vert), scissored to the actors' rectangle.
layout(early_fragment_tests) in;
noperspective in vec4 v_far_point;  // this pixel's point on the far plane (world, homogeneous)
out vec4 o_color;

// The renderer's instance buffer (renderer.cpp's Instance) as texels, five an instance: 0 start
// (xyz, w its radius; metres), 1 end (the same), 2 linear albedo (a: specular strength), 3 the
// colour near the start (a: blend length, metres; 0 none). Fetched as texels, the pass measured
// about 0.1 ms a frame cheaper at 720p than reading them from a storage buffer.
uniform samplerBuffer u_instance_texels;
uniform usampler2D u_winner;

void main() {
    int winner = int(texelFetch(u_winner, ivec2(gl_FragCoord.xy), 0).r);
    vec4 start = texelFetch(u_instance_texels, 5 * winner + 0);
    vec4 end = texelFetch(u_instance_texels, 5 * winner + 1);
    vec4 color = texelFetch(u_instance_texels, 5 * winner + 2);
    vec4 start_color = texelFetch(u_instance_texels, 5 * winner + 3);
    vec3 dir = normalize(v_far_point.xyz / v_far_point.w - u_eye);
    float t, s;
    RaySegmentGap(u_eye, dir, start.xyz, end.xyz, t, s);
    vec3 n;
    vec3 p = RoundConeSurface(dir, start, end, t, s, n);
    o_color = vec4(ShadeRoundCone(p, n, start, end, color, start_color), 1.0);
}
