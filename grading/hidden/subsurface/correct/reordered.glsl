// Clamp before dividing; the normalised form by its own formula.
float wrap_diffuse(float n_dot_l, float w) {
    return max(n_dot_l + w, 0.0) / (1.0 + w);
}

float wrap_diffuse_normalised(float n_dot_l, float w) {
    return max((n_dot_l + w) / ((1.0 + w) * (1.0 + w)), 0.0);
}
