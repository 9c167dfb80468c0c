#version 430 core
// Two-pass thickness, back pass (front faces culled, depth cleared to 0, depth GREATER): at the
// farthest back face, d = t_b - t_f (thickness/two_pass.glsl) into R, and t_b into G.
#include "common/camera.glsl"
#include "thickness/two_pass.glsl"
in vec3 v_world;
uniform sampler2D u_front;
uniform float u_start_inside;
out vec2 frag_thickness;
void main() {
    float t_back = distance(v_world, u_eye);
    float t_front = texelFetch(u_front, ivec2(gl_FragCoord.xy), 0).r;
    frag_thickness = vec2(two_pass_thickness(t_front, t_back, u_start_inside), t_back);
}
