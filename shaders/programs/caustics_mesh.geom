#version 430 core
// Caustic mesh, geometry-shader rung: one flat A0/A1 per triangle, the ratio of its source area
// to its landing area on the floor (PHYSICS.md section 7), instead of per-fragment derivatives.
#include "caustics/area_ratio.glsl"
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
uniform float u_max_ratio;
in vec2 v_source[];
in vec2 v_landing[];
in vec3 v_weight[];
out vec3 g_weight;
flat out float g_ratio;
void main() {
    float r = triangle_area_ratio(v_source[0], v_source[1], v_source[2],
                                  v_landing[0], v_landing[1], v_landing[2], u_max_ratio);
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        g_weight = v_weight[i];
        g_ratio = r;
        EmitVertex();
    }
    EndPrimitive();
}
