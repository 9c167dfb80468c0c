// Closest hit in a bounding-volume hierarchy of the scene's world-space triangles (boxes by the
// Kay & Kajiya 1986 slab test; SAH splits built in numpy by glfx/passes/multiple_refraction_traced.py,
// which packs both buffers), read from storage buffers of dvec4 records (32 bytes; each double two
// 32-bit words, never used as a number):
//   trace_nodes[0]      the root: its box lo.xyz, hi.xyz (floats) and its child word;
//   trace_nodes[p], p > 0: the two children of an inner node whose first child is node 2p - 1: per
//               child its box quantised to 16 bits an axis in the root's box (rounded outward, one
//               step of (hi - lo) / 65535 wider each side) and its child word;
//   child word: ref << 5 | count; count > 0 is a leaf of triangles ref .. ref+count-1, count = 0 an
//               inner node whose children are nodes ref, ref + 1 (adjacent, in record (ref + 1) / 2);
//   trace_tris[3j .. 3j+2], triangle j: p0, e1 = p1 - p0, e2 = p2 - p0, its object's row (int bits),
//               then the vertex normals n0, n1, n2 (floats, packed in that order; 5 words unused).
// Why so packed: llvmpipe (Mesa 22) loads a storage buffer lane by lane and word by word (a loop of
// 8 lanes, each word a bounds test and an insert through memory; perf on the JIT code put most of
// the traced frame there); a 64-bit word costs what a 32-bit one does, and one record holds both
// children (4 words per node visit, was 16; the triangle test reads 5, was 12). Tried: textures
// (slower in this shader, its texel fetch cost more than the loads it replaced) and the top of the
// tree in a uniform block (no change).
// Traversal: while-while (below), the nearer hit child next and the farther pushed on a stack of
// (child word, entry distance); boxes entered beyond the closest hit so far are popped unvisited
// (benchmarks/bench_traced.md has the figures).
#include "multiple_refraction/ray_triangle.glsl"
#ifndef TRACE_BVH_STACK
#define TRACE_BVH_STACK 32
#endif

struct TraceHit {
    float t;        // distance along the ray
    int tri;        // triangle index, -1 for a miss
    vec2 uv;        // barycentric coordinates of p1 and p2
};

// Bindings 5, 6 (and 7 in traced.glsl) are glfx.passes.multiple_refraction_traced.BINDINGS.
layout(std430, binding = 5) readonly buffer TraceNodes { dvec4 trace_nodes[]; };
layout(std430, binding = 6) readonly buffer TraceTriangles { dvec4 trace_tris[]; };
// the same buffer word pair by word pair, to read one pair (the 64-bit loads are not narrowed)
layout(std430, binding = 6) readonly buffer TraceTriangleWords { double trace_tri_pairs[]; };

vec2 trace_words(double w) { return uintBitsToFloat(unpackDouble2x32(w)); }

// Triangle j's edges e1 = p1 - p0 and e2 = p2 - p0 and its object row (its corner p0 is read with
// them in trace_closest's triangle test).
vec3 trace_tri_e1(int j) { dvec4 a = trace_tris[3 * j]; return vec3(trace_words(a.y).y, trace_words(a.z)); }
vec3 trace_tri_e2(int j) { return vec3(trace_words(trace_tri_pairs[12 * j + 3]), trace_words(trace_tri_pairs[12 * j + 4]).x); }
int trace_tri_object(int j) { return floatBitsToInt(trace_words(trace_tri_pairs[12 * j + 4]).y); }
// The outward face normal (not unit) and the vertex normal at barycentric uv.
vec3 trace_tri_face(int j) { return cross(trace_tri_e1(j), trace_tri_e2(j)); }
vec3 trace_tri_shading(int j, vec2 uv) {
    dvec4 b = trace_tris[3 * j + 1];
    vec2 b1 = trace_words(b.y), b2 = trace_words(b.z), b3 = trace_words(b.w);
    vec2 c0 = trace_words(trace_tri_pairs[12 * j + 8]), c1 = trace_words(trace_tri_pairs[12 * j + 9]);
    return (1.0 - uv.x - uv.y) * vec3(b1, b2.x) + uv.x * vec3(b2.y, b3) + uv.y * vec3(c0, c1.x);
}

// The 16-bit box corners of one child from its two words (lo.xy | lo.z hi.x | hi.yz order).
void trace_child_box(uvec2 w0, uint w1, out vec3 qlo, out vec3 qhi) {
    qlo = vec3(uvec3(w0.x & 0xFFFFu, w0.x >> 16, w0.y & 0xFFFFu));
    qhi = vec3(uvec3(w0.y >> 16, w1 & 0xFFFFu, w1 >> 16));
}

TraceHit trace_closest(vec3 o, vec3 d) {
    TraceHit hit = TraceHit(1e30, -1, vec2(0.0));
    vec3 inv_d = 1.0 / mix(d, vec3(1e-20), lessThan(abs(d), vec3(1e-20)));
    dvec4 root = trace_nodes[0];
    vec2 r0 = trace_words(root.x), r1 = trace_words(root.y), r2 = trace_words(root.z);
    vec3 lo = vec3(r0, r1.x), hi = vec3(r1.y, r2);
    vec2 span = ray_box(o, inv_d, lo, hi);
    if (span.x > span.y || span.y < 0.0) return hit;
    // a quantised corner q is at lo + q (hi - lo) / 65535: its slab distance is base + q * step
    vec3 base = (lo - o) * inv_d, step = (hi - lo) * (1.0 / 65535.0) * inv_d;
    // While-while (Aila & Laine 2009, "Understanding the efficiency of ray traversal on GPUs"):
    // descend inner nodes until a leaf, the nearer hit child next and the farther pushed, then test
    // the leaf's triangles, then pop. llvmpipe runs every instruction of a loop's body on each turn
    // (masked; only a loop whose lanes are all done exits), so one loop holding both the box and the
    // triangle tests paid for both at every node. Child word 0 is no node (the root's children are
    // nodes 1, 2, so no inner node has ref 0, and a leaf has count > 0). The pushes are unconditional
    // writes one slot past the top when nothing is pushed.
    uint stack[TRACE_BVH_STACK + 1];    // child words of the boxes to visit
    float entry[TRACE_BVH_STACK + 1];   // where the ray enters each
    int sp = 0;
    uint node = unpackDouble2x32(root.w).x;
    while (node != 0u) {
        while (node != 0u && (node & 31u) == 0u) {      // an inner node
            dvec4 pair = trace_nodes[(int(node >> 5) + 1) >> 1];
            uvec2 w0 = unpackDouble2x32(pair.x), w1 = unpackDouble2x32(pair.y);
            uvec2 w2 = unpackDouble2x32(pair.z), w3 = unpackDouble2x32(pair.w);
            vec3 qlo_a, qhi_a, qlo_b, qhi_b;
            trace_child_box(w0, w1.x, qlo_a, qhi_a);
            trace_child_box(w2, w3.x, qlo_b, qhi_b);
            vec2 a = ray_box_steps(base, step, qlo_a, qhi_a);
            vec2 b = ray_box_steps(base, step, qlo_b, qhi_b);
            bool hit_a = a.x <= min(a.y, hit.t) && a.y >= 0.0;
            bool hit_b = b.x <= min(b.y, hit.t) && b.y >= 0.0;
            bool a_near = hit_a && (!hit_b || a.x <= b.x);
            stack[sp] = a_near ? w3.y : w1.y;           // the farther, kept when both are hit
            entry[sp] = a_near ? b.x : a.x;
            sp += hit_a && hit_b ? 1 : 0;
            node = hit_a || hit_b ? (a_near ? w1.y : w3.y) : 0u;
            if (node == 0u) {                           // neither: the next box not beyond the hit
                while (sp > 0 && entry[sp - 1] > hit.t) --sp;
                node = sp > 0 ? stack[--sp] : 0u;
            }
        }
        int ref = int(node >> 5), count = int(node & 31u);
        for (int j = ref; j < ref + count; ++j) {      // a leaf (node 0: count 0)
            dvec4 a = trace_tris[3 * j];
            vec2 a0 = trace_words(a.x), a1 = trace_words(a.y), a2 = trace_words(a.z), a3 = trace_words(a.w);
            float e2z = trace_words(trace_tri_pairs[12 * j + 4]).x;
            vec3 r = ray_triangle(o, d, vec3(a0, a1.x), vec3(a1.y, a2), vec3(a3, e2z));
            if (r.x > 0.0 && r.x < hit.t) hit = TraceHit(r.x, j, r.yz);
        }
        if (node == 0u) break;
        while (sp > 0 && entry[sp - 1] > hit.t) --sp;
        node = sp > 0 ? stack[--sp] : 0u;
    }
    return hit;
}
