// Fresnel reflectance by the planner's mode (slide "Fresnel Reflectance"; PHYSICS.md section 3):
//   FRESNEL_EXACT    R = (rs^2 + rp^2) / 2, the exact cosine form (optics/fresnel.glsl)
//   FRESNEL_SCHLICK  R = R0 + (1 - R0)(1 - c)^5, Schlick corrected (c = cos(theta_t) leaving the denser side)
// Exactly one is defined (glfx/passes/fresnel.py); an unknown or missing mode is a compile error.
#include "optics/fresnel.glsl"

#if defined(FRESNEL_EXACT)
float fresnel(float cos_i, float n1, float n2) { return fresnel_exact(cos_i, n1, n2); }
#elif defined(FRESNEL_SCHLICK)
float fresnel(float cos_i, float n1, float n2) { return fresnel_schlick(cos_i, n1, n2); }
#else
#error "unknown or missing FRESNEL_* mode (FRESNEL_EXACT or FRESNEL_SCHLICK)"
#endif
