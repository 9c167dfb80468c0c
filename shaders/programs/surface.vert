#version 430 core
// Object surfaces. SHADING_FRAGMENT passes world position and normal on; SHADING_VERTEX is the
// slide's shader: the reflection and refraction vectors are computed here, per vertex, and
// interpolated (see surface/vertex_shading.glsl).
#include "common/camera.glsl"
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 v_world;
out vec3 v_normal;
invariant gl_Position;     // the same depth in the depth-only pre-pass (programs/depth_only.frag)
#if defined(SHADING_VERTEX)
#include "surface/vertex_shading.glsl"
#endif
#if defined(REFRACTION_WYMAN)
#include "multiple_refraction/wyman_vertex.glsl"
#endif
#if defined(SSS_FROSTBITE)
#include "sss/local_thickness_vertex.glsl"
#endif
void main() {
    vec4 w = u_model * vec4(in_position, 1.0);
    v_world = w.xyz;
    v_normal = u_normal_matrix * in_normal;
#if defined(REFRACTION_WYMAN)
    wyman_vertex(in_normal);
#endif
#if defined(SSS_FROSTBITE)
    local_thickness_vertex(in_normal);
#endif
#if defined(SHADING_VERTEX)
    vertex_shading(v_world, v_normal);
#endif
    gl_Position = u_proj * u_view * w;
}
