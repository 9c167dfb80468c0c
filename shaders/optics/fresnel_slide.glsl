// The slide's sin/tan Fresnel form and its Schlick, for teaching only (PHYSICS.md statements 4, 5).
// Corrected sin/tan form:  R = 1/2 [sin^2(theta - phi)/sin^2(theta + phi) + tan^2(theta - phi)/tan^2(theta + phi)],
//   phi = asin(sin(theta) / n), n = n2/n1. It is 0/0 at theta = 0 and undefined beyond the
//   critical angle (asin of a number > 1): render with fresnel_exact, never with this.
// As printed (three errors): R = 1/2 sin^2(phi - theta)/sin^2(phi + theta) - tan^2(phi - theta)/tan^2(phi + theta),
//   phi = asin(theta / n): the 1/2 covers one term, the sign is minus, asin takes the angle.
// Schlick as printed: R = R0 + (1 - R0)^5 cos^5 (the exponent belongs on (1 - cos)).
// phi enters through sin(phi) and cos(phi) = sqrt(1 - sin^2 phi) and the angle-sum identities:
// GLSL asin is loosely specified (Mesa llvmpipe's is off by up to 4e-4, measured), which
// alone would exceed the twin tolerance. A NaN from sqrt(< 0) marks the undefined asin.

float fresnel_sin_tan(float theta, float n) {
    float st = sin(theta), ct = cos(theta);
    float sp = st / n, cp = sqrt(1.0 - sp * sp);        // phi = asin(sin(theta) / n)
    float s_minus = st * cp - ct * sp, s_plus = st * cp + ct * sp;    // sin(theta -+ phi)
    float c_minus = ct * cp + st * sp, c_plus = ct * cp - st * sp;    // cos(theta -+ phi)
    float s = s_minus / s_plus;
    float t = (s_minus / c_minus) / (s_plus / c_plus);
    return 0.5 * (s * s + t * t);
}

float fresnel_sin_tan_slide(float theta, float n) {
    float st = sin(theta), ct = cos(theta);
    float sp = theta / n, cp = sqrt(1.0 - sp * sp);     // the slide's phi = asin(theta / n)
    float s_minus = sp * ct - cp * st, s_plus = sp * ct + cp * st;    // sin(phi -+ theta)
    float c_minus = cp * ct + sp * st, c_plus = cp * ct - sp * st;    // cos(phi -+ theta)
    float s = s_minus / s_plus;
    float t = (s_minus / c_minus) / (s_plus / c_plus);
    return 0.5 * s * s - t * t;
}

float fresnel_schlick_slide(float cos_i, float r0) {
    float c = clamp(cos_i, 0.0, 1.0);
    float a = 1.0 - r0;
    float a2 = a * a, c2 = c * c;
    return r0 + a2 * a2 * a * c2 * c2 * c;
}
