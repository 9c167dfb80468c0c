// Leaving the glass at an exit point with outward normal N_out (Oliveira & Brauwers 2007,
// Davis & Wyman 2007): T2 = refract(T, -N_out, eta_out) with eta_out = n_inside / n_outside,
// R2 = fresnel(dot(T, N_out), n_inside, n_outside), and R2 = 1 under total internal reflection.
// exit_normal flips -N_out when an interpolated normal faces away from T, so that refract()
// always gets a normal on T's side (GLSL's convention); TIR returns reflect(), never vec3(0).
#include "optics/fresnel_select.glsl"

vec3 exit_normal(vec3 T, vec3 N_out) {
    return faceforward(-N_out, T, -N_out);
}

vec3 exit_direction(vec3 T, vec3 N_out, float eta_out) {
    vec3 N = exit_normal(T, N_out);
    vec3 t = refract(T, N, eta_out);
    bool total_internal_reflection = dot(t, t) == 0.0;
    return total_internal_reflection ? reflect(T, N) : t;
}

// fresnel() is homogeneous in (n1, n2), so the ratio eta_out = n1 / n2 is all it needs.
float exit_reflectance(vec3 T, vec3 N_out, float eta_out) {
    vec3 N = exit_normal(T, N_out);
    float ci = clamp(-dot(N, T), 0.0, 1.0);
    return fresnel(ci, eta_out, 1.0);
}
