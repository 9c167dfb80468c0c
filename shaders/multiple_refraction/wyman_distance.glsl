// Wyman 2005, "An approximate image-space approach for interactive refraction" (SIGGRAPH):
//   d~ = (theta_t / theta_i) d_V + (1 - theta_t / theta_i) d_N,  theta_t / theta_i -> eta as theta_i -> 0,
// d_V: front-to-back distance along the view ray; d_N: precomputed distance to the far side along -N.

float wyman_distance(float theta_i, float theta_t, float eta, float d_v, float d_n) {
    float ratio = theta_i > 1e-4 ? theta_t / theta_i : eta;   // 0/0 at normal incidence
    return ratio * d_v + (1.0 - ratio) * d_n;
}
