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
    // A degenerate vertex normal falls back to the face normal from screen-space derivatives:
    // cross(dP/dx, dP/dy) points toward the eye, which is outward for a front face only.
    vec3 g = cross(dFdx(v_world), dFdy(v_world));
    g = dot(g, g) > 0.0 ? normalize(g) : normalize(u_eye - v_world);
    g = gl_FrontFacing ? g : -g;
    float len = length(v_normal);
    vec3 n = len > 1e-8 ? v_normal / len : g;
    frag_layer = vec4(n, distance(v_world, u_eye));
}
