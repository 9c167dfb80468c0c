// Refraction direction, Bec 1997 (Ray Tracing News 10(1)) in the slide's L-form, corrected
// (PHYSICS.md statement 2):  w = n (L.N),  k = sqrt(1 + (w - n)(w + n)),  t = (w - k) N - n L.
// L = -I points away from the surface, N is the unit normal on L's side, n = n1/n2 (GLSL's eta).
// (w - n)(w + n) = -n^2 sin^2(theta_i), so k is cos(theta_t) and t equals refract(-L, N, n);
// a negative radicand is total internal reflection and gives vec3(0), as refract() does.
// refract_bec97_slide is the formula AS PRINTED, k = n sqrt(...): |t| != 1 and the direction
// is wrong whenever n != 1. Teaching only.

vec3 refract_bec97(vec3 L, vec3 N, float n) {
    float w = n * dot(L, N);
    float radicand = 1.0 + (w - n) * (w + n);
    bool total_internal_reflection = radicand < 0.0;
    if (total_internal_reflection) return vec3(0.0);
    float k = sqrt(radicand);
    return (w - k) * N - n * L;
}

vec3 refract_bec97_slide(vec3 L, vec3 N, float n) {
    float w = n * dot(L, N);
    float radicand = 1.0 + (w - n) * (w + n);
    bool total_internal_reflection = radicand < 0.0;
    if (total_internal_reflection) return vec3(0.0);
    float k = n * sqrt(radicand);                        // the slide's extra factor n
    return (w - k) * N - n * L;
}
