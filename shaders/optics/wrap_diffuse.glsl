// Wrap lighting (Green 2004, GPU Gems 1 ch. 16; PHYSICS.md section 8): D = max(0, (N.L + w)/(1 + w)),
// w in [0, 1], w = 0 is Lambert's max(0, N.L). Light "wraps" past the terminator, as scattered light
// does; not energy conserving: it integrates to pi (1 + w) over the sphere instead of pi.
// wrap_diffuse_normalised divides once more by (1 + w), Hill 2011's energy-conserving form.

float wrap_diffuse(float n_dot_l, float w) {
    return max((n_dot_l + w) / (1.0 + w), 0.0);
}

float wrap_diffuse_normalised(float n_dot_l, float w) {
    return wrap_diffuse(n_dot_l, w) / (1.0 + w);
}
