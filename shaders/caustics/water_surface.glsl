// Analytic water surface, a sum of travelling sines (PHYSICS.md section 7, the oracle's surface):
//   h(x, z, t) = sum_i A_i sin(k_i . (x, z) - omega_i t + phi_i),   N = normalize(-dh/dx, 1, -dh/dz)
// The waves are compile-time constants (glfx.caustics.WaterSurface.defines()): WATER_WAVE_COUNT,
// WATER_WAVES (one vec4 (A, k_x, k_z, phi) per wave) and WATER_OMEGA (omega per wave, rad/s).
// float32: a phase of size p is rounded by ~6e-8 p, so keep |k.x| and |omega t| below ~1e4.
#if !defined(WATER_WAVE_COUNT) || !defined(WATER_WAVES) || !defined(WATER_OMEGA)
#error "caustics/water_surface.glsl needs WATER_WAVE_COUNT, WATER_WAVES and WATER_OMEGA (WaterSurface.defines())"
#endif

const vec4 water_waves[] = WATER_WAVES;
const float water_omega[] = WATER_OMEGA;

float water_height(float x, float z, float t) {
    float h = 0.0;
    for (int i = 0; i < WATER_WAVE_COUNT; ++i) {
        vec4 w = water_waves[i];
        h += w.x * sin(w.y * x + w.z * z + (w.w - water_omega[i] * t));
    }
    return h;
}

vec2 water_gradient(float x, float z, float t) {
    vec2 g = vec2(0.0);
    for (int i = 0; i < WATER_WAVE_COUNT; ++i) {
        vec4 w = water_waves[i];
        g += w.x * cos(w.y * x + w.z * z + (w.w - water_omega[i] * t)) * w.yz;
    }
    return g;
}

vec3 water_normal(float x, float z, float t) {
    vec2 g = water_gradient(x, z, t);
    return normalize(vec3(-g.x, 1.0, -g.y));
}
