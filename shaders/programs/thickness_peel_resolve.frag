#version 430 core
// Depth peeling, resolve (full screen): walk the PEEL_LAYERS peeled crossings in order
// (thickness/layers.glsl). R: thickness; G: how many layers this pixel had.
#include "thickness/layers.glsl"
#ifndef PEEL_LAYERS
#error "PEEL_LAYERS (number of peeled layers) must be defined by the planner"
#endif
uniform sampler2D u_layers[PEEL_LAYERS];
uniform float u_start_inside;
out vec2 frag_thickness;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec3 state = vec3(0.0, u_start_inside, 0.0);
    float layers = 0.0;
    for (int i = 0; i < PEEL_LAYERS; ++i) {
        float crossing = texelFetch(u_layers[i], p, 0).r;
        layers += crossing != 0.0 ? 1.0 : 0.0;
        state = thickness_crossing(state, crossing);
    }
    frag_thickness = vec2(state.x, layers);
}
