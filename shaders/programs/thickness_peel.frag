#version 430 core
// Depth peeling (Everitt 2001), one layer: the nearest crossing beyond the previous layer's
// t + epsilon, with the linear depth t / far written as the fragment depth (depth LESS).
// Output: the signed crossing, -t for a front face, +t for a back face (0 where none).
// PEEL_FIRST_LAYER: the first layer has no previous layer.
#include "common/camera.glsl"
in vec3 v_world;
#ifndef PEEL_FIRST_LAYER
uniform sampler2D u_previous;
uniform float u_peel_epsilon;
#endif
out float frag_crossing;
void main() {
    float t = distance(v_world, u_eye);
#ifndef PEEL_FIRST_LAYER
    float previous = texelFetch(u_previous, ivec2(gl_FragCoord.xy), 0).r;
    if (previous == 0.0 || t <= abs(previous) + u_peel_epsilon) discard;
#endif
    gl_FragDepth = clamp(t / u_far, 0.0, 1.0);
    frag_crossing = gl_FrontFacing ? -t : t;
}
