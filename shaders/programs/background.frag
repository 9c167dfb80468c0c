#version 430 core
// The environment seen directly: one camera ray per pixel centre.
#include "common/camera.glsl"
#include "envmap/environment.glsl"
out vec4 frag_color;
void main() {
    frag_color = vec4(environment(camera_ray(gl_FragCoord.xy)), 1.0);
}
