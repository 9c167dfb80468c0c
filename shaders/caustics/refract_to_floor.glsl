// Refraction toward the floor (PHYSICS.md section 7, forward mesh): T = refract(l, N, 1/1.333),
//   x1 = S + T (y_floor - S_y) / T_y.
// Entering water eta < 1, so T always exists (no total internal reflection). When T cannot reach
// the floor (a facet facing away from the light; TIR if eta > 1) the point below S is returned
// and caustic_weight() is 0 there, so no NaN or inf leaves this function.

vec3 refract_to_floor(vec3 S, vec3 N, vec3 light_dir, float eta, float floor_y) {
    vec3 T = refract(light_dir, N, eta);
    bool misses = dot(light_dir, N) >= 0.0 || T.y > -1e-6;
    if (misses) return vec3(S.x, floor_y, S.z);
    vec3 hit = S + T * ((floor_y - S.y) / T.y);
    return vec3(hit.x, floor_y, hit.z);
}
