// The focusing factor A0/A1 of the caustic mesh (PHYSICS.md section 7; the screen-space form is
// common in WebGL water demos, attribution unconfirmed):
//   A0/A1 = |det[dFdx(x0), dFdy(x0)]| / pixel_area   (fragment shader; x0 = source position),
//   A0/A1 = |A(a0, b0, c0)| / |A(a1, b1, c1)|          (geometry shader; per triangle).
// |.| counts folded (mirrored) sheets positively; a cusp (A1 -> 0) is clamped to max_ratio,
// also when the ratio is NaN or inf. Callers pass the derivatives, so this chunk has no dFdx.

float area_ratio(vec2 dsdx, vec2 dsdy, float pixel_area, float max_ratio) {
    float r = abs(dsdx.x * dsdy.y - dsdx.y * dsdy.x) / pixel_area;
    return r < max_ratio ? r : max_ratio;
}

float triangle_area_ratio(vec2 a0, vec2 b0, vec2 c0, vec2 a1, vec2 b1, vec2 c1, float max_ratio) {
    vec2 u0 = b0 - a0, v0 = c0 - a0, u1 = b1 - a1, v1 = c1 - a1;
    float A0 = 0.5 * abs(u0.x * v0.y - u0.y * v0.x);
    float A1 = 0.5 * abs(u1.x * v1.y - u1.y * v1.x);
    bool cusp = A1 * max_ratio <= A0;
    return cusp ? max_ratio : A0 / A1;
}
