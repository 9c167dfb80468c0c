#version 430 core
// Where the refracted light of each pixel leaves the object, for tests and the lesson: the
// surface pass's refraction for the first dispersion sample, reduced to its strongest branch.
//   layer 0: exit direction (xyz), length of the path inside (w)
//   layer 1: coverage (1, or 0 where an image-space exit fell back), glass (1), TIR at entry (1)
#include "common/camera.glsl"
#include "optics/fresnel_select.glsl"
#include "multiple_refraction/transmission.glsl"
in vec3 v_world;
in vec3 v_normal;
uniform float u_ior_inside[NUM_SAMPLES];
uniform float u_ior_outside;
layout(location = 0) out vec4 probe_exit;
layout(location = 1) out vec4 probe_flags;

void main() {
    vec3 I = normalize(v_world - u_eye);
    bool entering = gl_FrontFacing;
    vec3 N = normalize(entering ? v_normal : -v_normal);
    if (dot(N, I) > 0.0) N = faceforward(N, I, N);
    float n1 = entering ? u_ior_outside : u_ior_inside[0];
    float n2 = entering ? u_ior_inside[0] : u_ior_outside;
    vec3 t = refract(I, N, n1 / n2);
    bool total_internal_reflection = dot(t, t) == 0.0;
    if (total_internal_reflection) {
        probe_exit = vec4(reflect(I, N), 0.0);
        probe_flags = vec4(1.0, 1.0, 1.0, 0.0);
        return;
    }
    float path_length;
#if defined(REFRACTION_SINGLE)
    vec3 e = t;
    path_length = view_thickness();
#else
    vec3 e = refraction_exit(v_world, I, N, t, n1 / n2, path_length);
#endif
    probe_exit = vec4(e, path_length);
    probe_flags = vec4(refraction_coverage(), 1.0, 0.0, 0.0);
}
