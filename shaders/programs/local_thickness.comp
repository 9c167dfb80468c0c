#version 430 core
// Barre-Brisebois & Bouchard 2011's local-thickness map, per vertex: ambient occlusion of the
// inverted normals, i.e. rays cast INTO the object along cosine-weighted directions about -N, and
// the mean distance to the far side they meet (object space; misses, on an open mesh, are left
// out; a vertex with no hit gets 0). Traced against the mesh's own BVH (multiple_refraction/bvh.glsl).
// Float64 twin: glfx.reference.sss.local_thickness_raycast (trimesh).
layout(local_size_x = 64) in;
#include "multiple_refraction/bvh.glsl"
layout(std430, binding = 0) readonly buffer LocalThicknessVertices { vec4 lt_vertices[]; };  // p, n per vertex
layout(std430, binding = 1) readonly buffer LocalThicknessDirections { vec4 lt_directions[]; };  // about +z
layout(std430, binding = 2) writeonly buffer LocalThicknessOut { float lt_out[]; };
uniform int u_count;
uniform int u_rays;
uniform float u_epsilon;

void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count) return;
    vec3 p = lt_vertices[2 * i].xyz;
    vec3 n = -normalize(lt_vertices[2 * i + 1].xyz);            // inward
    vec3 helper = abs(n.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 t = normalize(cross(helper, n));
    vec3 b = cross(n, t);
    vec3 o = p + u_epsilon * n;
    float sum = 0.0;
    int hits = 0;
    for (int k = 0; k < u_rays; ++k) {
        vec3 d = lt_directions[k].xyz;
        TraceHit h = trace_closest(o, normalize(d.x * t + d.y * b + d.z * n));
        if (h.tri >= 0) {
            sum += h.t + u_epsilon;
            hits += 1;
        }
    }
    lt_out[i] = hits > 0 ? sum / float(hits) : 0.0;
}
