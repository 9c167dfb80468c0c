// One channel at a time, log(1 / c) and pow(e, -x).
float sigma_of(float c, float depth) {
    float cc = clamp(c, 1e-4, 1.0);
    return log(1.0 / cc) / depth;
}

vec3 absorption_sigma(vec3 color, float depth) {
    return vec3(sigma_of(color.r, depth), sigma_of(color.g, depth), sigma_of(color.b, depth));
}

vec3 beer_lambert(vec3 sigma, float d) {
    vec3 t;
    for (int i = 0; i < 3; ++i) {
        float x = sigma[i] * max(d, 0.0);
        t[i] = pow(2.718281828459045, -min(x, 80.0));
    }
    return t;
}
