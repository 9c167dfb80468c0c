// Caustic irradiance on the floor (PHYSICS.md section 7): E(x1) = E0 (1 - F) (A0/A1) exp(-sigma len),
// with A0 the beam cross-section caught by the source cell, A0 = (-l . N~) dA0, N~ = (-h_x, 1, -h_z):
//   caustic_weight = (1 - F(theta_i)) (cos(theta_i) / N_y) exp(-sigma len)   (times E0 and A0/A1).
// cos(theta_i) / N_y = -l . N~ is 1 for a sun at the zenith; a facet facing away gets 0.
#include "optics/fresnel.glsl"
#include "optics/beer_lambert.glsl"

vec3 caustic_weight(vec3 light_dir, vec3 N, float n_water, vec3 sigma, float path) {
    float ci = -dot(light_dir, N);
    if (ci <= 0.0) return vec3(0.0);
    float F = fresnel_exact(ci, 1.0, n_water);
    float beam = ci / max(N.y, 1e-6);
    return (1.0 - F) * beam * beer_lambert(sigma, path);
}
