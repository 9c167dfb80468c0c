// The k-buffer storage (Bavoil et al. 2007) as shader storage buffers: KBUFFER_K sorted slots
// per pixel and a fragment count. One geometry pass inserts every fragment with a chain of
// atomicMin: each slot keeps the smaller key and the larger one moves on, so the slots hold the
// K nearest crossings in order whatever order fragments arrive in (lock-free read-modify-write,
// the hazard the original k-buffer had). Needs GL 4.3. Fragment shaders only.
#include "common/camera.glsl"
#include "thickness/kbuffer_key.glsl"
#ifndef KBUFFER_K
#error "KBUFFER_K (crossings kept per pixel) must be defined by the planner"
#endif
layout(std430, binding = 0) buffer KBufferSlots { uint kbuffer_slots[]; };
layout(std430, binding = 1) buffer KBufferCount { uint kbuffer_count[]; };

void kbuffer_insert(float t, bool front) {
    ivec2 p = ivec2(gl_FragCoord.xy);
    uint pixel = uint(p.y) * uint(u_resolution.x) + uint(p.x);
    atomicAdd(kbuffer_count[pixel], 1u);
    uint key = (floatBitsToUint(t) & 0xFFFFFFFEu) | (front ? 0u : 1u);
    uint base = pixel * uint(KBUFFER_K);
    for (int i = 0; i < KBUFFER_K; ++i) {
        uint old = atomicMin(kbuffer_slots[base + uint(i)], key);
        if (old == KBUFFER_EMPTY) return;
        key = max(key, old);
    }
}
