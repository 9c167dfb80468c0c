// Translucent materials lit by the scene's directional lights (slides "Sub-surface Scattering",
// "Real-time BSSRDF Approximation", "Approximated Sub Surface Scattering in GLSL"; PHYSICS.md 8):
//   L_o(P, V) = sum_j E_j sss_light(j, P, V, N, L_j),
// E_j the irradiance of light j on a surface facing it and L_j the unit vector toward it. Each rung
// (exactly one of SSS_WRAP, SSS_FROSTBITE, SSS_DEPTH_MAP, SSS_DIPOLE) defines sss_light: the radiance
// toward V per unit irradiance. The environment is seen around the object but does not light it.
#include "common/constants.glsl"
#ifndef NUM_LIGHTS
#error "NUM_LIGHTS must be defined by the planner: a Translucent object is lit by the scene's lights"
#endif
uniform vec3 u_light_to[NUM_LIGHTS];
uniform vec3 u_light_color[NUM_LIGHTS];
uniform vec3 u_albedo;
uniform float u_ior;
#if defined(SSS_WRAP)
#include "sss/wrap_lighting.glsl"
#elif defined(SSS_FROSTBITE)
#include "sss/frostbite_lighting.glsl"
#elif defined(SSS_DEPTH_MAP)
#include "sss/depth_map_lighting.glsl"
#elif defined(SSS_DIPOLE)
#include "sss/dipole_lighting.glsl"
#elif defined(SSS_TRACED)
#include "sss/traced.glsl"
#else
#error "no SSS_* mode defined (SSS_WRAP, SSS_FROSTBITE, SSS_DEPTH_MAP, SSS_DIPOLE or SSS_TRACED)"
#endif

vec3 shade_translucent(vec3 P, vec3 I, vec3 N) {
#if defined(SSS_TRACED)
    return sss_traced(P, I, N);       // every light, through the boundary, by the random walk
#else
    vec3 V = -I;
    vec3 c = vec3(0.0);
    for (int j = 0; j < NUM_LIGHTS; ++j) {
        c += u_light_color[j] * sss_light(j, P, V, N, u_light_to[j]);
    }
    return c;
#endif
}
