// Jensen, Marschner, Levoy & Hanrahan 2001, "A Practical Model for Subsurface Light Transport"
// (PHYSICS.md section 8): the dipole diffuse reflectance profile
//   R_d(r) = alpha'/(4 pi) [z_r (1 + sigma_tr d_r) e^(-sigma_tr d_r)/d_r^3 + z_v (1 + sigma_tr d_v) e^(-sigma_tr d_v)/d_v^3],
//   sigma_t' = sigma_a + sigma_s', alpha' = sigma_s'/sigma_t' (scattering over extinction: the slide's
//   "absorption over scattering" is wrong, statement 9), sigma_tr = sqrt(3 sigma_a sigma_t'),
//   z_r = 1/sigma_t', z_v = z_r (1 + 4A/3), A = (1 + F_dr)/(1 - F_dr), d = sqrt(r^2 + z^2),
//   F_dr = -1.440/eta^2 + 0.710/eta + 0.668 + 0.0636 eta (fitted for 1 <= eta <= 3).
// Finite at r = 0 (z_r > 0); sigma_a = 0 gives sigma_tr = 0, still integrable. Evaluated in units
// of z_r = 1/sigma_t' (rho = r sigma_t', tau = sigma_tr/sigma_t' = sqrt(3 sigma_a/sigma_t')):
//   R_d = alpha' sigma_t'^2/(4 pi) [(1 + tau dr) e^(-tau dr)/dr^3 + zv (1 + tau dv) e^(-tau dv)/dv^3],
//   dr = sqrt(rho^2 + 1), dv = sqrt(rho^2 + zv^2), zv = 1 + 4A/3,
// so no z_r^3 or d^3 overflows for a thin medium. sigma_t' = 0 (no medium, nothing scatters back)
// gives 0, as the twin does; so does rho beyond 1e18 (R_d < 1e-54 sigma_t'^2 there).

float jensen_fdr(float eta) {
    return -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta;
}

float dipole_rd(float r, float sigma_a, float sigma_s_prime, float eta) {
    float sigma_t = sigma_a + sigma_s_prime;
    float rho = abs(r) * sigma_t;
    if (!(sigma_t > 0.0) || rho > 1e18) return 0.0;
    float alpha = sigma_s_prime / sigma_t;
    float f = jensen_fdr(eta);
    float A = (1.0 + f) / (1.0 - f);
    float tau = sqrt(3.0 * sigma_a / sigma_t);           // sqrt(3 (1 - alpha')), without cancelling
    float zv = 1.0 + 4.0 / 3.0 * A;
    float dr = sqrt(rho * rho + 1.0);
    float dv = sqrt(rho * rho + zv * zv);
    float real_source = (1.0 + tau * dr) * exp(-tau * dr) / (dr * dr * dr);
    float virtual_source = zv * (1.0 + tau * dv) * exp(-tau * dv) / (dv * dv * dv);
    return alpha * sigma_t / (4.0 * 3.14159265358979323846) * sigma_t * (real_source + virtual_source);
}
