// Fresnel reflectance of a smooth dielectric, unpolarised (PHYSICS.md section 3).
// Exact, robust cosine form (pbrt FrDielectric):
//   rs = (n1 ci - n2 ct)/(n1 ci + n2 ct),  rp = (n2 ci - n1 ct)/(n2 ci + n1 ct),  R = (rs^2 + rp^2)/2
// Schlick 1994, corrected: R = R0 + (1 - R0)(1 - c)^5 with c = cos(theta_t) when n1 > n2.
// ci = cos(theta_i) = -dot(N, I), clamped to [0, 1] here. Robust for any positive finite index:
// ior 1e20 gives R = 1 in GLSL and in the float64 twin (optics/fresnel_amplitudes.glsl, the same
// form, serves the polarised forms and the radiance scale).

// Both forms scale the indices by the larger (a = n1/m, b = n2/m), find TIR as a sin(theta_i) >= b and
// cos(theta_t) as sqrt((1 - st)(1 + st)): no eta^2 overflows, so any positive finite index is fine.

float fresnel_exact(float cos_i, float n1, float n2) {
    float m = max(n1, n2);
    if (abs(n1 - n2) <= 1e-6 * m) return 0.0;            // eta == 1: no interface (and no 0/0)
    float ci = clamp(cos_i, 0.0, 1.0);
    float a = n1 / m;
    float b = n2 / m;                                     // in [0, 1], the larger exactly 1
    float si = sqrt(max(1.0 - ci * ci, 0.0));
    bool total_internal_reflection = a * si >= b;         // sin(theta_t) = (a/b) si >= 1 (b = 0 included)
    if (total_internal_reflection) return 1.0;
    float st = a * si / b;
    float k = (1.0 - st) * (1.0 + st);                    // cos^2(theta_t), > 0 here
    float ct = sqrt(k);
    float ds = a * ci + b * ct;
    float dp = b * ci + a * ct;
    float rs = ds > 0.0 ? (a * ci - b * ct) / ds : -1.0;  // grazing with n1 << n2: |r| -> 1
    float rp = dp > 0.0 ? (b * ci - a * ct) / dp : -1.0;
    return clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0);    // |rs|, |rp| <= 1: nothing to hide
}

float fresnel_schlick(float cos_i, float n1, float n2) {
    float m = max(n1, n2);
    if (abs(n1 - n2) <= 1e-6 * m) return 0.0;             // eta == 1: no interface, no rim
    float a = n1 / m;
    float b = n2 / m;
    float r0 = (a - b) / (a + b);
    r0 *= r0;
    float c = clamp(cos_i, 0.0, 1.0);
    if (n1 > n2) {                                        // leaving the denser medium: use theta_t
        float si = sqrt(max(1.0 - c * c, 0.0));
        bool total_internal_reflection = si >= b;         // a = 1: sin(theta_t) = si / b >= 1
        if (total_internal_reflection) return 1.0;
        float st = si / b;
        c = sqrt((1.0 - st) * (1.0 + st));
    }
    float x = clamp(1.0 - c, 0.0, 1.0);                   // pow(x, 5) is undefined for x < 0
    float x2 = x * x;
    return r0 + (1.0 - r0) * x2 * x2 * x;
}
