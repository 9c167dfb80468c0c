// Davis & Wyman 2007, "Interactive refractions with total internal reflection" (GI): front and
// back faces both become heightfields; where the exit refraction fails (TIR, refract() = 0) the
// ray reflects, T <- reflect(T, -N2), and is marched again against both, up to k = TIR_BOUNCES
// times. At the k-th TIR the ray leaves along its reflection (the remaining weight goes on to the
// environment). Absorption uses the whole zig-zag path. k = 0 is Oliveira & Brauwers with a
// front layer.
#ifndef TIR_BOUNCES
#define TIR_BOUNCES 2
#endif

RefractionExit davis_wyman_exit(vec3 P, vec3 t, float eta) {
    if (!gl_FrontFacing) return exit_none(P, t);
    float eta_out = 1.0 / eta;
    vec3 X = P, D = t;
    float path = 0.0;
    for (int b = 0; b <= TIR_BOUNCES; ++b) {
        HeightfieldHit h = heightfield_march(X, D, b == 0 ? 0.0 : 2.0 * heightfield_pixel_size(X));
        if (!h.found) return exit_lost(D, b == 0 ? max(heightfield_view_thickness(P), 0.0) : path);
        X += h.s * D;
        path += h.s;
        vec3 N_in = exit_normal(D, h.normal);
        vec3 T2 = refract(D, N_in, eta_out);
        bool total_internal_reflection = dot(T2, T2) == 0.0;
        if (!total_internal_reflection || b == TIR_BOUNCES) return exit_found(D, h.normal, path);
        D = reflect(D, N_in);
    }
    return exit_lost(D, path);
}

vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    return image_space_radiance(P, davis_wyman_exit(P, t, eta), eta, path_length);
}

vec3 refraction_exit(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    return image_space_exit(davis_wyman_exit(P, t, eta), eta, path_length);
}
