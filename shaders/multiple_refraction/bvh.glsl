// Closest hit in a bounding-volume hierarchy of the scene's world-space triangles (boxes by the
// Kay & Kajiya 1986 slab test; median splits built in numpy by glfx/passes/multiple_refraction_traced.py), read from
// storage buffers:
//   node i:     trace_nodes[2i] = (lo, first), trace_nodes[2i+1] = (hi, count); count > 0 is a leaf
//               of triangles first .. first+count-1, count = 0 an inner node with children first, first+1;
//   triangle j: trace_tris[6j .. 6j+5] = p0 (w: its object's row), e1, e2, n0, n1, n2 (vertex normals).
// The integers are stored as float bits. Traversal keeps a stack of (node, entry distance), the
// nearer child on top, and skips nodes entered beyond the closest hit so far.
#include "multiple_refraction/ray_triangle.glsl"
#ifndef TRACE_BVH_STACK
#define TRACE_BVH_STACK 32
#endif
// Bindings 5, 6 (and 7 in traced.glsl) are glfx.passes.multiple_refraction_traced.BINDINGS.
layout(std430, binding = 5) readonly buffer TraceNodes { vec4 trace_nodes[]; };
layout(std430, binding = 6) readonly buffer TraceTriangles { vec4 trace_tris[]; };

struct TraceHit {
    float t;        // distance along the ray
    int tri;        // triangle index, -1 for a miss
    vec2 uv;        // barycentric coordinates of p1 and p2
};

vec2 trace_node_span(int node, vec3 o, vec3 inv_d) {
    return ray_box(o, inv_d, trace_nodes[2 * node].xyz, trace_nodes[2 * node + 1].xyz);
}

TraceHit trace_closest(vec3 o, vec3 d) {
    TraceHit hit = TraceHit(1e30, -1, vec2(0.0));
    vec3 inv_d = 1.0 / mix(d, vec3(1e-20), lessThan(abs(d), vec3(1e-20)));
    int stack[TRACE_BVH_STACK];
    float entry[TRACE_BVH_STACK];
    vec2 root = trace_node_span(0, o, inv_d);
    if (root.x > root.y || root.y < 0.0) return hit;
    int sp = 0;
    stack[sp] = 0;
    entry[sp++] = root.x;
    while (sp > 0) {
        --sp;
        if (entry[sp] > hit.t) continue;
        int node = stack[sp];
        int first = floatBitsToInt(trace_nodes[2 * node].w);
        int count = floatBitsToInt(trace_nodes[2 * node + 1].w);
        if (count > 0) {
            for (int j = first; j < first + count; ++j) {
                vec3 r = ray_triangle(o, d, trace_tris[6 * j].xyz, trace_tris[6 * j + 1].xyz, trace_tris[6 * j + 2].xyz);
                if (r.x > 0.0 && r.x < hit.t) hit = TraceHit(r.x, j, r.yz);
            }
            continue;
        }
        vec2 a = trace_node_span(first, o, inv_d);
        vec2 b = trace_node_span(first + 1, o, inv_d);
        bool hit_a = a.x <= min(a.y, hit.t) && a.y >= 0.0;
        bool hit_b = b.x <= min(b.y, hit.t) && b.y >= 0.0;
        bool a_first = a.x <= b.x;
        if (hit_a && hit_b) {           // the farther child below, the nearer on top
            stack[sp] = a_first ? first + 1 : first;
            entry[sp++] = a_first ? b.x : a.x;
            stack[sp] = a_first ? first : first + 1;
            entry[sp++] = a_first ? a.x : b.x;
        } else if (hit_a || hit_b) {
            stack[sp] = hit_a ? first : first + 1;
            entry[sp++] = hit_a ? a.x : b.x;
        }
    }
    return hit;
}
