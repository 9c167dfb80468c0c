// Caustic light on a receiver under water (slide "Water Caustics"; PHYSICS.md section 7): the
// irradiance E(x, z) of the caustics pass (caustics[i], over the square patch u_caustic_patch =
// (x_min, z_min, side), image row 0 at z_min), sampled bilinearly where an upward face lies over
// the patch; a Lambertian receiver of albedo a adds L = a / pi * E.
#include "common/constants.glsl"
uniform sampler2D u_caustics;
uniform vec3 u_caustic_patch;

vec3 caustic_irradiance(vec3 P, vec3 N) {
    vec2 uv = (P.xz - u_caustic_patch.xy) / u_caustic_patch.z;
    bool over = all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)));
    // the map was drawn with NDC y = 1 - 2 v (row 0 at z_min after the read-back flip): t = 1 - v
    return over && N.y > 0.5 ? texture(u_caustics, vec2(uv.x, 1.0 - uv.y)).rgb : vec3(0.0);
}
