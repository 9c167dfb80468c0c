#version 430 core
// A depth-only pre-pass (programs/surface.vert's positions, colour writes masked): the surface
// pass that follows with depth test <= shades each pixel's nearest fragment only, instead of every
// fragment that arrives before its occluder (glfx/passes/surface.py, "depth_prepass").
void main() {}
