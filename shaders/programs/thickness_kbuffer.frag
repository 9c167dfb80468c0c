#version 430 core
// k-buffer thickness, capture (one geometry pass, no depth test, no culling): every fragment's
// crossing goes into the pixel's sorted slots (thickness/kbuffer.glsl). No colour output.
#include "common/camera.glsl"
#include "thickness/kbuffer.glsl"
in vec3 v_world;
void main() {
    kbuffer_insert(distance(v_world, u_eye), gl_FrontFacing);
}
