#version 430 core
// Additive thickness, resolve: d from the blended sums (R), and the +-1 count (G) kept for checks.
#include "thickness/additive.glsl"
uniform sampler2D u_sum;
uniform float u_t_ref;
uniform float u_start_inside;
out vec2 frag_thickness;
void main() {
    vec2 acc = texelFetch(u_sum, ivec2(gl_FragCoord.xy), 0).rg;
    frag_thickness = vec2(additive_thickness(acc, u_t_ref, u_start_inside), acc.y);
}
