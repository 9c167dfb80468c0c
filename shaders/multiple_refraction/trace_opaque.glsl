// A traced ray that ends on a diffuse object is shaded as the surface pass shades it
// (surface/diffuse_lit.glsl: L = albedo(P) / pi * (E_sh9(N) + E_lights(N)), Ramamoorthi & Hanrahan 2001).
// Object table (passes/multiple_refraction_traced.py): m1.xyz the albedo, m0.z the checker's cell
// (0: none), m0.x the checker's albedo, 8 bits per channel in the float's bits (passes/envmap_irradiance.py).
#include "surface/diffuse_lit.glsl"

vec3 trace_diffuse(vec3 P, vec3 N, vec4 m0, vec4 m1) {
    vec3 b = unpackUnorm4x8(floatBitsToUint(m0.x)).rgb;
    return diffuse_lit(P, N, m1.xyz, b, m0.z);
}
