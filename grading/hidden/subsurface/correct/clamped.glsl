// clamp() where the reference uses max(), and Hill's form written out.
float wrap_diffuse(float n_dot_l, float w) {
    return clamp((n_dot_l + w) / (1.0 + w), 0.0, 1.0);
}

float wrap_diffuse_normalised(float n_dot_l, float w) {
    float s = 1.0 + w;
    return max(n_dot_l + w, 0.0) / (s * s);
}
