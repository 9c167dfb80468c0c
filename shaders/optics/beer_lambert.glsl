// Beer-Lambert absorption (PHYSICS.md section 5): T = exp(-sigma d) per channel, with sigma
// derived on the CPU in float64 from the user's colour at a depth, sigma = -ln(color) / depth.
// sigma * d is capped at 80 so T stays a normal float (exp(-88) is already denormal);
// d < 0 from depth precision is clamped to 0, so zero thickness gives T = 1 exactly.

vec3 beer_lambert(vec3 sigma, float d) {
    return exp(-min(sigma * max(d, 0.0), vec3(80.0)));
}
