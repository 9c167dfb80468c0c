// Ramamoorthi & Hanrahan 2001, "An efficient representation for irradiance environment maps":
// E(N) = max(0, sum_i c_i Y_i(N)) + sum_lights color max(0, N . -direction),  c_i = A_l L_lm
// (nine real SH coefficients, A = pi, 2pi/3, pi/4), and a Lambertian surface leaves
// L = albedo(P) / pi * E (a white environment gives the albedo exactly). No shadows.
// albedo(P): u_color, or in the odd cells of a world-space checker of cell u_checker_size
// (> 0) the second albedo. Under water (USE_CAUSTICS) the lights arrive through the caustic map
// (surface/opaque.glsl adds it), not directly. Twins: glfx.envmap_irradiance (sh9_basis, checker; diffuse_radiance for the whole).
// Used by the surface pass (surface/opaque.glsl) and by the tracer at a diffuse hit.
#include "common/constants.glsl"
uniform vec3 u_sh9[9];                  // A_l L_lm of the scene's environment (glfx.envmap_irradiance.sh9_coefficients)
#if defined(DIFFUSE_LIGHTS) && !defined(USE_CAUSTICS)
uniform vec3 u_diffuse_light_to[DIFFUSE_LIGHTS];     // unit, toward each light
uniform vec3 u_diffuse_light_color[DIFFUSE_LIGHTS];  // irradiance on a surface facing it
#endif

// Real spherical harmonic `index` (0..8, order 00, 1-1, 10, 11, 2-2, 2-1, 20, 21, 22) at unit normal.
float sh9_basis(vec3 normal, int index) {
    float x = normal.x, y = normal.y, z = normal.z;
    if (index == 0) return 0.28209479177387814;
    if (index == 1) return 0.4886025119029199 * y;
    if (index == 2) return 0.4886025119029199 * z;
    if (index == 3) return 0.4886025119029199 * x;
    if (index == 4) return 1.0925484305920792 * x * y;
    if (index == 5) return 1.0925484305920792 * y * z;
    if (index == 6) return 0.31539156525252005 * (3.0 * z * z - 1.0);
    if (index == 7) return 1.0925484305920792 * x * z;
    return 0.5462742152960396 * (x * x - y * y);
}

// 1 in the odd cells of a checkerboard of cell `size` (world units), 0 in the even ones and
// everywhere when size <= 0.
float checker(vec3 position, float size) {
    if (!(size > 0.0)) return 0.0;
    vec3 c = floor(position / size);
    return mod(c.x + c.y + c.z, 2.0);
}

// The environment's and the lights' irradiance at unit normal N.
vec3 diffuse_irradiance(vec3 N) {
    vec3 e = vec3(0.0);
    for (int i = 0; i < 9; ++i) e += u_sh9[i] * sh9_basis(N, i);
    e = max(e, vec3(0.0));
#if defined(DIFFUSE_LIGHTS) && !defined(USE_CAUSTICS)
    for (int k = 0; k < DIFFUSE_LIGHTS; ++k) e += u_diffuse_light_color[k] * max(dot(N, u_diffuse_light_to[k]), 0.0);
#endif
    return e;
}

// Radiance leaving a Lambertian point P with unit normal N (on the lit side), albedo `a`, and
// `b` in the odd cells of a checker of cell `size` (size <= 0: no checker).
vec3 diffuse_lit(vec3 P, vec3 N, vec3 a, vec3 b, float size) {
    vec3 albedo = mix(a, b, checker(P, size));
    return albedo / PI * diffuse_irradiance(N);
}
