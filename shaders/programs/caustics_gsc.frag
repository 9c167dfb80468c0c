#version 430 core
// Guardado & Sanchez-Crespo: the floor's caustic brightness is the sun texture at the
// interpolated coordinate, times the light colour (added onto the floor by the compositor).
uniform sampler2D u_sun;
uniform vec3 u_light_color;
in float v_sun_u;
out vec4 frag_caustic;
void main() {
    frag_caustic = vec4(u_light_color * texture(u_sun, vec2(v_sun_u, 0.5)).r, 1.0);
}
