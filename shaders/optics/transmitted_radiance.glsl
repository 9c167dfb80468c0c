// Radiance across one interface (PHYSICS.md statement 6; pbrt-v3 section 8.2):
//   L_t = (1 - R(theta_i)) (n2/n1)^2 L_i,  n1 on the side the light comes from.
// Radiance, not flux: L/n^2 is invariant, so light entering a denser medium is compressed into
// a smaller solid angle. Through a closed object in air the factors of the two crossings cancel,
// leaving (1 - R_in)(1 - R_out). Zero under total internal reflection.
#include "optics/fresnel.glsl"

float transmitted_radiance_scale(float cos_i, float n1, float n2) {
    float ratio = n2 / n1;
    return (1.0 - fresnel_exact(cos_i, n1, n2)) * ratio * ratio;
}
