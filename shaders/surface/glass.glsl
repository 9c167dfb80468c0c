// Smooth glass: reflection and refraction mixed by Fresnel (slides "Refraction Shader",
// "Fresnel Reflectance"). Each dispersion sample k has its own index and an RGB weight; the
// weights sum to (1, 1, 1), so a white environment stays white (the furnace test):
//   colour = sum_k w_k * (R_k env(reflect(I, N)) + (1 - R_k) T_k env(t_k))
// Total internal reflection (refract() returns 0) gives R = 1: the reflection, never black.
// Radiance crossing an interface carries (n2/n1)^2 (optics/transmitted_radiance.glsl). Images are
// radiance measured in the outside medium, where the environment is too, so along every path the
// factors of its crossings cancel in pairs and only Fresnel weights remain (PHYSICS.md statement 6).
// A camera inside the glass records the same quantity: (n_out/n_in)^2 times the radiance in the glass.
#include "optics/fresnel_select.glsl"
#include "optics/refract_bec97.glsl"
#include "optics/beer_lambert.glsl"
#include "multiple_refraction/transmission.glsl"

#ifndef NUM_SAMPLES
#error "NUM_SAMPLES (dispersion samples) must be defined by the planner"
#endif
uniform float u_ior_inside[NUM_SAMPLES];   // absolute index of the glass per sample
uniform vec3 u_sample_weight[NUM_SAMPLES];
uniform float u_ior_outside;                // the medium around the object (air = 1.0)
uniform vec3 u_sigma;                       // absorption coefficient per channel, 1/world unit

// I toward the surface, N unit on I's side, entering: the ray enters the glass.
vec3 shade_glass(vec3 P, vec3 I, vec3 N, bool entering) {
    float ci = clamp(-dot(N, I), 0.0, 1.0);
#if defined(REFRACTION_TRACED)
    vec3 refl = vec3(0.0);      // traced with the first sample's refraction, in one loop
#else
    vec3 refl = reflected_radiance(P, I, N);      // the environment
#endif
#if defined(USE_ABSORPTION) && !defined(REFRACTION_TRACED)
    // camera inside: the eye-to-P segment absorbs the reflection too (the refracted path_length
    // already counts it); the tracer absorbs its own segments
    if (!entering) refl *= beer_lambert(u_sigma, distance(P, u_eye));
#endif
    vec3 color = vec3(0.0);
    for (int k = 0; k < NUM_SAMPLES; ++k) {
        float n1 = entering ? u_ior_outside : u_ior_inside[k];
        float n2 = entering ? u_ior_inside[k] : u_ior_outside;
        float eta = n1 / n2;
        vec3 t = refract_bec97(-I, N, eta);          // the slide's [Bec97] form, = refract(I, N, eta)
        bool total_internal_reflection = dot(t, t) == 0.0;
        float R = total_internal_reflection ? 1.0 : fresnel(ci, n1, n2);
        // The lookup runs in every pixel, TIR or not: its texture derivatives are undefined in
        // control flow that differs between neighbouring pixels. Under TIR the weight 1 - R is 0,
        // and the result (and any fallback flag it raised) is discarded by a select, not a branch.
        float coverage = g_refraction_coverage;
        float path_length;
#if defined(REFRACTION_TRACED)
        vec3 trans = traced_radiance(P, I, N, total_internal_reflection ? reflect(I, N) : t, eta, k == 0, refl);
        path_length = 0.0;      // the tracer absorbs segment by segment
#else
        vec3 trans = refracted_radiance(P, I, N, total_internal_reflection ? reflect(I, N) : t, eta, path_length);
#endif
#ifdef USE_ABSORPTION
        trans *= beer_lambert(u_sigma, path_length);
#endif
        trans = total_internal_reflection ? vec3(0.0) : trans;
        g_refraction_coverage = total_internal_reflection ? coverage : g_refraction_coverage;
        color += u_sample_weight[k] * (R * refl + (1.0 - R) * trans);
    }
    return color;
}
