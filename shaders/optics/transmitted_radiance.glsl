// Radiance across one interface (PHYSICS.md statement 6; pbrt-v3 section 8.2):
//   L_t = (1 - R(theta_i)) (n2/n1)^2 L_i,  n1 on the side the light comes from.
// Radiance, not flux: L/n^2 is invariant, so light entering a denser medium is compressed into
// a smaller solid angle. Through a closed object in air the factors of the two crossings cancel,
// leaving (1 - R_in)(1 - R_out). Zero under total internal reflection.
#include "optics/fresnel_amplitudes.glsl"   // directly: a student's optics/fresnel.glsl may replace that chunk

// 1 - R is formed as a product ((ts^2 + tp^2)/2, optics/fresnel_amplitudes.glsl), so a huge index
// ratio gives its large finite value, not (1 - 1) * inf.
float transmitted_radiance_scale(float cos_i, float n1, float n2) {
    float rs, rp, ts2, tp2;
    int state;
    fresnel_amplitudes(cos_i, n1, n2, rs, rp, ts2, tp2, state);
    if (state == 1) return 0.0;                           // total internal reflection
    float ratio = n2 / n1;
    return (0.5 * (ts2 + tp2) * ratio) * ratio;
}
