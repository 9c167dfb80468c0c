// Rung "frostbite" (Barre-Brisebois & Bouchard 2011): Lambert plus a back light through the local thickness,
//   sss_light = albedo/pi [max(N.L, 0) + t_local (saturate(V . -(L + N delta))^p scale + ambient)],
// t_local = exp(-sigma_tr d_local): the per-vertex local thickness d_local (inverted-normal ray casting,
// precomputed once per mesh) turned into a translucency by the diffusion's decay sigma_tr = sqrt(3 sigma_a sigma_t').
// Static: the map is not updated when the mesh deforms.
#include "sss/frostbite.glsl"
in float v_local_thickness;
uniform vec3 u_sigma_tr;
uniform float u_distortion;
uniform float u_power;
uniform float u_scale;
uniform float u_ambient;

vec3 sss_light(int j, vec3 P, vec3 V, vec3 N, vec3 L) {
    vec3 t_local = exp(-min(u_sigma_tr * max(v_local_thickness, 0.0), vec3(80.0)));
    float back = frostbite_back_light(V, L, N, u_distortion, u_power, u_scale);
    return INV_PI * u_albedo * (max(dot(N, L), 0.0) + t_local * (back + u_ambient));
}
