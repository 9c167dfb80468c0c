// Rung "depth-map" (Green 2004, GPU Gems 1 ch. 16): a light pass stores, per light-space texel, the first
// surface the light meets (programs/light_map.frag); the light reaching P has travelled s = max(0, depth(P) - d_in)
// inside (sss/light_space.glsl), read with a bilinear weight over covered texels only. Lambert in front,
// and the light that came through leaves the back:
//   sss_light = 1/pi [albedo wrap_diffuse_normalised(N.L, w) + T(s) max(-N.L, 0)]
// (the front term wraps with Hill's energy-conserving wrap: with Lambert's max(N.L, 0) both terms vanish at the
// terminator, N.L = 0, and a dark crease runs along it where the truth is bright and continuous)
// with T(s) = albedo exp(-sigma_t s), Green's attenuation of the unscattered beam (SSS_ATTENUATION_EXTINCTION),
// or T(s) = (1 - R0)^2 (P(inf) - P(s)), the dipole's reflectance carried beyond distance s (Green's "1D texture
// indexed by distance", made from Jensen's profile; SSS_ATTENUATION_DIPOLE). Both equal the albedo at s = 0.
// SSS_ATTENUATION_SLAB: T(s) = (1 - R0)^2 slab_transmittance(s), the light diffusing THROUGH a slab of thickness s
// (what a thin part passes on), not the half space's reflectance beyond distance s.
// SSS_ATTENUATION_WALK: T(s, N.V) = pi L / E of the float64 random walk through that slab, tabulated by thickness
// and exit cosine (sss/slab_table.glsl): its exit radiance is forward-peaked, and diffusion fails at low alpha'.
// Exact chord only for convex objects with the light map (SSS_PATH_LIGHT_MAP: Green's); SSS_PATH_TRACED measures
// it with one ray, so parts in front of P along the light and the air between them are not counted.
// SSS_PATH_NORMAL: s is the body's thickness at P along its inward normal (one ray through the BVH), the slab
// a thin part is, whatever the light's angle; SSS_PATH_SHORTER: the shorter of that and the traced chord
// (thin_part_path), so light that runs along a thin part (a ring lit nearly along its tube) crosses it by its
// thickness, and near the light's terminator by the short chord.
#include "optics/beer_lambert.glsl"
#include "sss/light_space.glsl"
#include "sss/dipole_profile.glsl"
#include "optics/wrap_diffuse.glsl"
#include "sss/slab_transmittance.glsl"
#include "sss/thin_path.glsl"
#ifdef SSS_ATTENUATION_WALK
#include "sss/slab_table.glsl"
uniform vec3 u_slab_s_max;
uniform vec3 u_slab_decay;
#endif
uniform float u_wrap;
uniform vec3 u_sigma_t;
uniform vec3 u_dipole_sigma_tr;
uniform vec3 u_dipole_z_r;
uniform vec3 u_dipole_z_v;
uniform vec3 u_dipole_alpha;
uniform vec3 u_dipole_total;   // P(inf), glfx.optics.dipole_total_reflectance
uniform float u_r0;
#if defined(SSS_PATH_TRACED) || defined(SSS_PATH_NORMAL) || defined(SSS_PATH_SHORTER)
// sss_path="traced": s is the distance from P toward the light to the surface where the light entered P's own
// body, by one ray through the scene's BVH (multiple_refraction/bvh.glsl): exact for any shape, and air gaps
// between parts (a torus seen through its hole) are not counted; 0 where P faces the light.
#include "multiple_refraction/bvh.glsl"
uniform float u_sss_epsilon;

// Distance from P along D to the surface where the ray leaves P's body (0 if it meets none or enters one first).
float body_exit_distance(vec3 P, vec3 D) {
    TraceHit h = trace_closest(P + u_sss_epsilon * D, D);
    if (h.tri < 0) return 0.0;
    vec3 Ng = trace_tri_face(h.tri);
    return dot(Ng, D) > 0.0 ? h.t + u_sss_epsilon : 0.0;      // leaving a body along D: P was inside it
}

float light_path(int j, vec3 P, vec3 N, vec3 L) {
#if defined(SSS_PATH_TRACED)
    return body_exit_distance(P, L);
#elif defined(SSS_PATH_NORMAL)
    return body_exit_distance(P, -N);
#else
    float chord = body_exit_distance(P, L);
    return chord > 0.0 ? thin_part_path(chord, body_exit_distance(P, -N)) : 0.0;
#endif
}
#elif defined(SSS_PATH_LIGHT_MAP)
uniform sampler2D u_light_map;
uniform vec3 u_light_origin[NUM_LIGHTS];
uniform vec3 u_light_right[NUM_LIGHTS];
uniform vec3 u_light_up[NUM_LIGHTS];
uniform float u_light_extent;
#ifndef SSS_MAP_SIZE
#error "SSS_MAP_SIZE (light-map texels per side) must be defined by the planner"
#endif

// d_in at light-space (u, v) of light j: bilinear over the covered texels of its tile; -1 if none is covered.
float light_depth_in(int j, vec2 uv, vec3 direction) {
    vec2 st = uv * float(SSS_MAP_SIZE) - 0.5;
    ivec2 base = ivec2(floor(st));
    vec2 f = st - vec2(base);
    float sum = 0.0, weight = 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 p = clamp(base + o, ivec2(0), ivec2(SSS_MAP_SIZE - 1));
        vec4 t = texelFetch(u_light_map, ivec2(j * SSS_MAP_SIZE + p.x, p.y), 0);
        float w = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
        if (t.w >= 0.0) {
            sum += w * dot(t.xyz - u_light_origin[j], direction);
            weight += w;
        }
    }
    return weight > 0.0 ? sum / weight : -1.0;
}

// Green's s at P for light j (L toward it): 0 where the map holds no surface around P's texel (N unused).
float light_path(int j, vec3 P, vec3 N, vec3 L) {
    vec3 ls = light_space(P, u_light_origin[j], u_light_right[j], u_light_up[j], -L, u_light_extent);
    float d_in = light_depth_in(j, ls.xy, -L);
    return d_in < 0.0 ? 0.0 : depth_map_path(ls.z, d_in);
}

#else
#error "no SSS_PATH_* defined (LIGHT_MAP, TRACED, NORMAL or SHORTER)"
#endif

vec3 sss_light(int j, vec3 P, vec3 V, vec3 N, vec3 L) {
    float s = light_path(j, P, N, L);
#if defined(SSS_ATTENUATION_EXTINCTION)
    vec3 T = u_albedo * beer_lambert(u_sigma_t, s);
#elif defined(SSS_ATTENUATION_DIPOLE)
    vec3 beyond = u_dipole_total - dipole_cumulative(s, u_dipole_sigma_tr, u_dipole_z_r, u_dipole_z_v, u_dipole_alpha);
    vec3 T = (1.0 - u_r0) * (1.0 - u_r0) * max(beyond, vec3(0.0));
#elif defined(SSS_ATTENUATION_SLAB)
    vec3 T = (1.0 - u_r0) * (1.0 - u_r0) * slab_transmittance(s, u_dipole_sigma_tr, u_dipole_z_r, u_dipole_z_v,
                                                               u_dipole_alpha);
#elif defined(SSS_ATTENUATION_WALK)
    // the walk's slab (Fresnel in and out included), radiance toward the viewer: pi L / E at mu = N.V
    vec3 T = slab_table_transmittance(s, dot(N, V), u_slab_s_max, u_slab_decay);
#else
#error "no SSS_ATTENUATION_* defined (EXTINCTION, DIPOLE, SLAB or WALK)"
#endif
    float c = dot(N, L);
    return INV_PI * (u_albedo * wrap_diffuse_normalised(c, u_wrap) + T * max(-c, 0.0));
}
