#version 430 core
// Guardado & Sanchez-Crespo (GPU Gems 1 ch. 2), per vertex of a floor grid as fine as the wave
// mesh: send a vertical ray up to the wave, refract it in reverse (water to air), and turn its
// angle to the vertical into a sun-texture coordinate, interpolated across the floor triangles.
#include "caustics/water_surface.glsl"
#include "caustics/gsc_sun.glsl"
in vec2 in_uv;              // grid coordinates in [0, 1]^2 over the floor patch
uniform vec4 u_source;      // the floor patch (x_min, z_min, x_size, z_size), world units
uniform float u_time;
uniform float u_n_water;
uniform float u_sun_max_angle;   // angle of the sun texture's last texel, radians
uniform float u_sun_texels;
out float v_sun_u;
void main() {
    vec2 x = u_source.xy + in_uv * u_source.zw;
    vec3 N = water_normal(x.x, x.y, u_time);
    float a = min(gsc_angle(N, u_n_water), u_sun_max_angle);
    v_sun_u = (a / u_sun_max_angle * (u_sun_texels - 1.0) + 0.5) / u_sun_texels;
    gl_Position = vec4(2.0 * in_uv.x - 1.0, 1.0 - 2.0 * in_uv.y, 0.0, 1.0);
}
