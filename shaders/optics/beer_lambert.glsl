// Beer-Lambert absorption (PHYSICS.md section 5): T = exp(-sigma d) per channel, with sigma
// derived on the CPU in float64 from the user's colour at a depth, sigma = -ln(color) / depth.
// sigma * d is capped at 80 so T stays a normal float (exp(-88) is already denormal);
// d < 0 from depth precision is clamped to 0, so zero thickness gives T = 1 exactly.
// d is also capped at 3e38 (finite), so no medium (sigma = 0) transmits everything even along an
// infinite path: exp(-0 * inf) is defined here as 1, in GLSL and in the twin (0 * inf would be
// NaN, and min() with NaN is undefined).

vec3 beer_lambert(vec3 sigma, float d) {
    float s = min(max(d, 0.0), 3.0e38);
    return exp(-min(sigma * s, vec3(80.0)));
}

// The slide's "user specifies the transmittance colour T at a depth" (statement 7):
// sigma = -ln(color) / depth per channel, so that beer_lambert(sigma, depth) == color. Colours
// are LINEAR; black is clamped to 1e-4 so sigma stays finite (inf * 0 would be NaN at d = 0).
// The renderer derives sigma on the CPU in float64 (glfx.optics.absorption_sigma).
vec3 absorption_sigma(vec3 color, float depth) {
    return -log(clamp(color, vec3(1e-4), vec3(1.0))) / depth;
}
