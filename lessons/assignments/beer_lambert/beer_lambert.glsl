// Assignment "beer_lambert": absorption inside coloured glass (slide "Basic Transmittance").
// Write the two functions below. glfx composes this file into its chunk
// optics/beer_lambert.glsl, and the lessons' absorbing glass uses your beer_lambert().
//
// Beer-Lambert: T = exp(-alpha' c d). For rendering, the user picks the transmittance colour T
// reached at a depth, and the absorption coefficient sigma = alpha' c follows per channel.
// All colours are LINEAR RGB (not sRGB picker values), each channel in [0, 1].
//
// Check your work with:   glfx check .

// sigma per channel such that a ray of length depth keeps exactly the colour:
// beer_lambert(absorption_sigma(color, depth), depth) == color. GLSL log() is the natural log.
// A black channel would need sigma = infinity (ln 0): clamp the colour to [1e-4, 1] first, so
// sigma stays finite (infinity times a zero thickness is NaN).
vec3 absorption_sigma(vec3 color, float depth) {
    // TODO: your code here
    return vec3(0.0);
}

// Transmittance after a path of length d through a medium with coefficient sigma, per channel.
// A negative d (depth precision at silhouettes) counts as 0, so T never exceeds 1. Cap sigma d
// at 80 so T stays a normal float (exp(-88) is already a denormal that may flush to zero).
vec3 beer_lambert(vec3 sigma, float d) {
    // TODO: your code here
    return vec3(1.0);
}
