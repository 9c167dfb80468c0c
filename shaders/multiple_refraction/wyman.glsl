// Wyman 2005, "An approximate image-space approach for interactive refraction" (SIGGRAPH):
//   P2 = P1 + d~ T1,  d~ = (theta_t / theta_i) d_V + (1 - theta_t / theta_i) d_N,
//   N2 = the back faces' normal at P2's pixel,  T2 = refract(T1, -N2, n_inside / n_outside).
// d_V comes from the back-face layer at this pixel; d_N, the distance to the far side along -N,
// is precomputed per vertex by ray casting (a static mesh) and interpolated (v_normal_distance).
// Absorption uses d~, Wyman's estimate of the refracted path (too short at grazing incidence).
#include "multiple_refraction/wyman_distance.glsl"
in float v_normal_distance;

RefractionExit wyman_exit(vec3 P, vec3 I, vec3 N, vec3 t, float eta) {
    if (!gl_FrontFacing) return exit_none(P, t);
    float d_v = heightfield_view_thickness(P);
    if (d_v < 0.0) return exit_lost(t, 0.0);
    float theta_i = acos(clamp(-dot(I, N), 0.0, 1.0));
    float theta_t = acos(clamp(-dot(t, N), 0.0, 1.0));
    float d = wyman_distance(theta_i, theta_t, eta, d_v, v_normal_distance);
    vec2 xy;
    if (!heightfield_window(P + d * t, xy)) return exit_lost(t, d_v);
    vec4 b = heightfield_sample(u_backfaces, xy);
    if (b.w <= 0.0 || dot(b.xyz, b.xyz) < 1e-16) return exit_lost(t, d_v);
    return exit_found(t, normalize(b.xyz), d);
}

vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    return image_space_radiance(P, wyman_exit(P, I, N, t, eta), eta, path_length);
}

vec3 refraction_exit(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    return image_space_exit(wyman_exit(P, I, N, t, eta), eta, path_length);
}
