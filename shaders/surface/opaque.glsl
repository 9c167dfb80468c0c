// Opaque materials for the slides' reflection examples and for things a dynamic cube map sees.
//   mirror:  colour * env(reflect(I, N))
//   diffuse: albedo * irradiance / pi, the irradiance approximated by the environment at a
//            coarse mip level around N (a cheap stand-in, not a convolution), plus, under water
//            (USE_CAUSTICS), albedo / pi * the caustic irradiance E at P.
#include "envmap/environment.glsl"
#ifdef USE_CAUSTICS
#include "caustics/caustic_light.glsl"
#endif
uniform vec3 u_color;

vec3 shade_mirror(vec3 I, vec3 N) {
    return u_color * environment(reflect(I, N));
}

vec3 shade_diffuse(vec3 P, vec3 N) {
    vec3 c = u_color * environment_lod(N, 6.0);
#ifdef USE_CAUSTICS
    c += u_color / PI * caustic_irradiance(P, N);
#endif
    return c;
}
