// k-buffer sort keys (Bavoil et al. 2007, "Multi-Fragment Effects on the GPU using the
// k-Buffer", with 32-bit atomics): key = float bits of t > 0 (monotonic for positive floats)
// with the lowest mantissa bit replaced by the facing (0 front, 1 back), so atomicMin sorts
// crossings by distance and a front face before a back face at the same t.
const uint KBUFFER_EMPTY = 0xFFFFFFFFu;

// Signed crossing of a key: -t front, +t back, 0 for an empty slot (see thickness/layers.glsl).
float kbuffer_crossing(uint key) {
    if (key == KBUFFER_EMPTY) return 0.0;
    float t = uintBitsToFloat(key & 0xFFFFFFFEu);
    return (key & 1u) == 0u ? -t : t;
}
