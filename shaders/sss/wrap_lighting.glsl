// Rung "wrap" (Green 2004, GPU Gems 1 ch. 16): no thickness, light only wraps past the terminator,
//   sss_light = 1/pi [albedo D + scatter_color s(D)],  D = wrap_diffuse(N.L, w),  s = scatter_band(D, W).
#include "optics/wrap_diffuse.glsl"
#include "sss/scatter_band.glsl"
uniform float u_wrap;
uniform vec3 u_scatter_color;
uniform float u_scatter_width;

vec3 sss_light(int j, vec3 P, vec3 V, vec3 N, vec3 L) {
    float D = wrap_diffuse(dot(N, L), u_wrap);
    return INV_PI * (u_albedo * D + u_scatter_color * scatter_band(D, u_scatter_width));
}
