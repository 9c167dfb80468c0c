#version 430 core
// Capture every glass fragment in one geometry pass (no depth test, no culling): a per-pixel
// linked list (Yang, Hensley, Grün & Thibieroz 2010, "Real-time concurrent linked list
// construction on the GPU") of (outward normal, signed eye distance -t front / +t back, object
// row). programs/layered_resolve.comp sorts each list into the layered depth image. Nodes past
// u_capacity are dropped (counted: the resolve reports them).
#include "common/camera.glsl"
in vec3 v_world;
in vec3 v_normal;
layout(std430, binding = 0) buffer LayeredHeads { uint layered_heads[]; };
layout(std430, binding = 1) buffer LayeredNodes { vec4 layered_nodes[]; };   // 2 per node
layout(std430, binding = 2) buffer LayeredCount { uint layered_count; };
uniform uint u_capacity;
uniform float u_object_row;
void main() {
    float t = distance(v_world, u_eye);
    // a degenerate vertex normal falls back to the face normal (as programs/heightfield.frag)
    vec3 g = cross(dFdx(v_world), dFdy(v_world));
    g = dot(g, g) > 0.0 ? normalize(g) : normalize(u_eye - v_world);
    g = gl_FrontFacing ? g : -g;
    float len = length(v_normal);
    vec3 n = len > 1e-8 ? v_normal / len : g;
    uint i = atomicAdd(layered_count, 1u);
    if (i >= u_capacity) return;
    ivec2 p = ivec2(gl_FragCoord.xy);
    uint previous = atomicExchange(layered_heads[uint(p.y) * uint(u_resolution.x) + uint(p.x)], i);
    layered_nodes[2u * i] = vec4(n, gl_FrontFacing ? -t : t);
    layered_nodes[2u * i + 1u] = vec4(uintBitsToFloat(previous), u_object_row, 0.0, 0.0);
}
