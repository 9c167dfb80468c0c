#version 430 core
// Sort each pixel's linked list (programs/layered_capture.frag) into the layered depth image of
// multiple_refraction/layered.glsl: the LAYERED_LAYERS nearest crossings by eye distance, layer k
// = (outward normal, object row), component k % 4 of layer K + k / 4 = the signed distance (0:
// none). Insertion sort of at most LAYERED_LIST nodes per pixel, in a total order (layered_after).
// Then the media along the pixel's ray (nested dielectrics by priority, as the tracer): component
// m % 4 of layer K + ceil(K / 4) + m / 4 = the rank of the medium after the first m layers (m = 0:
// around the eye), -1 for the scene's air. Walking the layers from the eye, a front face enters
// its object's medium and a back face leaves it; an object whose first surface is a back face
// holds the eye. The medium is the highest rank held (an object inside another wins). Only with
// LAYERED_NESTED (the march reads the media only then: glfx/passes/multiple_refraction_layered.py).
layout(local_size_x = 8, local_size_y = 8) in;
#ifndef LAYERED_LAYERS
#error "LAYERED_LAYERS must be defined"
#endif
#ifndef LAYERED_LIST
#define LAYERED_LIST 256
#endif
layout(std430, binding = 0) readonly buffer LayeredHeads { uint layered_heads[]; };
layout(std430, binding = 1) readonly buffer LayeredNodes { vec4 layered_nodes[]; };
layout(rgba32f, binding = 0) writeonly uniform image2DArray u_layers_image;
uniform ivec2 u_size;
#ifndef LAYERED_ROWS
#error "LAYERED_ROWS (2 per scene object) must be defined"
#endif
uniform vec4 u_layered_objects[LAYERED_ROWS];    // [2k].y: object k's medium rank (-1: not glass)
const uint LAYERED_END = 0xFFFFFFFFu;

uvec2 layered_rank_bit(int rank) {
    return rank < 0 ? uvec2(0u) : rank < 32 ? uvec2(1u << uint(rank), 0u) : uvec2(0u, 1u << uint(rank - 32));
}
float layered_top_rank(uvec2 media) { return float(media.y != 0u ? 32 + findMSB(media.y) : findMSB(media.x)); }

// Sort order: eye distance, then (for equal distances) front before back, object row, normal, so
// that the result does not depend on the order fragments were appended in (deterministic output).
bool layered_after(float ca, vec4 da, float cb, vec4 db) {
    if (abs(ca) != abs(cb)) return abs(ca) > abs(cb);
    if (ca != cb) return ca > cb;
    if (da.w != db.w) return da.w > db.w;
    if (da.x != db.x) return da.x > db.x;
    if (da.y != db.y) return da.y > db.y;
    return da.z > db.z;
}
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, u_size))) return;
    float c[LAYERED_LAYERS];
    vec4 data[LAYERED_LAYERS];
    for (int k = 0; k < LAYERED_LAYERS; ++k) { c[k] = 0.0; data[k] = vec4(0.0); }
    int n = 0;
    uint node = layered_heads[uint(p.y) * uint(u_size.x) + uint(p.x)];
    for (int guard = 0; guard < LAYERED_LIST && node != LAYERED_END; ++guard) {
        vec4 a = layered_nodes[2u * node], b = layered_nodes[2u * node + 1u];
        node = floatBitsToUint(b.x);
        vec4 d = vec4(a.xyz, b.y);
        if (n == LAYERED_LAYERS && !layered_after(c[LAYERED_LAYERS - 1], data[LAYERED_LAYERS - 1], a.w, d)) continue;
        int j = min(n, LAYERED_LAYERS - 1);
        while (j > 0 && layered_after(c[j - 1], data[j - 1], a.w, d)) { c[j] = c[j - 1]; data[j] = data[j - 1]; --j; }
        c[j] = a.w;
        data[j] = d;
        n = min(n + 1, LAYERED_LAYERS);
    }
    // layers past a pixel's n are never read (the march reads the normal of a layer it found in
    // the distances), so they are not written
    for (int k = 0; k < n; ++k) imageStore(u_layers_image, ivec3(p, k), data[k]);
    for (int j = 0; j < (LAYERED_LAYERS + 3) / 4; ++j) {
        vec4 quad = vec4(0.0);
        for (int i = 0; i < 4 && 4 * j + i < LAYERED_LAYERS; ++i) quad[i] = c[4 * j + i];
        imageStore(u_layers_image, ivec3(p, LAYERED_LAYERS + j), quad);
    }
#ifdef LAYERED_NESTED
    uvec2 held = uvec2(0u), seen = uvec2(0u);
    for (int k = 0; k < n; ++k) {
        uvec2 bit = layered_rank_bit(int(u_layered_objects[2 * int(data[k].w + 0.5)].y));
        if ((seen & bit) == uvec2(0u) && c[k] > 0.0) held |= bit;       // first met from inside
        seen |= bit;
    }
    float media[LAYERED_LAYERS + 1];
    media[0] = layered_top_rank(held);
    for (int k = 0; k < LAYERED_LAYERS; ++k) {
        if (k < n) {
            uvec2 bit = layered_rank_bit(int(u_layered_objects[2 * int(data[k].w + 0.5)].y));
            held = c[k] < 0.0 ? held | bit : held & ~bit;
        }
        media[k + 1] = layered_top_rank(held);
    }
    const int base = LAYERED_LAYERS + (LAYERED_LAYERS + 3) / 4;
    for (int j = 0; j < (LAYERED_LAYERS + 4) / 4; ++j) {
        vec4 quad = vec4(-1.0);
        for (int i = 0; i < 4 && 4 * j + i <= LAYERED_LAYERS; ++i) quad[i] = media[4 * j + i];
        imageStore(u_layers_image, ivec3(p, base + j), quad);
    }
#endif
}
