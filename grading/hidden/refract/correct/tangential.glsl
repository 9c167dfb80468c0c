// Tangential and normal parts: t = -n (L - (L.N) N) - cos(theta_t) N, cos(theta_t) = sqrt(1 - |t_tan|^2).
vec3 refract_bec97(vec3 L, vec3 N, float n) {
    vec3 tangential = -n * (L - dot(L, N) * N);
    float s2 = dot(tangential, tangential);
    if (s2 > 1.0) {
        return vec3(0.0);
    }
    return tangential - sqrt(1.0 - s2) * N;
}
