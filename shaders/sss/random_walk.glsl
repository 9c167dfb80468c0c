// The random walk's pieces (shaders/sss/traced.glsl): O'Neill's PCG hash (Jarzynski & Olano 2020) as the
// generator, Henyey & Greenstein 1941's phase function p(cos) = (1 - g^2)/(4 pi (1 + g^2 - 2 g cos)^(3/2)) and its
// inverse CDF, and the refracted beam's Jacobian |ya x yb| / |((ya + s dta) x (yb + s dtb)) . t|.
const float SSS_MIN_SPREAD = 1e-2;    // a beam focused to less than 1 % of its area (a caustic) is capped there

// O'Neill's PCG hash (Jarzynski & Olano 2020, "Hash functions for GPU rendering", pcg): one 32-bit state per value.
uint pcg_hash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// The top 24 bits of pcg_hash(v) as a float in [0, 1) (exact in float32).
float pcg_unit(uint v) {
    return float(pcg_hash(v) >> 8u) * (1.0 / 16777216.0);
}

// Uniform in [0, 1): the top 24 bits of the next state.
float sss_random(inout uint state) {
    state = pcg_hash(state);
    return float(state >> 8u) * (1.0 / 16777216.0);
}

// Henyey & Greenstein 1941: p(cos) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos)^(3/2)), per steradian.
float hg_phase(float cos_theta, float g) {
    float d = 1.0 + g * g - 2.0 * g * cos_theta;
    return (1.0 - g * g) * 0.07957747154594767 / (d * sqrt(max(d, 1e-30)));
}

// Inverse CDF of HG in cos: cos = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g), isotropic 1 - 2u for |g| < 1e-3.
float hg_sample_cos(float u, float g) {
    if (abs(g) < 1e-3) return clamp(1.0 - 2.0 * u, -1.0, 1.0);
    float q = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
    return clamp((1.0 + g * g - q * q) / (2.0 * g), -1.0, 1.0);
}

// Cross-section of a refracted collimated beam: the surface element spanned by ya, yb (dA_y) over the beam's
// area across t after distance s, the edges moved by s (dta, dtb); 1 / cos(theta_t) at s = 0 for unit t.
float refracted_beam_ratio(vec3 ya, vec3 yb, vec3 dta, vec3 dtb, vec3 t, float s) {
    float surface = length(cross(ya, yb));
    float beam = abs(dot(cross(ya + s * dta, yb + s * dtb), t));
    return surface / max(beam, SSS_MIN_SPREAD * surface);
}

