// Environment dispatcher: exactly one ENVMAP_TYPE_* is defined by the planner.
//   vec3 environment(vec3 d)          radiance along world direction d (fragment shaders)
//   vec3 environment_lod(vec3 d, l)   the same at an explicit mip level (any stage)
//   vec3 environment_at(vec3 P, vec3 d), environment_lod_at(P, d, l): seen from point P (a
//                                     dynamic cube map is parallax-corrected, see below)
// The mapping chunks (the twins of glfx.envmap) are included for every kind; each lookup only in
// its own branch.
#include "common/constants.glsl"
#include "common/camera.glsl"
#include "envmap/latlong.glsl"
#include "envmap/sphere.glsl"
#include "envmap/cube.glsl"
#if defined(ENVMAP_TYPE_LATLONG)
#include "envmap/latlong_sample.glsl"
uniform sampler2D u_env;
vec3 environment(vec3 d) { return latlong_sample(u_env, d); }
vec3 environment_lod(vec3 d, float lod) { return latlong_sample_lod(u_env, d, lod); }
#elif defined(ENVMAP_TYPE_CUBE)
uniform samplerCube u_env;   // seamless filtering: moderngl enables GL_TEXTURE_CUBE_MAP_SEAMLESS
vec3 environment(vec3 d) { return texture(u_env, d).rgb; }
vec3 environment_lod(vec3 d, float lod) { return textureLod(u_env, d, lod).rgb; }
#elif defined(ENVMAP_TYPE_SPHERE)
#include "envmap/sphere_sample.glsl"
uniform sampler2D u_env;
uniform mat4 u_env_view;   // the view the sphere map was made for
vec3 environment(vec3 d) { return sphere_sample(u_env, mat3(u_env_view) * d); }
vec3 environment_lod(vec3 d, float lod) { return sphere_sample_lod(u_env, mat3(u_env_view) * d, lod); }
#elif defined(ENVMAP_TYPE_PROCEDURAL)
#include "envmap/procedural.glsl"
#ifndef ENV_PROCEDURAL
#error "ENVMAP_TYPE_PROCEDURAL needs ENV_PROCEDURAL (env_studio, env_sky or env_white)"
#endif
vec3 environment(vec3 d) { return ENV_PROCEDURAL(d); }
vec3 environment_lod(vec3 d, float lod) { return ENV_PROCEDURAL(d); }
#else
#error "no ENVMAP_TYPE_* defined: the planner must choose latlong, cube, sphere or procedural"
#endif

// Lookups from a point: vec3 environment_at(vec3 P, vec3 d), environment_lod_at(P, d, lod).
// A dynamic cube map with ENV_LOCAL_BOXES = n proxies (the opaque solid boxes drawn into it) is
// read parallax-corrected from P (envmap/cube_local.glsl); every other map is far away: d alone.
#if defined(ENVMAP_TYPE_CUBE) && defined(ENV_LOCAL_BOXES)
#include "envmap/cube_local.glsl"
uniform vec3 u_env_centre;                        // where the cube map was rendered from
uniform vec4 u_env_box_rows[3 * ENV_LOCAL_BOXES]; // per box: the rows of world -> box
uniform vec3 u_env_box_lo[ENV_LOCAL_BOXES];
uniform vec3 u_env_box_hi[ENV_LOCAL_BOXES];
vec3 env_local_direction(vec3 P, vec3 d) {
    float t = -1.0;
    for (int k = 0; k < ENV_LOCAL_BOXES; ++k) {
        float s = cube_local_hit(P, d, u_env_box_rows[3 * k], u_env_box_rows[3 * k + 1], u_env_box_rows[3 * k + 2],
                                 u_env_box_lo[k], u_env_box_hi[k]);
        if (s > 0.0 && (t <= 0.0 || s < t)) t = s;
    }
    return cube_local_direction(P, d, u_env_centre, t);
}
#else
vec3 env_local_direction(vec3 P, vec3 d) { return d; }
#endif
vec3 environment_at(vec3 P, vec3 d) {
#if defined(ENVMAP_TYPE_CUBE) && defined(ENV_LOCAL_BOXES)
    // the footprint of the uncorrected direction: the corrected one jumps where the ray moves
    // from one box face to another or off a box, and its derivatives would pick a blurred level
    return textureGrad(u_env, env_local_direction(P, d), dFdx(d), dFdy(d)).rgb;
#else
    return environment(d);
#endif
}
vec3 environment_lod_at(vec3 P, vec3 d, float lod) { return environment_lod(env_local_direction(P, d), lod); }
