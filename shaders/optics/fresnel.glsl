// Fresnel reflectance of a smooth dielectric, unpolarised (PHYSICS.md section 3).
// Exact, robust cosine form (pbrt FrDielectric):
//   rs = (n1 ci - n2 ct)/(n1 ci + n2 ct),  rp = (n2 ci - n1 ct)/(n2 ci + n1 ct),  R = (rs^2 + rp^2)/2
// Schlick 1994, corrected: R = R0 + (1 - R0)(1 - c)^5 with c = cos(theta_t) when n1 > n2.
// ci = cos(theta_i) = -dot(N, I), clamped to [0, 1] by the caller.

float fresnel_exact(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) return 0.0;                 // eta == 1: no interface (and no 0/0)
    float ci = clamp(cos_i, 0.0, 1.0);
    float eta = n1 / n2;
    float k = 1.0 - eta * eta * (1.0 - ci * ci);
    bool total_internal_reflection = k <= 0.0;
    if (total_internal_reflection) return 1.0;
    float ct = sqrt(k);
    float rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
    float rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    return clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0);
}

float fresnel_schlick(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) return 0.0;                 // eta == 1: no interface, no rim
    float r0 = (n1 - n2) / (n1 + n2);
    r0 *= r0;
    float c = clamp(cos_i, 0.0, 1.0);
    if (n1 > n2) {                                        // leaving the denser medium: use theta_t
        float e = n1 / n2;
        float k = 1.0 - e * e * (1.0 - c * c);
        bool total_internal_reflection = k <= 0.0;
        if (total_internal_reflection) return 1.0;
        c = sqrt(k);
    }
    float x = clamp(1.0 - c, 0.0, 1.0);                   // pow(x, 5) is undefined for x < 0
    float x2 = x * x;
    return r0 + (1.0 - r0) * x2 * x2 * x;
}
