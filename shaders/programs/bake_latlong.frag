#version 430 core
// Resample the source environment into a lat-long map: one texel centre, one direction.
#include "envmap/latlong.glsl"
#include "envmap/environment.glsl"
uniform vec2 u_target_size;
out vec4 frag_color;
void main() {
    // Texture row 0 (v = 0, straight up) is GL row 0, the bottom of this framebuffer.
    vec2 uv = gl_FragCoord.xy / u_target_size;
    frag_color = vec4(environment(latlong_dir(uv)), 1.0);
}
