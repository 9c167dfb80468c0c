// Refraction written out (the GLSL specification's formula), the floor reached per component.
vec3 refract_to_floor(vec3 S, vec3 N, vec3 light_dir, float eta, float floor_y) {
    float c = dot(N, light_dir);
    float k = 1.0 - eta * eta * (1.0 - c * c);
    if (c >= 0.0 || k < 0.0) {
        return vec3(S.x, floor_y, S.z);
    }
    vec3 T = eta * light_dir - (eta * c + sqrt(k)) * N;
    if (T.y > -1e-6) {
        return vec3(S.x, floor_y, S.z);
    }
    float s = (floor_y - S.y) / T.y;
    return vec3(S.x + s * T.x, floor_y, S.z + s * T.z);
}
