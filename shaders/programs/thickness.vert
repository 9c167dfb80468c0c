#version 430 core
// Geometry of the thickness passes: the world position, for the distance along the view ray.
#include "common/camera.glsl"
in vec3 in_position;
uniform mat4 u_model;
out vec3 v_world;
void main() {
    vec4 w = u_model * vec4(in_position, 1.0);
    v_world = w.xyz;
    gl_Position = u_proj * u_view * w;
}
