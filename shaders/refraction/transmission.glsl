// Radiance arriving along a refracted ray, and the length of its path inside the object.
// One REFRACTION_* mode is defined by the planner:
//   single: the slide's shader; the refracted ray reads the environment directly (one
//           interface), and absorption uses the view ray's thickness.
// vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length)
#include "envmap/environment.glsl"
#include "thickness/thickness.glsl"

#if defined(REFRACTION_SINGLE)
vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    path_length = view_thickness();
    return environment(t);
}
#else
#error "unknown or missing REFRACTION_* mode"
#endif
