// Rung "wrap" (Green 2004, GPU Gems 1 ch. 16): no thickness, light only wraps past the terminator,
//   sss_light = 1/pi [albedo D + scatter_color s(D)],  s = scatter_band(D, W),
// D = wrap_diffuse(N.L, w) as on the slide (SSS_WRAP_SLIDE: it reflects (1 + w)^2/... more than Lambert, a sphere
// (1 + w) times the light it receives), or Hill's energy-conserving D = wrap_diffuse_normalised(N.L, w) =
// (N.L + w)/(1 + w)^2, whose integral over a sphere equals Lambert's (SSS_WRAP_NORMALISED, the default).
#include "optics/wrap_diffuse.glsl"
#include "sss/scatter_band.glsl"
uniform float u_wrap;
uniform vec3 u_scatter_color;
uniform float u_scatter_width;

vec3 sss_light(int j, vec3 P, vec3 V, vec3 N, vec3 L) {
#if defined(SSS_WRAP_NORMALISED)
    float D = wrap_diffuse_normalised(dot(N, L), u_wrap);
#elif defined(SSS_WRAP_SLIDE)
    float D = wrap_diffuse(dot(N, L), u_wrap);
#else
#error "no SSS_WRAP_* energy defined (SLIDE or NORMALISED)"
#endif
    return INV_PI * (u_albedo * D + u_scatter_color * scatter_band(D, u_scatter_width));
}
