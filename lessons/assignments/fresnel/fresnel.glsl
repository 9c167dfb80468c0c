// Assignment "fresnel": Fresnel reflectance of a smooth dielectric (slides "Fresnel Reflectance").
// Write the two functions below. glfx composes this file into its chunk optics/fresnel.glsl,
// so the lessons' glass (options fresnel="schlick" and fresnel="exact") uses your code.
//
//   cos_i  cosine of the angle of incidence, in [0, 1] (clamp it: callers may pass 1 + 1 ulp)
//   n1     index of refraction on the incident side (air = 1.0)
//   n2     index of refraction on the far side (glass = 1.5)
// Both return the reflectance R in [0, 1]; 1 - R is transmitted.
//
// Check your work with:   glfx check .

// Schlick's approximation:  R = R0 + (1 - R0) (1 - c)^5,  R0 = ((n1 - n2) / (n1 + n2))^2.
// Careful: the slide prints the exponent in the wrong place. Leaving the denser medium
// (n1 > n2), c must be cos(theta_t), and beyond the critical angle there is no transmitted
// ray at all (total internal reflection). GLSL pow(x, y) is undefined for x < 0.
float fresnel_schlick(float cos_i, float n1, float n2) {
    // TODO: your code here
    return 0.0;
}

// The exact unpolarised reflectance: the average of the s and p reflectances,
//   rs = (n1 ci - n2 ct) / (n1 ci + n2 ct),   rp = (n2 ci - n1 ct) / (n2 ci + n1 ct),
// with ct = cos(theta_t) from Snell's law. Handle total internal reflection, and equal
// indices (n1 == n2: no interface, R = 0) before dividing.
float fresnel_exact(float cos_i, float n1, float n2) {
    // TODO: your code here
    return 0.0;
}
