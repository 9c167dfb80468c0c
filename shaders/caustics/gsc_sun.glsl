// Guardado & Sanchez-Crespo, "Rendering Water Caustics", GPU Gems 1 ch. 2 (PHYSICS.md section 7):
// from a floor point go straight up to the wave, refract the vertical ray out of the water
// ("Snell's law in reverse", eta = 1.333), and let its angle to the vertical index a sun texture:
//   angle = atan(|T.xz|, T.y),  T = refract(+Y, -N, n_water)   (pi/2 on total internal reflection)
//   sun(angle) = 1 (disc, radius 0.265 deg), HALO_LEVEL (1 - u)^2 out to the halo (~10x), 0 beyond.
// Aesthetic: assumes the sun at the zenith, no horizontal travel, no focusing, no energy balance.

const float GSC_NO_SUN = 1.5707963267948966;
const float GSC_HALO_LEVEL = 0.25;

float gsc_angle(vec3 N, float eta) {
    vec3 T = refract(vec3(0.0, 1.0, 0.0), -N, eta);
    bool total_internal_reflection = T == vec3(0.0);
    if (total_internal_reflection) return GSC_NO_SUN;
    return atan(length(T.xz), T.y);
}

float gsc_sun(float angle, float sun_radius, float halo_radius) {
    if (angle <= sun_radius) return 1.0;
    float u = clamp((angle - sun_radius) / (halo_radius - sun_radius), 0.0, 1.0);
    return GSC_HALO_LEVEL * (1.0 - u) * (1.0 - u);
}
