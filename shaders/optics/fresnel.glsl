// Fresnel reflectance of a smooth dielectric, unpolarised (PHYSICS.md section 3).
// Exact, robust cosine form (pbrt FrDielectric):
//   rs = (n1 ci - n2 ct)/(n1 ci + n2 ct),  rp = (n2 ci - n1 ct)/(n2 ci + n1 ct),  R = (rs^2 + rp^2)/2
// Schlick 1994, corrected: R = R0 + (1 - R0)(1 - c)^5 with c = cos(theta_t) when n1 > n2.
// ci = cos(theta_i) = -dot(N, I), clamped to [0, 1] here. Robust for any positive finite index
// (optics/fresnel_amplitudes.glsl): ior 1e20 gives R = 1 in GLSL and in the float64 twin.

#include "optics/fresnel_amplitudes.glsl"

float fresnel_exact(float cos_i, float n1, float n2) {
    float rs, rp, ts2, tp2;
    int state;
    fresnel_amplitudes(cos_i, n1, n2, rs, rp, ts2, tp2, state);
    if (state == 0) return 0.0;                           // eta == 1: no interface (and no 0/0)
    bool total_internal_reflection = state == 1;
    if (total_internal_reflection) return 1.0;
    return min(0.5 * (rs * rs + rp * rp), 1.0);           // |rs|, |rp| <= 1: no NaN to hide
}

float fresnel_schlick(float cos_i, float n1, float n2) {
    float m = max(n1, n2);
    if (abs(n1 - n2) <= 1e-6 * m) return 0.0;             // eta == 1: no interface, no rim
    float a = n1 / m;
    float b = n2 / m;                                     // scaled: no overflow for any finite index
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
    float x = 1.0 - c;                                    // c in [0, 1]: x in [0, 1], pow not needed
    float x2 = x * x;
    return r0 + (1.0 - r0) * x2 * x2 * x;
}

#if defined(FRESNEL_EXACT)
float fresnel(float cos_i, float n1, float n2) { return fresnel_exact(cos_i, n1, n2); }
#elif defined(FRESNEL_SCHLICK)
float fresnel(float cos_i, float n1, float n2) { return fresnel_schlick(cos_i, n1, n2); }
#endif
