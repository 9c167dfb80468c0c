#version 430 core
// Depth peeling, resolve (full screen): walk the PEEL_LAYERS peeled crossings in order
// (thickness/layers.glsl). R: thickness; G: how many layers this pixel had.
// More layers than a fragment shader has texture units (GL_MAX_TEXTURE_IMAGE_UNITS, 16 guaranteed)
// are walked in chunks: PEEL_CHUNK_OUT writes the walk's state (d, layers, count, t) to an RGBA32F
// target, PEEL_CHUNK_IN continues from it (float32 state, so the result is the same bits).
#include "thickness/layers.glsl"
#ifndef PEEL_LAYERS
#error "PEEL_LAYERS (number of peeled layers) must be defined by the planner"
#endif
uniform sampler2D u_layers[PEEL_LAYERS];
uniform float u_start_inside;
#if defined(PEEL_CHUNK_IN)
uniform sampler2D u_state;
#endif
#if defined(PEEL_CHUNK_IN) || defined(PEEL_CHUNK_OUT)
out vec4 frag_thickness;
#else
out vec2 frag_thickness;
#endif
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
#if defined(PEEL_CHUNK_IN)
    vec4 saved = texelFetch(u_state, p, 0);
    vec3 state = vec3(saved.x, saved.z, saved.w);
    float layers = saved.y;
#else
    vec3 state = vec3(0.0, u_start_inside, 0.0);
    float layers = 0.0;
#endif
    for (int i = 0; i < PEEL_LAYERS; ++i) {
        float crossing = texelFetch(u_layers[i], p, 0).r;
        layers += crossing != 0.0 ? 1.0 : 0.0;
        state = thickness_crossing(state, crossing);
    }
#if defined(PEEL_CHUNK_IN) || defined(PEEL_CHUNK_OUT)
    frag_thickness = vec4(state.x, layers, state.y, state.z);
#else
    frag_thickness = vec2(state.x, layers);
#endif
}
