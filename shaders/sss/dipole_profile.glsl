// Jensen et al. 2001's dipole from coefficients precomputed on the CPU in float64 (per channel):
//   R_d(r) = alpha'/(4 pi) sum_{z in z_r, z_v} z (1 + sigma_tr d) e^(-sigma_tr d)/d^3,  d = sqrt(r^2 + z^2),
// and its integral over the disc of radius r, in closed form (d(d) = r dr/d):
//   P(r) = int_0^r R_d 2 pi r' dr' = alpha'/2 sum_z (e^(-sigma_tr z) - z e^(-sigma_tr d)/d),
// whose limit P(inf) = alpha'/2 (1 + e^(-4/3 A sqrt(3(1 - alpha')))) e^(-sqrt(3(1 - alpha'))) is Jensen's total.

vec3 dipole_profile(float r, vec3 sigma_tr, vec3 z_r, vec3 z_v, vec3 alpha_prime) {
    vec3 d_r = sqrt(r * r + z_r * z_r);
    vec3 d_v = sqrt(r * r + z_v * z_v);
    vec3 real_source = z_r * (1.0 + sigma_tr * d_r) * exp(-sigma_tr * d_r) / (d_r * d_r * d_r);
    vec3 virtual_source = z_v * (1.0 + sigma_tr * d_v) * exp(-sigma_tr * d_v) / (d_v * d_v * d_v);
    return alpha_prime * 0.07957747154594767 * (real_source + virtual_source);   // 1/(4 pi)
}

vec3 dipole_cumulative(float r, vec3 sigma_tr, vec3 z_r, vec3 z_v, vec3 alpha_prime) {
    vec3 d_r = sqrt(r * r + z_r * z_r);
    vec3 d_v = sqrt(r * r + z_v * z_v);
    vec3 real_source = exp(-sigma_tr * z_r) - z_r * exp(-sigma_tr * d_r) / d_r;
    vec3 virtual_source = exp(-sigma_tr * z_v) - z_v * exp(-sigma_tr * d_v) / d_v;
    return 0.5 * alpha_prime * (real_source + virtual_source);
}
