// Green 2004 (GPU Gems 1 ch. 16) scatter band near the terminator: s = smoothstep(0, W, D) * smoothstep(2W, W, D)
// as printed; GLSL leaves smoothstep undefined for edge0 >= edge1, so the second factor is written
// 1 - smoothstep(W, 2W, D), the same curve. D is the wrapped diffuse term, W > 0 the band's half-width.

float scatter_band(float diffuse, float width) {
    float w = max(width, 1e-6);
    return smoothstep(0.0, w, diffuse) * (1.0 - smoothstep(w, 2.0 * w, diffuse));
}
