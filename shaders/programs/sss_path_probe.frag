#version 430 core
// Probe of Green's depth map (glfx.passes.sss.light_path_map): each pixel of a Translucent object
// gets its world position (xyz) and the path s = max(0, depth - d_in) that light u_probe_light travelled
// inside to reach it (w), computed by the same chunk as the sss="depth-map" render. Clear value w = -1.
#include "common/camera.glsl"
#include "surface/translucent.glsl"
in vec3 v_world;
in vec3 v_normal;
uniform int u_probe_light;
out vec4 frag_probe;
void main() {
    frag_probe = vec4(v_world, light_path(u_probe_light, v_world, normalize(v_normal), u_light_to[u_probe_light]));
}
