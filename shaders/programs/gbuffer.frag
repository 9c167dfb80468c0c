#version 430 core
// Debug G-buffer (glfx.passes.gbuffer): per pixel, the world-space shading normal and the
// linear eye depth (distance along the camera's forward axis, = -z in view space), and the
// world position. Used to cross-check the rasteriser against pyrender and the camera rays.
#include "common/camera.glsl"
in vec3 v_world;
in vec3 v_normal;
layout(location = 0) out vec4 out_normal_depth;
layout(location = 1) out vec4 out_position;
void main() {
    float len = length(v_normal);
    vec3 n = len > 1e-8 ? v_normal / len : vec3(0.0);
    out_normal_depth = vec4(n, dot(v_world - u_eye, u_cam_forward));
    out_position = vec4(v_world, 1.0);
}
