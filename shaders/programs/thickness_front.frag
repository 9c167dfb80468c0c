#version 430 core
// Two-pass thickness, front pass (back faces culled, depth LESS): the linear distance
// t_f = |P_f - eye| of the nearest front face, into an R32F target.
#include "common/camera.glsl"
in vec3 v_world;
out float frag_distance;
void main() {
    frag_distance = distance(v_world, u_eye);
}
