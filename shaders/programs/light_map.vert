#version 430 core
// The light pass of Green 2004 (depth map) and of the dipole's irradiance map: the object seen by a
// directional light through an orthographic projection (sss/light_space.glsl). For the depth map the
// vertices are grown along the normal by u_grow (Green's trick against self-occlusion artefacts).
#include "sss/light_space.glsl"
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform vec3 u_light_origin;
uniform vec3 u_light_right;
uniform vec3 u_light_up;
uniform vec3 u_light_direction;
uniform float u_light_extent;
uniform float u_grow;
out vec3 v_world;
out vec3 v_normal;
void main() {
    vec3 n = u_normal_matrix * in_normal;
    float len = length(n);
    n = len > 1e-20 ? n / len : vec3(0.0);
    v_world = (u_model * vec4(in_position, 1.0)).xyz + u_grow * n;
    v_normal = n;
    vec3 ls = light_space(v_world, u_light_origin, u_light_right, u_light_up, u_light_direction, u_light_extent);
    gl_Position = vec4(2.0 * ls.xy - 1.0, ls.z / u_light_extent - 1.0, 1.0);   // depth in [0, 2 extent]
}
