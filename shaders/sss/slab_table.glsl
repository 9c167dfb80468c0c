// The float64 random walk's slab, tabulated (sss_attenuation="walk", sss/depth_map_lighting.glsl): what a slab of
// thickness s passes on, per unit irradiance at normal incidence, as pi times the radiance it sends out along the
// outside cosine mu (glfx.reference.sss.slab_walk_table: Fresnel in and out, Henyey-Greenstein, scattered light only;
// Ishimaru 1978 ch. 9 for the slab problem, the walk instead of diffusion, which fails for thin and weakly albedo'd
// slabs). Table u_slab_table: SSS_SLAB_BANDS texels wide (band j covers mu^2 in [j, j + 1] / bands, its value at the
// centre), SSS_SLAB_ROWS high (row i at s = s_max (i / (rows - 1))^2 per channel). Read bilinearly by texelFetch,
// clamped in mu; beyond s_max the last row decays as e^(-decay (s - s_max)) (decay: the diffusion's sigma_tr).
#ifndef SSS_SLAB_ROWS
#error "SSS_SLAB_ROWS (thicknesses of the walk's slab table) must be defined by the planner"
#endif
#ifndef SSS_SLAB_BANDS
#error "SSS_SLAB_BANDS (exit-cosine bands of the walk's slab table) must be defined by the planner"
#endif
uniform sampler2D u_slab_table;

vec3 slab_table_transmittance(float s, float mu, vec3 s_max, vec3 decay) {
    float d = max(s, 0.0);
    float m = clamp(mu, 0.0, 1.0);
    float x = clamp(m * m * float(SSS_SLAB_BANDS) - 0.5, 0.0, float(SSS_SLAB_BANDS - 1));
    int j = min(int(floor(x)), max(SSS_SLAB_BANDS - 2, 0));
    int j1 = min(j + 1, SSS_SLAB_BANDS - 1);
    float fx = x - float(j);
    vec3 T;
    for (int c = 0; c < 3; ++c) {
        float r = min(float(SSS_SLAB_ROWS - 1) * sqrt(d / s_max[c]), float(SSS_SLAB_ROWS - 1));
        int i = min(int(floor(r)), SSS_SLAB_ROWS - 2);
        float fy = r - float(i);
        float a = mix(texelFetch(u_slab_table, ivec2(j, i), 0)[c], texelFetch(u_slab_table, ivec2(j1, i), 0)[c], fx);
        float b = mix(texelFetch(u_slab_table, ivec2(j, i + 1), 0)[c],
                      texelFetch(u_slab_table, ivec2(j1, i + 1), 0)[c], fx);
        T[c] = mix(a, b, fy) * exp(-decay[c] * max(d - s_max[c], 0.0));
    }
    return T;
}
