#version 430 core
// Wyman 2005's d_N for each vertex: the distance to the far side of the mesh along -N, found by
// casting a ray through the mesh's BVH (multiple_refraction/bvh.glsl, object space); 0 when it escapes.
#include "multiple_refraction/bvh.glsl"
in vec3 in_position;
in vec3 in_normal;
uniform float u_epsilon;     // start just inside the surface, object units
out float out_distance;
void main() {
    vec3 n = normalize(in_normal);
    TraceHit h = trace_closest(in_position - u_epsilon * n, -n);
    out_distance = h.tri < 0 ? 0.0 : h.t + u_epsilon;
    gl_Position = vec4(0.0);
}
