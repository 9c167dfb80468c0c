// Barre-Brisebois & Bouchard 2011 (GDC, Frostbite: "Approximating Translucency for a Fast, Cheap and
// Convincing Subsurface Scattering Look"): the back light I = saturate(V . -L_t)^p * scale with
// L_t = L + N delta, the light vector bent toward the normal (not renormalised, as in the original).
// V toward the eye, L toward the light, N outward; p > 0 (pow(0, p <= 0) is undefined).

float frostbite_back_light(vec3 V, vec3 L, vec3 N, float distortion, float power, float scale) {
    vec3 bent = L + N * distortion;
    return pow(clamp(dot(V, -bent), 0.0, 1.0), power) * scale;
}
