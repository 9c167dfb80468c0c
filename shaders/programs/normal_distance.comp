#version 430 core
// Wyman 2005's d_N for each vertex, as programs/normal_distance.vert computes it, in a compute
// shader: for drivers without storage buffers in vertex shaders (GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS
// may be 0 on GL 4.3). The distance to the far side of the mesh along -N through its BVH
// (multiple_refraction/bvh.glsl, object space); 0 when the ray escapes.
layout(local_size_x = 64) in;
#include "multiple_refraction/bvh.glsl"
layout(std430, binding = 0) readonly buffer NormalDistanceVertices { vec4 nd_vertices[]; };  // p, n per vertex
layout(std430, binding = 2) writeonly buffer NormalDistanceOut { float nd_out[]; };
uniform int u_count;
uniform float u_epsilon;     // start just inside the surface, object units

void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count) return;
    vec3 p = nd_vertices[2 * i].xyz;
    vec3 n = normalize(nd_vertices[2 * i + 1].xyz);
    TraceHit h = trace_closest(p - u_epsilon * n, -n);
    nd_out[i] = h.tri < 0 ? 0.0 : h.t + u_epsilon;
}
