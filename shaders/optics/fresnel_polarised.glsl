// Fresnel reflectance per polarisation (pveducation.org/node/656; PHYSICS.md section 3):
//   s (TE): R_s = rs^2, rs = (n1 ci - n2 ct)/(n1 ci + n2 ct)
//   p (TM): R_p = rp^2, rp = (n2 ci - n1 ct)/(n2 ci + n1 ct), zero at Brewster's angle atan(n2/n1)
// with ct = sqrt(1 - (n1/n2)^2 (1 - ci^2)). (R_s + R_p)/2 is fresnel_exact. Hard cases as in
// fresnel_exact: index matched -> 0, total internal reflection -> 1, cos_i clamped to [0, 1]; robust
// for any positive finite index (optics/fresnel_amplitudes.glsl).

#include "optics/fresnel_amplitudes.glsl"

float fresnel_s(float cos_i, float n1, float n2) {
    float rs, rp, ts2, tp2;
    int state;
    fresnel_amplitudes(cos_i, n1, n2, rs, rp, ts2, tp2, state);
    if (state == 0) return 0.0;                           // eta == 1: no interface (and no 0/0)
    bool total_internal_reflection = state == 1;
    if (total_internal_reflection) return 1.0;
    return min(rs * rs, 1.0);
}

float fresnel_p(float cos_i, float n1, float n2) {
    float rs, rp, ts2, tp2;
    int state;
    fresnel_amplitudes(cos_i, n1, n2, rs, rp, ts2, tp2, state);
    if (state == 0) return 0.0;
    bool total_internal_reflection = state == 1;
    if (total_internal_reflection) return 1.0;
    return min(rp * rp, 1.0);
}
