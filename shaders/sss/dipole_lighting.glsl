// Rung "dipole" (Jensen et al. 2001, integrated over the surface as in Dachsbacher & Stamminger 2003's
// translucent shadow maps): a light pass stores, per light-space texel, the first surface the light meets x_i
// and its Fresnel transmittance F_t(x_i); each texel carries the flux E F_t (2 extent / SSS_MAP_SIZE)^2
// into the object (its area ACROSS the beam: the cosine cancels). At P,
//   B = E_o P(rho) + sum_{texels, |x_i - P| >= rho} F_t(x_i) A_texel R_d(|x_i - P|),
//   sss_light = F_t(N.V)/pi B,
// where the disc |x_i - P| < rho around P, in which point samples of the 1/r^3 peak would be poor, is
// integrated in closed form (dipole_cumulative) with P's own transmitted irradiance E_o = F_t(N.L) max(N.L, 0).
// Every covered texel is visited: the cost is SSS_MAP_SIZE^2 profile evaluations per pixel and light,
// bounded by SSS_MAP_SIZE <= 128 (16384; a GPU watchdog resets drivers that run for seconds).
#include "optics/fresnel.glsl"
#include "sss/dipole_profile.glsl"
uniform sampler2D u_light_map;
uniform vec3 u_dipole_sigma_tr;
uniform vec3 u_dipole_z_r;
uniform vec3 u_dipole_z_v;
uniform vec3 u_dipole_alpha;
uniform float u_texel_area;
uniform float u_near_radius;
#ifndef SSS_MAP_SIZE
#error "SSS_MAP_SIZE (light-map texels per side) must be defined by the planner"
#elif SSS_MAP_SIZE > 128
#error "SSS_MAP_SIZE above 128: SSS_MAP_SIZE^2 iterations per pixel would trip a GPU watchdog (glfx.passes.translucent.DIPOLE_MAX_MAP)"
#endif

vec3 sss_light(int j, vec3 P, vec3 V, vec3 N, vec3 L) {
    float c = dot(N, L);
    float E_o = c > 0.0 ? (1.0 - fresnel_exact(c, 1.0, u_ior)) * c : 0.0;
    vec3 B = E_o * dipole_cumulative(u_near_radius, u_dipole_sigma_tr, u_dipole_z_r, u_dipole_z_v, u_dipole_alpha);
    for (int y = 0; y < SSS_MAP_SIZE; ++y) {
        for (int x = 0; x < SSS_MAP_SIZE; ++x) {
            vec4 t = texelFetch(u_light_map, ivec2(j * SSS_MAP_SIZE + x, y), 0);
            float r = distance(t.xyz, P);
            if (t.w < 0.0 || r < u_near_radius) continue;
            B += (t.w * u_texel_area) * dipole_profile(r, u_dipole_sigma_tr, u_dipole_z_r, u_dipole_z_v, u_dipole_alpha);
        }
    }
    float ft_out = 1.0 - fresnel_exact(clamp(dot(N, V), 0.0, 1.0), 1.0, u_ior);
    return INV_PI * ft_out * B;
}
