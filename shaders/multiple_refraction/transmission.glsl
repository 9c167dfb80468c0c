// Radiance arriving along a refracted ray, and the length of its path inside the object.
// One REFRACTION_* mode is defined by the planner:
//   single: the slide's shader; the refracted ray reads the environment directly (one
//           interface), and absorption uses the view ray's thickness.
//   wyman, two-interface (Oliveira & Brauwers), davis-wyman: the image-space second interface
//           from back-face (and front-face) layers; absorption along the estimated or marched path.
//   layered: Umenhoffer, Patow & Szirmay-Kalos 2007: every interface found by marching through
//           the glass's depth-peeled layers, Fresnel and absorption per segment (stronger branch).
//   traced: the scene's triangles are ray traced (the ground truth); it also traces reflections.
// vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length)
// vec3 reflected_radiance(vec3 P, vec3 I, vec3 N)
// float refraction_coverage(): 0 where an image-space exit was lost and the single interface
//           stood in (written to the colour target's alpha), 1 elsewhere.
#include "envmap/environment.glsl"
#include "thickness/thickness.glsl"
float g_refraction_coverage = 1.0;
float refraction_coverage() { return g_refraction_coverage; }
// The heightfield layers are shared by the image-space modes (wyman, two-interface, davis-wyman).
#include "multiple_refraction/heightfield.glsl"

#if defined(REFRACTION_SINGLE)
vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    path_length = view_thickness();
    return environment_at(P, t);
}
#elif defined(REFRACTION_WYMAN)
#include "multiple_refraction/wyman.glsl"
#elif defined(REFRACTION_TWO_INTERFACE)
#include "multiple_refraction/oliveira_brauwers.glsl"
#elif defined(REFRACTION_DAVIS_WYMAN)
#include "multiple_refraction/davis_wyman.glsl"
#elif defined(REFRACTION_LAYERED)
#include "multiple_refraction/layered.glsl"
#elif defined(REFRACTION_TRACED)
#include "multiple_refraction/traced.glsl"
#else
#error "unknown or missing REFRACTION_* mode"
#endif

#if !defined(REFRACTION_TRACED)
vec3 reflected_radiance(vec3 P, vec3 I, vec3 N) { return environment_at(P, reflect(I, N)); }
#endif
