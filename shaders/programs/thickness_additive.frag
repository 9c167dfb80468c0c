#version 430 core
// Additive thickness (one pass; blend ONE, ONE into RG32F, no depth test, no culling):
// every fragment adds (s (t - t_ref), s), thickness/additive.glsl.
#include "common/camera.glsl"
#include "thickness/additive.glsl"
in vec3 v_world;
uniform float u_t_ref;
out vec2 frag_sum;
void main() {
    frag_sum = additive_term(distance(v_world, u_eye), u_t_ref, gl_FrontFacing);
}
