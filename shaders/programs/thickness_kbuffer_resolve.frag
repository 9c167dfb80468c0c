#version 430 core
// k-buffer thickness, resolve (full screen): walk the pixel's sorted crossings
// (thickness/layers.glsl). R: thickness; G: fragments seen (more than KBUFFER_K: layers lost).
#include "common/camera.glsl"
#include "thickness/kbuffer.glsl"
#include "thickness/layers.glsl"
uniform float u_start_inside;
out vec2 frag_thickness;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    uint pixel = uint(p.y) * uint(u_resolution.x) + uint(p.x);
    uint base = pixel * uint(KBUFFER_K);
    vec3 state = vec3(0.0, u_start_inside, 0.0);
    for (int i = 0; i < KBUFFER_K; ++i) {
        uint key = kbuffer_slots[base + uint(i)];
        if (key == KBUFFER_EMPTY) break;
        state = thickness_crossing(state, kbuffer_crossing(key));
    }
    frag_thickness = vec2(state.x, float(kbuffer_count[pixel]));
}
