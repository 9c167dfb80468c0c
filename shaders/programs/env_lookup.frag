#version 430 core
// Sample the environment along the directions stored in u_dirs, one per pixel, at mip level
// u_lod (glfx.passes.envmap_bake.lookup: GPU lookups at given directions, for tests and students).
#include "envmap/environment.glsl"
uniform sampler2D u_dirs;
uniform float u_lod;
out vec4 frag_color;
void main() {
    vec3 d = texelFetch(u_dirs, ivec2(gl_FragCoord.xy), 0).xyz;
    frag_color = vec4(environment_lod(d, u_lod), 1.0);
}
