#version 430 core
// Photograph a mirrored ball: the sphere map (GL_SPHERE_MAP) of the source environment for the
// view u_target_view (world to view). Like an uploaded sphere image, GL row 0 holds image row 0,
// the top of the ball (t = 1), so sphere_sample() reads (s, 1 - t) from either.
#include "envmap/sphere.glsl"
#include "envmap/environment.glsl"
uniform vec2 u_target_size;
uniform mat4 u_target_view;
out vec4 frag_color;
void main() {
    vec2 st = vec2(gl_FragCoord.x, u_target_size.y - gl_FragCoord.y) / u_target_size;
    vec3 r_view = sphere_dir(st);
    vec3 d = transpose(mat3(u_target_view)) * r_view;   // back to world space
    frag_color = vec4(environment(d), 1.0);
}
