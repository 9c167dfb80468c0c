// Fresnel amplitude coefficients of a smooth dielectric (pbrt-v3 FrDielectric; PHYSICS.md section 3),
// in a form that stays finite for every positive finite float32 index (no eta^2 that overflows):
//   a = n1/m, b = n2/m with m = max(n1, n2);  sin(theta_t) = (a/b) sin(theta_i), TIR when a si >= b;
//   ct = sqrt((1 - st)(1 + st));  rs = (a ci - b ct)/(a ci + b ct),  rp = (b ci - a ct)/(b ci + a ct);
//   1 - rs^2 = 4 a b ci ct / (a ci + b ct)^2 (and likewise for p), so 1 - R never cancels.
// state: 0 index matched (|n1 - n2| <= 1e-6 max(n1, n2): no interface), 1 total internal reflection,
// 2 refracted. ior 1e20 gives |rs| = |rp| = 1 (R = 1), never 0/0 hidden by a clamp.

void fresnel_amplitudes(float cos_i, float n1, float n2, out float rs, out float rp, out float ts2, out float tp2,
                        out int state) {
    rs = 0.0; rp = 0.0; ts2 = 1.0; tp2 = 1.0;
    float m = max(n1, n2);
    if (abs(n1 - n2) <= 1e-6 * m) { state = 0; return; }
    float ci = clamp(cos_i, 0.0, 1.0);
    float a = n1 / m;
    float b = n2 / m;                            // in [0, 1], the larger is exactly 1
    float si = sqrt(max(1.0 - ci * ci, 0.0));
    ts2 = 0.0; tp2 = 0.0; rs = 1.0; rp = 1.0;
    if (a * si >= b) { state = 1; return; }      // total internal reflection (b = 0 included)
    state = 2;
    float st = a * si / b;                       // < 1 here
    float ct = sqrt((1.0 - st) * (1.0 + st));
    float ds = a * ci + b * ct;
    float dp = b * ci + a * ct;
    rs = ds > 0.0 ? (a * ci - b * ct) / ds : -1.0;   // grazing with n1 << n2: |r| -> 1
    rp = dp > 0.0 ? (b * ci - a * ct) / dp : -1.0;
    float q = 4.0 * a * ci * b * ct;
    ts2 = ds > 0.0 ? q / ds / ds : 0.0;
    tp2 = dp > 0.0 ? q / dp / dp : 0.0;
}
