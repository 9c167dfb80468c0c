// Additive signed thickness (PHYSICS.md section 5): one pass, blend ONE, ONE into RG32F with
// no depth test and no culling; each fragment adds (s (t - t_ref), s), s = +1 for a back face
// (leaving), -1 for a front face (entering). For a closed mesh sum s = 0 and
//   d = sum s t  exactly;  t_ref (the object centre's distance) keeps the float32 sum small.
vec2 additive_term(float t, float t_ref, bool front) {
    float s = front ? -1.0 : 1.0;
    return vec2(s * (t - t_ref), s);
}

// d from the sums: the count must be 1 when the camera starts inside (the missing entry is the
// eye, t = 0) and 0 otherwise; any other count means the mesh leaks at this pixel (open, or
// clipped by the near plane), and the pixel gets d = 0.
float additive_thickness(vec2 acc, float t_ref, float start_inside) {
    float expected = start_inside > 0.5 ? 1.0 : 0.0;
    if (abs(acc.y - expected) > 0.5) return 0.0;
    return max(acc.x + expected * t_ref, 0.0);
}
