// The slide's [Bec97] form with L = -light_dir.
vec3 refract_to_floor(vec3 S, vec3 N, vec3 light_dir, float eta, float floor_y) {
    vec3 L = -light_dir;
    float w = eta * dot(L, N);
    float radicand = 1.0 + (w - eta) * (w + eta);
    vec3 below = vec3(S.x, floor_y, S.z);
    if (dot(light_dir, N) >= 0.0 || radicand < 0.0) {
        return below;
    }
    vec3 T = (w - sqrt(radicand)) * N - eta * L;
    if (T.y > -1e-6) {
        return below;
    }
    vec3 hit = S + T * ((floor_y - S.y) / T.y);
    return vec3(hit.x, floor_y, hit.z);
}
