#version 430 core
// Shade one object. Exactly one MATERIAL_* and one SHADING_* are defined by the planner.
#include "common/camera.glsl"
in vec3 v_world;
in vec3 v_normal;
out vec4 frag_color;

#if defined(MATERIAL_GLASS)
#include "surface/glass.glsl"
#elif defined(MATERIAL_MIRROR) || defined(MATERIAL_DIFFUSE)
#include "surface/opaque.glsl"
#elif defined(MATERIAL_TRANSLUCENT)
#include "surface/translucent.glsl"
#else
#error "no MATERIAL_* defined"
#endif
#if defined(SHADING_VERTEX)
#include "surface/vertex_shading.glsl"
#elif !defined(SHADING_FRAGMENT)
#error "no SHADING_* defined"
#endif

// The shading normal, renormalised (interpolation shortens it), on the side the ray comes
// from. A degenerate normal falls back to the face normal from screen-space derivatives.
vec3 shading_normal(vec3 I, out bool entering) {
    vec3 Ng = cross(dFdx(v_world), dFdy(v_world));
    Ng = dot(Ng, Ng) > 0.0 ? normalize(Ng) : -I;
    vec3 Ns = v_normal;
    float len = length(Ns);
    Ns = len > 1e-8 ? Ns / len : Ng;
    entering = gl_FrontFacing;                          // front face: the ray comes from outside
    vec3 N = entering ? Ns : -Ns;
#if defined(MATERIAL_TRANSLUCENT)
    // An interpolated normal just past the silhouette (N.V slightly < 0) is tilted back into view, not negated:
    // negating it flipped N.L (-0.43 to +0.43) and lit isolated pixels on a back-lit torus (tests/test_sss_traced.py).
    if (dot(N, I) > 0.0) N = normalize(N - (dot(N, I) + 1e-4) * I);
#else
    if (dot(N, I) > 0.0) N = faceforward(N, I, N);      // an interpolated normal facing away
#endif
    return N;
}

void main() {
    vec3 I = normalize(v_world - u_eye);
    bool entering;
    vec3 N = shading_normal(I, entering);
    vec3 c;
#if defined(MATERIAL_GLASS) && defined(SHADING_VERTEX)
    c = shade_glass_vertex(I, N, entering);
#elif defined(MATERIAL_GLASS)
    c = shade_glass(v_world, I, N, entering);
#elif defined(MATERIAL_MIRROR)
    c = shade_mirror(v_world, I, N);
#elif defined(MATERIAL_TRANSLUCENT)
    c = shade_translucent(v_world, I, N);
#else
    c = shade_diffuse(v_world, entering ? N : -N);
#endif
#if defined(MATERIAL_GLASS)
    frag_color = vec4(c, refraction_coverage());     // alpha 0: an image-space exit fell back
#else
    frag_color = vec4(c, 1.0);
#endif
}
