#version 430 core
// Caustic map (PHYSICS.md section 7), blended ONE, ONE into RGBA32F so folded sheets add up:
//   rgb += E0 (1 - F)(-l . N~) exp(-sigma len) (A0/A1),   a += 1 (per sheet over the pixel centre,
// when point-sampled: WaterCaustics.sheet_count).
// CAUSTIC_AREA_DERIVATIVES: A0/A1 = |det[dFdx(x0), dFdy(x0)]| / pixel area, per fragment;
// CAUSTIC_AREA_GEOMETRY: the triangle's A0/A1 from caustics_mesh.geom, times the area of the
// triangle inside this pixel (exact, caustics/pixel_coverage.glsl), the weight taken at that part's
// centroid (exact for a weight linear across the triangle); a += that area (coverage).
#include "caustics/area_ratio.glsl"
#include "caustics/pixel_coverage.glsl"
uniform vec3 u_light_color;
uniform float u_pixel_area;
uniform float u_max_ratio;
#if defined(CAUSTIC_AREA_DERIVATIVES)
in vec2 v_source;
in vec3 v_weight;
#elif defined(CAUSTIC_AREA_GEOMETRY)
flat in vec2 g_p0, g_p1, g_p2;
flat in vec3 g_w0, g_w1, g_w2;
flat in float g_ratio;
flat in float g_single;
#else
#error "no CAUSTIC_AREA_* defined: WaterCaustics(area=...) chooses derivatives or geometry"
#endif
out vec4 frag_caustic;
void main() {
#if defined(CAUSTIC_AREA_DERIVATIVES)
    float ratio = area_ratio(dFdx(v_source), dFdy(v_source), u_pixel_area, u_max_ratio);
    vec3 weight = v_weight;
#else
    vec2 lo = floor(gl_FragCoord.xy);
    vec3 cover;                                   // (share of A0/A1 over this pixel, centroid)
    float alpha;
    if (g_single >= 0.0) {                        // all of it here (caustics_mesh.geom drew one pixel)
        cover = vec3(1.0, (g_p0 + g_p1 + g_p2) / 3.0);
        alpha = g_single;
    } else {
        // the triangle's edge functions at the pixel's corners (made positive inside): a pixel
        // wholly inside is covered (1, its centre); one wholly outside an edge is not; only a
        // pixel an edge crosses is clipped (the exact answer in all three cases)
        float s = sign((g_p1.x - g_p0.x) * (g_p2.y - g_p0.y) - (g_p1.y - g_p0.y) * (g_p2.x - g_p0.x));
        vec4 cx = lo.x + vec4(0.0, 1.0, 0.0, 1.0), cy = lo.y + vec4(0.0, 0.0, 1.0, 1.0);
        vec4 e0 = s * ((g_p1.x - g_p0.x) * (cy - g_p0.y) - (g_p1.y - g_p0.y) * (cx - g_p0.x));
        vec4 e1 = s * ((g_p2.x - g_p1.x) * (cy - g_p1.y) - (g_p2.y - g_p1.y) * (cx - g_p1.x));
        vec4 e2 = s * ((g_p0.x - g_p2.x) * (cy - g_p2.y) - (g_p0.y - g_p2.y) * (cx - g_p2.x));
        if (all(lessThanEqual(e0, vec4(0.0))) || all(lessThanEqual(e1, vec4(0.0))) ||
            all(lessThanEqual(e2, vec4(0.0)))) discard;
        if (all(greaterThan(min(min(e0, e1), e2), vec4(0.0)))) {
            cover = vec3(1.0, lo + 0.5);
        } else {
            vec3 o = triangle_pixel_overlap(g_p0, g_p1, g_p2, lo);
            if (o.x <= 0.0) discard;
            cover = vec3(o.x, lo + o.yz / o.x);
        }
        alpha = cover.x;
    }
    vec3 b = barycentric_weights(cover.yz, g_p0, g_p1, g_p2);
    vec3 weight = b.x * g_w0 + b.y * g_w1 + b.z * g_w2;
    float ratio = min(g_ratio * cover.x, u_max_ratio);   // this sheet's mean A0/A1 over the pixel
    frag_caustic = vec4(u_light_color * weight * ratio, alpha);
    return;
#endif
    frag_caustic = vec4(u_light_color * weight * ratio, 1.0);
}
