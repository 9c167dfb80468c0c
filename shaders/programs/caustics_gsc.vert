#version 430 core
// Guardado & Sanchez-Crespo (GPU Gems 1 ch. 2), per vertex of a floor grid as fine as the wave
// mesh: send a vertical ray up to the wave, refract it in reverse (water to air), and turn its
// angle to the sun into a sun-texture coordinate, interpolated across the floor triangles.
#include "caustics/water_surface.glsl"
#include "caustics/gsc_sun.glsl"
in vec2 in_uv;              // grid coordinates in [0, 1]^2 over the floor patch
uniform vec4 u_source;      // the floor patch (x_min, z_min, x_size, z_size), world units
uniform float u_time;
uniform float u_n_water;
uniform float u_sun_max_angle;   // angle of the sun texture's last texel, radians
uniform float u_sun_texels;
uniform vec3 u_light_dir;        // the direction the light travels (unit, downward)
uniform float u_depth;           // the floor below the mean water level, world units
out float v_sun_u;
void main() {
    vec2 x = u_source.xy + in_uv * u_source.zw;
    // the reverse ray climbs along the sun's in-water ray over flat water (vertical for the zenith
    // sun) and meets the mean water level u_depth higher, shifted by u_depth u.xz / u.y
    vec3 u = -refract(u_light_dir, vec3(0.0, 1.0, 0.0), 1.0 / u_n_water);
    x += u_depth * u.xz / max(u.y, 1e-6);
    vec3 N = water_normal(x.x, x.y, u_time);
    float a = min(gsc_angle(N, u_n_water, -u_light_dir), u_sun_max_angle);
    v_sun_u = (a / u_sun_max_angle * (u_sun_texels - 1.0) + 0.5) / u_sun_texels;
    gl_Position = vec4(2.0 * in_uv.x - 1.0, 1.0 - 2.0 * in_uv.y, 0.0, 1.0);
}
