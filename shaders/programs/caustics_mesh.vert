#version 430 core
// The caustic mesh (PHYSICS.md section 7, forward mesh): each grid vertex is a point x0 of the
// water surface; the light refracted there lands at x1 on the floor, drawn from straight above
// into the caustic map (image row 0 at the patch's z_min), carrying E0-free weight
// (1 - F)(-l . N~) exp(-sigma len). The fragment (or geometry) stage adds the factor A0/A1.
#include "caustics/water_surface.glsl"
#include "caustics/refract_to_floor.glsl"
#include "caustics/caustic_irradiance.glsl"
in vec2 in_uv;              // grid coordinates in [0, 1]^2 over the source region
uniform vec4 u_source;      // source region (x_min, z_min, x_size, z_size), world units
uniform vec3 u_patch;       // floor patch (x_min, z_min, side), world units
uniform float u_time;
uniform vec3 u_light_dir;
uniform float u_n_water;
uniform float u_floor_y;
uniform vec3 u_sigma;
out vec2 v_source;          // x0 relative to the source region's corner (small, so precise)
out vec2 v_landing;         // x1 relative to the same corner
out vec3 v_weight;
void main() {
    vec2 x0 = u_source.xy + in_uv * u_source.zw;
    vec3 S = vec3(x0.x, water_height(x0.x, x0.y, u_time), x0.y);
    vec3 N = water_normal(x0.x, x0.y, u_time);
    vec3 x1 = refract_to_floor(S, N, u_light_dir, 1.0 / u_n_water, u_floor_y);
    v_source = in_uv * u_source.zw;
    v_landing = x1.xz - u_source.xy;
    v_weight = caustic_weight(u_light_dir, N, u_n_water, u_sigma, distance(x1, S));
    vec2 p = (x1.xz - u_patch.xy) / u_patch.z;
    gl_Position = vec4(2.0 * p.x - 1.0, 1.0 - 2.0 * p.y, 0.0, 1.0);
}
