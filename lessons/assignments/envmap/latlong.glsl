// Assignment "envmap": the lat-long environment-map lookup of Blinn & Newell 1976
// (slide "Blinn and Newell Method"). Write the two functions below. glfx composes this file into
// its chunk envmap/latlong.glsl, so every lat-long lookup of the lessons uses your code.
//
// Conventions (glfx's CONVENTIONS.md): world space is right-handed with +Y up. Row 0 of the
// image (v = 0) is straight up, the centre column (u = 0.5) looks down -Z, and u = 0.75 looks
// toward +X. u wraps around (0 and 1 are the same column).
//
// Check your work with:   glfx check .
#include "common/constants.glsl"   // PI, TWO_PI, INV_PI, INV_TWO_PI

// Texture coordinates (u, v) of the unit direction d:
//   u = 0.5 + atan(d.x, -d.z) / (2 pi),   v = atan(length(d.xz), d.y) / pi.
// GLSL's two-argument atan(y, x) is atan2. Prefer atan(length(d.xz), d.y) to acos(d.y): it keeps
// its precision near the poles. At a pole (length(d.xz) == 0) atan(0, 0) is undefined: return
// u = 0.5 there.
vec2 latlong_uv(vec3 d) {
    // TODO: your code here
    return vec2(0.0);
}

// The inverse: the unit direction that (u, v) looks along,
//   phi = 2 pi (u - 0.5),  theta = pi v,  d = (sin theta sin phi, cos theta, -sin theta cos phi).
vec3 latlong_dir(vec2 uv) {
    // TODO: your code here
    return vec3(0.0, 1.0, 0.0);
}
