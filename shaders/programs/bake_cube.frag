#version 430 core
// Resample the source environment into one cube face (OpenGL face table, Greene 1986):
// d = major + sc * S + tc * T with sc, tc in [-1, 1] at the texel centre; GL row 0 is t = 0.
#include "envmap/environment.glsl"
uniform vec2 u_target_size;
uniform vec3 u_face_major;
uniform vec3 u_face_s;
uniform vec3 u_face_t;
out vec4 frag_color;
void main() {
    vec2 st = 2.0 * gl_FragCoord.xy / u_target_size - 1.0;
    vec3 d = normalize(u_face_major + st.x * u_face_s + st.y * u_face_t);
    frag_color = vec4(environment(d), 1.0);
}
