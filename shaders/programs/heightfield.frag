#version 430 core
// One image-space layer of an object (Oliveira & Brauwers 2007; Davis & Wyman 2007): the
// nearest back (or front) face's outward unit normal and its distance from the eye along the
// pixel ray, in an RGBA32F target (16-bit normals would do; 8-bit quantise to ~0.3 degrees,
// which refraction amplifies). The executor culls the other faces and clears w to 0.
#include "common/camera.glsl"
in vec3 v_world;
in vec3 v_normal;
out vec4 frag_layer;
void main() {
    float len = length(v_normal);
    vec3 n = len > 1e-8 ? v_normal / len : normalize(cross(dFdx(v_world), dFdy(v_world)));
    frag_layer = vec4(n, distance(v_world, u_eye));
}
