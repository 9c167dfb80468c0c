#version 430 core
// Caustic mesh, geometry-shader rung (PHYSICS.md section 7): one flat A0/A1 per triangle, the
// ratio of its source area to its landing area on the floor, and an exact footprint: the
// landing triangle is drawn as its pixel-aligned bounding box, and each pixel of the box adds the
// triangle's irradiance times the area of the triangle inside that pixel
// (caustics/pixel_coverage.glsl). Every triangle deposits exactly its own flux, box-filtered:
// no pixel-centre sampling (the moire of triangles about a pixel in size) and no dropped
// sub-pixel triangles. A landing triangle inside one pixel, or of no area (a cusp collapsing it
// to a line or a point), puts its whole flux into the pixel under its centroid (no clipping).
#include "caustics/area_ratio.glsl"
layout(triangles) in;
layout(triangle_strip, max_vertices = 4) out;
uniform float u_max_ratio;
uniform float u_pixel_area;     // world units^2
uniform vec2 u_pixel_ndc;       // one pixel in NDC: (2 / W, 2 / H)
in vec2 v_source[];
in vec2 v_landing[];
in vec3 v_weight[];
flat out vec2 g_p0, g_p1, g_p2;     // the landing triangle, window pixels
flat out vec3 g_w0, g_w1, g_w2;     // its vertices' weights (linear across it)
flat out float g_ratio;             // A0/A1; for a single-pixel triangle A0 / pixel area (its whole flux)
flat out float g_single;            // >= 0: the triangle lies in one pixel (its area in pixels^2); < 0: clip

void main() {
    vec2 win[3];
    for (int i = 0; i < 3; ++i) win[i] = (gl_in[i].gl_Position.xy + 1.0) / u_pixel_ndc;
    vec2 size = 2.0 / u_pixel_ndc;
    vec2 lo = floor(min(min(win[0], win[1]), win[2]));
    vec2 hi = max(ceil(max(max(win[0], win[1]), win[2])), lo + 1.0);   // at least one pixel
    if (any(lessThanEqual(hi, vec2(0.0))) || any(greaterThanEqual(lo, size))) return;   // off the map
    bool one_pixel = all(equal(hi - lo, vec2(1.0)));
    lo = max(lo, vec2(0.0));
    hi = min(hi, size);
    vec2 u0 = v_source[1] - v_source[0], w0 = v_source[2] - v_source[0];
    float A0 = 0.5 * abs(u0.x * w0.y - u0.y * w0.x);
    vec2 e1 = win[1] - win[0], e2 = win[2] - win[0];
    float A1px = 0.5 * abs(e1.x * e2.y - e1.y * e2.x);              // landing area, pixels^2
    vec2 c = (win[0] + win[1] + win[2]) / 3.0;
    // wholly inside one pixel, or collapsed by a cusp: all its flux in the pixel under its centroid
    bool single = one_pixel || A1px <= 1e-6;
    float r;
    if (single) {
        if (any(lessThan(c, vec2(0.0))) || any(greaterThanEqual(c, size))) return;
        lo = floor(c);
        hi = lo + 1.0;
        r = min(A0 / u_pixel_area, u_max_ratio);         // = (A0/A1) x (A1 in pixels): the whole flux
    } else {
        r = triangle_area_ratio(v_source[0], v_source[1], v_source[2], v_landing[0], v_landing[1], v_landing[2],
                                1e30);
    }
    for (int i = 0; i < 4; ++i) {
        vec2 corner = mix(lo, hi, vec2(i & 1, i >> 1));
        gl_Position = vec4(corner * u_pixel_ndc - 1.0, 0.0, 1.0);
        g_p0 = win[0]; g_p1 = win[1]; g_p2 = win[2];
        g_w0 = v_weight[0]; g_w1 = v_weight[1]; g_w2 = v_weight[2];
        g_ratio = r;
        g_single = single ? A1px : -1.0;
        EmitVertex();
    }
    EndPrimitive();
}
