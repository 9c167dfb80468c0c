// Opaque materials for the slides' reflection examples and for things a dynamic cube map sees.
//   mirror:  colour * env(reflect(I, N)), looked up from the surface point P
//   diffuse: albedo(P) / pi * (the environment's SH9 irradiance at N + the scene's lights),
//            surface/diffuse_lit.glsl (Ramamoorthi & Hanrahan 2001; albedo(P) may be a checker),
//            plus, under water (USE_CAUSTICS), albedo / pi * the caustic irradiance E at P.
#include "envmap/environment.glsl"
#include "surface/diffuse_lit.glsl"
#ifdef USE_CAUSTICS
#include "caustics/caustic_light.glsl"
#endif
uniform vec3 u_color;
uniform vec3 u_checker_color;       // the albedo of the checker's odd cells
uniform float u_checker_size;       // its cell, world units; 0: no checker

vec3 shade_mirror(vec3 P, vec3 I, vec3 N) {
    return u_color * environment_at(P, reflect(I, N));     // from P: a dynamic cube is parallax-corrected
}

vec3 shade_diffuse(vec3 P, vec3 N) {
    vec3 c = diffuse_lit(P, N, u_color, u_checker_color, u_checker_size);
#ifdef USE_CAUSTICS
    c += u_color / PI * caustic_irradiance(P, N);
#endif
    return c;
}
