// Diffuse transmittance of a slab of thickness s in diffusion theory (Ishimaru 1978, ch. 9; the extrapolated
// boundaries of the dipole, z_b = (z_v - z_r)/2 = 2AD beyond each face): light refracted in is first scattered
// at depth z with density sigma' e^(-sigma' z), sigma' = 1/z_r = sigma_t' (not at one depth z_r: thin slabs need
// the spread), and a plane source at z sends sinh(k (z + z_b)) / sinh(k (s + 2 z_b)) of its light out of the far
// face, k = sigma_tr:
//   T(s) = alpha' sigma' / sinh(k (s + 2 z_b)) int_0^s e^(-sigma' z) sinh(k (z + z_b)) dz
//        = alpha' sigma'/2 [e^(k z_b) (e^((k - sigma') s) - 1)/(k - sigma') + e^(-k z_b) (e^(-(k + sigma') s) - 1)/(k + sigma')]
//          / sinh(k (s + 2 z_b)),
// written with e^(-k (s + 2 z_b)) factored out (no overflow); k is kept >= 1e-3 sigma' (no absorption: the
// limit) and below 0.999 sigma' (3 sigma_a < sigma_t', an albedo alpha' > 2/3, the model's range).
// Plus the light that crosses without a reduced scattering event, e^(-sigma' s) (similarity theory: forward
// scattering counted as none), so T(0) = 1 and a thin part passes what the float64 slab walk passes (within
// ~10 % for s >= 0.3 transport mean free paths; tests/test_sss_traced.py). It holds for alpha' > 2/3.

vec3 slab_transmittance(float s, vec3 sigma_tr, vec3 z_r, vec3 z_v, vec3 alpha_prime) {
    vec3 sp = 1.0 / z_r;
    vec3 k = clamp(sigma_tr, 1e-3 * sp, 0.999 * sp);
    vec3 z_b = 0.5 * (z_v - z_r);
    float d = max(s, 0.0);
    vec3 L = d + 2.0 * z_b;
    vec3 grow = exp(-k * (d + z_b)) * (exp((k - sp) * d) - 1.0) / (k - sp);     // e^(k z_b) term times e^(-k L)
    vec3 decay = exp(-k * (L + z_b)) * (exp(-(k + sp) * d) - 1.0) / (k + sp);  // e^(-k z_b) term times e^(-k L)
    return alpha_prime * sp * (grow + decay) / (1.0 - exp(-2.0 * k * L)) + exp(-sp * d);
}
