// The slide's form with the radicand expanded: 1 - n^2 (1 - (L.N)^2).
vec3 refract_bec97(vec3 L, vec3 N, float n) {
    float c = dot(L, N);
    float radicand = 1.0 - n * n * (1.0 - c * c);
    if (radicand < 0.0) {
        return vec3(0.0);
    }
    return (n * c - sqrt(radicand)) * N - n * L;
}
