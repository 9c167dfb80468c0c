// Guardado & Sanchez-Crespo, "Rendering Water Caustics", GPU Gems 1 ch. 2 (PHYSICS.md section 7):
// from a floor point go straight up to the wave, refract the vertical ray out of the water
// ("Snell's law in reverse", eta = 1.333), and let its angle to the sun index a sun texture:
//   angle = atan(|T x s|, T . s),  T = refract(u, -N, n_water),  s = -Light.direction,
//   u = -refract(-s, +Y, 1 / n_water): up along the sun's in-water ray over flat water
//   (pi/2 on total internal reflection; the slide's zenith sun is s = +Y: atan(|T.xz|, T.y))
//   sun(angle) = 1 (disc, radius 0.265 deg), HALO_LEVEL (1 - u)^2 out to the halo (~10x), 0 beyond.
// Aesthetic: no focusing, no energy balance. The slide also fixes the sun at the zenith; the
// correction looks toward the light's own direction, from the surface point the sun's in-water
// ray over flat water would reach the floor from (programs/caustics_gsc.vert).

const float GSC_NO_SUN = 1.5707963267948966;
const float GSC_HALO_LEVEL = 0.25;

// The reverse ray leaves the floor along the sun's ray refracted by flat water, reversed:
// u = -refract(-s, +Y, 1 / eta) (+Y for the zenith sun), so flat water sees the sun at angle 0.
float gsc_angle(vec3 N, float eta, vec3 s) {
    vec3 u = -refract(-s, vec3(0.0, 1.0, 0.0), 1.0 / eta);
    vec3 T = refract(u, -N, eta);
    bool total_internal_reflection = T == vec3(0.0);
    if (total_internal_reflection) return GSC_NO_SUN;
    return atan(length(cross(T, s)), dot(T, s));
}

float gsc_sun(float angle, float sun_radius, float halo_radius) {
    if (angle <= sun_radius) return 1.0;
    float u = clamp((angle - sun_radius) / (halo_radius - sun_radius), 0.0, 1.0);
    return GSC_HALO_LEVEL * (1.0 - u) * (1.0 - u);
}
