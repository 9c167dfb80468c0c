// Snell's law with the angles themselves: theta_t = asin(n sin(theta_i)).
vec3 refract_bec97(vec3 L, vec3 N, float n) {
    float ci = clamp(dot(L, N), -1.0, 1.0);
    float ti = acos(ci);
    float st = n * sin(ti);
    if (st > 1.0) {
        return vec3(0.0);
    }
    float tt = asin(st);
    vec3 side = L - ci * N;
    float len = length(side);
    vec3 b = len > 1e-7 ? side / len : vec3(0.0);
    return -cos(tt) * N - sin(tt) * b;
}
