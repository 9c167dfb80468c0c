#version 430 core
// One light-space texel: the world position of the first surface the light meets (xyz; the depth
// map's d_in = dot(P - origin, direction) follows from it) and the Fresnel transmittance of the light
// entering there, F_t = 1 - F(N.L; 1 -> ior) (w). Empty texels keep the clear value w = -1.
#include "optics/fresnel.glsl"
in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_light_direction;
uniform float u_ior;
out vec4 frag_texel;
void main() {
    vec3 g = cross(dFdx(v_world), dFdy(v_world));     // derivatives in uniform control flow
    g = dot(g, g) > 0.0 ? normalize(g) : -u_light_direction;
    float len = length(v_normal);
    vec3 n = len > 1e-8 ? v_normal / len : g;
    float cos_i = clamp(-dot(n, u_light_direction), 0.0, 1.0);
    frag_texel = vec4(v_world, 1.0 - fresnel_exact(cos_i, 1.0, u_ior));
}
