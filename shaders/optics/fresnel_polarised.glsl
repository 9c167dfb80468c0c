// Fresnel reflectance per polarisation (pveducation.org/node/656; PHYSICS.md section 3):
//   s (TE): R_s = rs^2, rs = (n1 ci - n2 ct)/(n1 ci + n2 ct)
//   p (TM): R_p = rp^2, rp = (n2 ci - n1 ct)/(n2 ci + n1 ct), zero at Brewster's angle atan(n2/n1)
// with ct = sqrt(1 - (n1/n2)^2 (1 - ci^2)). (R_s + R_p)/2 is fresnel_exact. Hard cases as in
// fresnel_exact: index matched -> 0, total internal reflection -> 1, cos_i clamped to [0, 1].

float fresnel_s(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) return 0.0;                 // eta == 1: no interface (and no 0/0)
    float ci = clamp(cos_i, 0.0, 1.0);
    float eta = n1 / n2;
    float k = 1.0 - eta * eta * (1.0 - ci * ci);
    bool total_internal_reflection = k <= 0.0;
    if (total_internal_reflection) return 1.0;
    float ct = sqrt(k);
    float rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
    return clamp(rs * rs, 0.0, 1.0);
}

float fresnel_p(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) return 0.0;
    float ci = clamp(cos_i, 0.0, 1.0);
    float eta = n1 / n2;
    float k = 1.0 - eta * eta * (1.0 - ci * ci);
    bool total_internal_reflection = k <= 0.0;
    if (total_internal_reflection) return 1.0;
    float ct = sqrt(k);
    float rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    return clamp(rp * rp, 0.0, 1.0);
}
