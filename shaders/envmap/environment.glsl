// Environment dispatcher: exactly one ENVMAP_TYPE_* is defined by the planner.
//   vec3 environment(vec3 d)          radiance along world direction d (fragment shaders)
//   vec3 environment_lod(vec3 d, l)   the same at an explicit mip level (any stage)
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
