#version 430 core
// Caustic map (PHYSICS.md section 7), blended ONE, ONE into RGBA32F so folded sheets add up:
//   rgb += E0 (1 - F)(-l . N~) exp(-sigma len) (A0/A1),   a += 1 (per sheet over the pixel centre,
// when point-sampled: WaterCaustics.sheet_count).
// CAUSTIC_AREA_DERIVATIVES: A0/A1 = |det[dFdx(x0), dFdy(x0)]| / pixel area, per fragment;
// CAUSTIC_AREA_GEOMETRY: the triangle's A0/A1 from caustics_mesh.geom (sub-pixel triangles arrive
// as 2 x 2 pixel splats with tent weights).
#include "caustics/area_ratio.glsl"
uniform vec3 u_light_color;
uniform float u_pixel_area;
uniform float u_max_ratio;
#if defined(CAUSTIC_AREA_DERIVATIVES)
in vec2 v_source;
in vec3 v_weight;
#elif defined(CAUSTIC_AREA_GEOMETRY)
in vec3 g_weight;
in vec2 g_tent;
flat in float g_ratio;
#else
#error "no CAUSTIC_AREA_* defined: WaterCaustics(area=...) chooses derivatives or geometry"
#endif
out vec4 frag_caustic;
void main() {
#if defined(CAUSTIC_AREA_DERIVATIVES)
    float ratio = area_ratio(dFdx(v_source), dFdy(v_source), u_pixel_area, u_max_ratio);
    vec3 weight = v_weight;
#else
    vec2 tent = max(1.0 - abs(g_tent), 0.0);      // bilinear share of a splatted triangle
    float ratio = g_ratio * tent.x * tent.y;
    vec3 weight = g_weight;
#endif
    frag_caustic = vec4(u_light_color * weight * ratio, 1.0);
}
