// The GLSL specification's refract(I, N, eta) written out with I = -L.
vec3 refract_bec97(vec3 L, vec3 N, float n) {
    vec3 I = -L;
    float c = dot(N, I);
    float k = 1.0 - n * n * (1.0 - c * c);
    if (k < 0.0) {
        return vec3(0.0);
    }
    return n * I - (n * c + sqrt(k)) * N;
}
