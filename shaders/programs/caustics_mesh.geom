#version 430 core
// Caustic mesh, geometry-shader rung (PHYSICS.md section 7): one flat A0/A1 per triangle, the
// ratio of its source area to its landing area on the floor. A landing triangle smaller than a
// pixel would be point-sampled (covered with probability A1 / pixel area, then worth A0/A1:
// unbounded at cusps), so it is splatted instead, like a photon: its flux is shared between the
// 2 x 2 pixel centres nearest its centroid with bilinear (tent) weights that sum to 1, so every
// triangle deposits exactly its own flux.
#include "caustics/area_ratio.glsl"
layout(triangles) in;
layout(triangle_strip, max_vertices = 4) out;
uniform float u_max_ratio;
uniform float u_pixel_area;     // world units^2
uniform vec2 u_pixel_ndc;       // one pixel in NDC: (2 / W, 2 / H)
in vec2 v_source[];
in vec2 v_landing[];
in vec3 v_weight[];
out vec3 g_weight;
out vec2 g_tent;                // offset from the splat's centre, pixels (0 for a drawn triangle)
flat out float g_ratio;

void main() {
    vec2 u1 = v_landing[1] - v_landing[0], v1 = v_landing[2] - v_landing[0];
    float A1 = 0.5 * abs(u1.x * v1.y - u1.y * v1.x);
    if (A1 >= u_pixel_area) {
        float r = triangle_area_ratio(v_source[0], v_source[1], v_source[2],
                                      v_landing[0], v_landing[1], v_landing[2], u_max_ratio);
        for (int i = 0; i < 3; ++i) {
            gl_Position = gl_in[i].gl_Position;
            g_weight = v_weight[i];
            g_tent = vec2(0.0);
            g_ratio = r;
            EmitVertex();
        }
    } else {
        vec2 u0 = v_source[1] - v_source[0], v0 = v_source[2] - v_source[0];
        float A0 = 0.5 * abs(u0.x * v0.y - u0.y * v0.x);
        vec2 c = (gl_in[0].gl_Position.xy + gl_in[1].gl_Position.xy + gl_in[2].gl_Position.xy) / 3.0;
        vec3 w = (v_weight[0] + v_weight[1] + v_weight[2]) / 3.0;   // the mean of a linear weight
        float r = min(A0 / u_pixel_area, u_max_ratio);
        for (int i = 0; i < 4; ++i) {
            vec2 corner = 2.0 * vec2(i & 1, i >> 1) - 1.0;       // a 2 x 2 pixel square around c
            gl_Position = vec4(c + corner * u_pixel_ndc, 0.0, 1.0);
            g_weight = w;
            g_tent = corner;
            g_ratio = r;
            EmitVertex();
        }
    }
    EndPrimitive();
}
