// Jensen, Marschner, Levoy & Hanrahan 2001, "A Practical Model for Subsurface Light Transport"
// (PHYSICS.md section 8): the dipole diffuse reflectance profile
//   R_d(r) = alpha'/(4 pi) [z_r (1 + sigma_tr d_r) e^(-sigma_tr d_r)/d_r^3 + z_v (1 + sigma_tr d_v) e^(-sigma_tr d_v)/d_v^3],
//   sigma_t' = sigma_a + sigma_s', alpha' = sigma_s'/sigma_t' (scattering over extinction: the slide's
//   "absorption over scattering" is wrong, statement 9), sigma_tr = sqrt(3 sigma_a sigma_t'),
//   z_r = 1/sigma_t', z_v = z_r (1 + 4A/3), A = (1 + F_dr)/(1 - F_dr), d = sqrt(r^2 + z^2),
//   F_dr = -1.440/eta^2 + 0.710/eta + 0.668 + 0.0636 eta (fitted for 1 <= eta <= 3).
// Finite at r = 0 (z_r > 0); sigma_a = 0 gives sigma_tr = 0, still integrable. sigma_t' = 0 (a
// vacuum) has no albedo: the CPU rejects it, the GLSL keeps it finite.

float jensen_fdr(float eta) {
    return -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta;
}

float dipole_rd(float r, float sigma_a, float sigma_s_prime, float eta) {
    float sigma_t = max(sigma_a + sigma_s_prime, 1e-30);
    float alpha = sigma_s_prime / sigma_t;
    float f = jensen_fdr(eta);
    float A = (1.0 + f) / (1.0 - f);
    float sigma_tr = sqrt(3.0 * sigma_a * sigma_t);
    float z_r = 1.0 / sigma_t;
    float z_v = z_r * (1.0 + 4.0 / 3.0 * A);
    float d_r = sqrt(r * r + z_r * z_r);
    float d_v = sqrt(r * r + z_v * z_v);
    float real_source = z_r * (1.0 + sigma_tr * d_r) * exp(-sigma_tr * d_r) / (d_r * d_r * d_r);
    float virtual_source = z_v * (1.0 + sigma_tr * d_v) * exp(-sigma_tr * d_v) / (d_v * d_v * d_v);
    return alpha / (4.0 * 3.14159265358979323846) * (real_source + virtual_source);
}
