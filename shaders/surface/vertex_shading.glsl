// The slide's per-vertex shader: reflect and refract the view vector at each vertex and let the
// rasteriser interpolate the vectors and Fresnel weights. Only the dispersion samples of lowest
// and highest index are computed per vertex; the others are interpolated by their index of
// refraction (any sample order works). Cheap, but TIR borders and high curvature are smeared
// (PHYSICS.md 2, rung 2).
#if defined(GLFX_STAGE_VERTEX)
#include "optics/fresnel_select.glsl"
#include "optics/refract_bec97.glsl"
uniform float u_ior_inside[NUM_SAMPLES];
uniform float u_ior_outside;
out vec3 v_refl_dir;
out vec3 v_t_first;
out vec3 v_t_last;
out float v_R_first;
out float v_R_last;

void vertex_shading(vec3 P, vec3 n) {
    vec3 I = normalize(P - u_eye);
    vec3 N = dot(n, n) > 0.0 ? normalize(n) : -I;        // normalize(0) is undefined
    bool entering = dot(N, I) < 0.0;
    if (!entering) N = -N;
    float ci = clamp(-dot(N, I), 0.0, 1.0);
    v_refl_dir = reflect(I, N);
    int k_lo = 0, k_hi = 0;
    for (int k = 1; k < NUM_SAMPLES; ++k) {
        if (u_ior_inside[k] < u_ior_inside[k_lo]) k_lo = k;
        if (u_ior_inside[k] > u_ior_inside[k_hi]) k_hi = k;
    }
    for (int e = 0; e < 2; ++e) {
        int k = e == 0 ? k_lo : k_hi;
        float n1 = entering ? u_ior_outside : u_ior_inside[k];
        float n2 = entering ? u_ior_inside[k] : u_ior_outside;
        vec3 t = refract_bec97(-I, N, n1 / n2);      // the slide's [Bec97] form, = refract(I, N, eta)
        float R = dot(t, t) == 0.0 ? 1.0 : fresnel(ci, n1, n2);
        if (e == 0) { v_t_first = t; v_R_first = R; } else { v_t_last = t; v_R_last = R; }
    }
}
#else
in vec3 v_refl_dir;
in vec3 v_t_first;
in vec3 v_t_last;
in float v_R_first;
in float v_R_last;

vec3 shade_glass_vertex(vec3 I, vec3 N, bool entering) {
    // the interpolated vector can vanish between opposite vertex values: normalize(0) is undefined
    vec3 refl_dir = dot(v_refl_dir, v_refl_dir) > 0.0 ? normalize(v_refl_dir) : I;
    vec3 refl = environment(refl_dir);
#ifdef USE_ABSORPTION
    if (!entering) refl *= beer_lambert(u_sigma, distance(v_world, u_eye));   // camera inside (glass.glsl)
#endif
    vec3 color = vec3(0.0);
    float lo = u_ior_inside[0], hi = u_ior_inside[0];
    for (int k = 1; k < NUM_SAMPLES; ++k) {
        lo = min(lo, u_ior_inside[k]);
        hi = max(hi, u_ior_inside[k]);
    }
    for (int k = 0; k < NUM_SAMPLES; ++k) {
        float f = hi - lo > 1e-9 ? (u_ior_inside[k] - lo) / (hi - lo) : 0.0;
        vec3 t = mix(v_t_first, v_t_last, f);
        float R = mix(v_R_first, v_R_last, f);
        bool total_internal_reflection = dot(t, t) < 1e-12;
        R = total_internal_reflection ? 1.0 : R;
        // looked up in every pixel (uniform control flow for the texture derivatives), then
        // discarded under TIR by a select, as in shade_glass
        float coverage = g_refraction_coverage;
        float path_length;
        float n1 = entering ? u_ior_outside : u_ior_inside[k];
        float n2 = entering ? u_ior_inside[k] : u_ior_outside;
        vec3 dir = total_internal_reflection ? refl_dir : normalize(t);
        vec3 trans = refracted_radiance(v_world, I, N, dir, n1 / n2, path_length);
#ifdef USE_ABSORPTION
        trans *= beer_lambert(u_sigma, path_length);
#endif
        trans = total_internal_reflection ? vec3(0.0) : trans;
        g_refraction_coverage = total_internal_reflection ? coverage : g_refraction_coverage;
        color += u_sample_weight[k] * (R * refl + (1.0 - R) * trans);
    }
    return color;
}
#endif
