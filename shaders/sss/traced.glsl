// Rung "traced" (the reference): a volumetric random walk below a smooth dielectric boundary (Pharr, Jakob &
// Humphreys, PBRT 3rd ed. ch. 15, volumetric path tracing; Novak et al. 2018 "Monte Carlo methods for volumetric
// light transport", spectral tracking by a single sampling coefficient), through the object's own triangles and
// BVH (multiple_refraction/bvh.glsl). Per path: the eye ray refracts in with weight (1 - F(N.V)) / eta^2 (the
// radiance of a ray leaving a denser medium is divided by eta^2); free flights are sampled with
// sigma_bar = max(sigma_s) and every channel keeps w *= exp(-(sigma_t - sigma_bar) t) sigma_s / sigma_bar at a
// collision and w *= exp(-(sigma_t - sigma_bar) t) at the boundary (exact: the ratio of the true collision or
// escape density to the sampled one); Henyey-Greenstein directions with g; at the boundary exact Fresnel picks
// reflection (probability R, TIR included) or refraction out, and a path that leaves and meets the object again
// re-enters (a torus); the environment does not light Translucent objects (translucent.glsl), so a path that
// escapes ends. Next-event estimation to each directional light at every collision x through the smooth boundary
// (sss_light_connection): the boundary point y whose refracted light direction t reaches x is found by fixed-point
// iteration y_k = hit(x, -t(y_{k-1})), starting along the unrefracted light; the collimated beam's irradiance
// across t is E (1 - F(N.L)) N.L dA_y / dA_beam(s) (refracted_beam_ratio: the beam's cross-section after s = |x - y|,
// from finite differences of the refracted direction over the interpolated normals: curvature's focusing
// included), attenuated by exp(-sigma_t s), shadowed outside by any triangle toward the light. Bias: one solution y
// per light (the first the iteration converges to; a concave boundary can focus several), none where it does not
// converge (beyond the refraction's shadow line, deep behind caustics) and light reaching y through other
// translucent parts is not connected (it is attenuated by exp(-sigma_t chord)). Paths stop after SSS_MAX_EVENTS
// collisions (Russian roulette below weight 0.25 keeps them unbiased otherwise). A path on the boundary traces
// from u_sss_epsilon ahead along its direction and counts the distance from the boundary: no medium is skipped.
#include "multiple_refraction/bvh.glsl"
#include "optics/fresnel.glsl"
#include "sss/random_walk.glsl"
#ifndef SSS_MAX_EVENTS
#define SSS_MAX_EVENTS 1024
#endif
#ifndef SSS_NEE_ITERATIONS
#define SSS_NEE_ITERATIONS 6
#endif
uniform vec3 u_sigma_a;
uniform vec3 u_sigma_s;
uniform float u_g;
uniform int u_sss_self;          // this object's index (the w of its triangles' first row)
uniform int u_sss_samples;       // paths per pixel in this draw
uniform int u_sss_seed;          // frame/sample offset: draws with different seeds are independent
uniform float u_sss_epsilon;     // spawn offset, world units

const float SSS_CONVERGED = 1e-5;     // 1 - cos of the fixed point's last step

vec3 sss_geometric_normal(int tri) {
    return normalize(trace_tri_face(tri));
}

// The shading normal (outward, unit) unless it faces the other way than the geometric one.
vec3 sss_shading_normal(int tri, vec2 uv, vec3 Ng) {
    vec3 n = trace_tri_shading(tri, uv);
    n = dot(n, n) > 1e-16 ? normalize(n) : Ng;
    return dot(n, Ng) > 0.0 ? n : Ng;
}

// Refracted light direction inside (travelling), unit; TIR cannot happen entering a denser medium.
vec3 sss_refract_in(vec3 L, vec3 N) {
    return normalize(refract(-L, N, 1.0 / u_ior));
}

// Irradiance across the refracted beam of the directional light (toward L, irradiance 1) at x, per channel of
// attenuation, with its direction t inside; false when no boundary point connects. `guess` (inout) starts the
// fixed point: the last collision's converged direction (near it, one trace confirms it), or L.
bool sss_light_connection(vec3 x, vec3 L, inout vec3 guess, out vec3 t, out vec3 E) {
    vec3 dir = guess;
    TraceHit h;
    vec3 N, Ng;
    bool converged = false;
    for (int k = 0; k < SSS_NEE_ITERATIONS; ++k) {
        h = trace_closest(x, dir);
        if (h.tri < 0 || trace_tri_object(h.tri) != u_sss_self) break;
        Ng = sss_geometric_normal(h.tri);
        if (dot(dir, Ng) <= 0.0) break;
        N = sss_shading_normal(h.tri, h.uv, Ng);
        if (dot(N, L) <= 0.0) break;                          // the boundary there faces away from the light
        t = sss_refract_in(L, N);
        if (1.0 - dot(-t, dir) < SSS_CONVERGED) { converged = true; break; }
        dir = -t;
    }
    if (!converged) { guess = L; return false; }
    guess = dir;
    float c = dot(N, L);
    vec3 y = x + h.t * dir;
    if (trace_closest(y + u_sss_epsilon * Ng, L).tri >= 0) return false;     // shadowed outside
    const float du = 1e-3;
    vec3 ta = sss_refract_in(L, normalize(trace_tri_shading(h.tri, h.uv + vec2(du, 0.0))));
    vec3 tb = sss_refract_in(L, normalize(trace_tri_shading(h.tri, h.uv + vec2(0.0, du))));
    float ratio = refracted_beam_ratio(trace_tri_e1(h.tri), trace_tri_e2(h.tri), (ta - t) / du, (tb - t) / du,
                                       t, h.t);
    E = (1.0 - fresnel_exact(c, 1.0, u_ior)) * c * ratio * exp(-min((u_sigma_a + u_sigma_s) * h.t, vec3(80.0)));
    return true;
}

// Unit direction at cos_theta from d, azimuth phi.
vec3 sss_turn(vec3 d, float cos_theta, float phi) {
    vec3 helper = abs(d.x) > 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 a = normalize(cross(d, helper));
    vec3 b = cross(d, a);
    float s = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    return normalize(cos_theta * d + s * (cos(phi) * a + sin(phi) * b));
}

// Radiance toward the eye of one path entering at P along d (already refracted), weight w.
vec3 sss_walk(vec3 x, vec3 d, vec3 w, inout uint rng) {
    vec3 sigma_t = u_sigma_a + u_sigma_s;
    float sigma_bar = max(u_sigma_s.x, max(u_sigma_s.y, u_sigma_s.z));
    vec3 color = vec3(0.0);
    vec3 guess[NUM_LIGHTS];
    for (int j = 0; j < NUM_LIGHTS; ++j) guess[j] = u_light_to[j];
    float skip = u_sss_epsilon;      // x on the boundary: trace from skip ahead, count the distance from x
    for (int event = 0; event < SSS_MAX_EVENTS; ++event) {
        TraceHit h = trace_closest(x + skip * d, d);
        if (h.tri < 0) break;                                           // a crack: the path is lost
        h.t += skip;
        float t = -log(1.0 - sss_random(rng)) / sigma_bar;
        if (t < h.t) {                                                  // a collision inside
            x += t * d;
            skip = 0.0;
            w *= exp(-min((sigma_t - sigma_bar) * t, vec3(80.0))) * u_sigma_s / sigma_bar;
            for (int j = 0; j < NUM_LIGHTS; ++j) {
                vec3 tl, E;
                if (sss_light_connection(x, u_light_to[j], guess[j], tl, E))
                    color += w * u_light_color[j] * E * hg_phase(dot(tl, -d), u_g);
            }
            float m = max(w.x, max(w.y, w.z));
            if (m < 0.25) {
                if (sss_random(rng) * 0.25 >= m) break;
                w *= 0.25 / m;
            }
            d = sss_turn(d, hg_sample_cos(sss_random(rng), u_g), 6.283185307179586 * sss_random(rng));
            continue;
        }
        w *= exp(-min((sigma_t - sigma_bar) * h.t, vec3(80.0)));
        vec3 y = x + h.t * d;
        if (trace_tri_object(h.tri) != u_sss_self) break;                  // objects must not overlap
        vec3 Ng = sss_geometric_normal(h.tri);
        if (dot(d, Ng) <= 0.0) { x = y; skip = u_sss_epsilon; continue; } // a front face from inside: numerical
        vec3 N = sss_shading_normal(h.tri, h.uv, Ng);
        float R = fresnel_exact(dot(d, N), u_ior, 1.0);
        if (sss_random(rng) < R) {                                      // reflected back in (TIR: R = 1)
            vec3 r = reflect(d, N);
            d = dot(r, Ng) < 0.0 ? r : reflect(d, Ng);
            x = y;
            skip = u_sss_epsilon;
            continue;
        }
        vec3 out_d = refract(d, -N, u_ior);
        out_d = dot(out_d, out_d) > 0.0 ? normalize(out_d) : d;
        TraceHit back = trace_closest(y + u_sss_epsilon * Ng, out_d);    // leaves: does it meet the object again?
        if (back.tri < 0 || trace_tri_object(back.tri) != u_sss_self) break;
        vec3 Ng2 = sss_geometric_normal(back.tri);
        if (dot(out_d, Ng2) >= 0.0) break;
        vec3 N2 = sss_shading_normal(back.tri, back.uv, Ng2);
        vec3 y2 = y + u_sss_epsilon * Ng + back.t * out_d;
        w *= 1.0 - fresnel_exact(-dot(out_d, N2), 1.0, u_ior);         // the eta^2 of leaving and entering cancel
        vec3 in_d = refract(out_d, N2, 1.0 / u_ior);
        d = dot(in_d, Ng2) < 0.0 ? normalize(in_d) : out_d;
        x = y2;
        skip = u_sss_epsilon;
    }
    return color;
}

// The traced subsurface radiance toward the eye at the visible point P (I from the eye, N toward the eye),
// averaged over u_sss_samples paths seeded by (pixel, path, u_sss_seed).
vec3 sss_traced(vec3 P, vec3 I, vec3 N) {
    if (!gl_FrontFacing) return vec3(0.0);            // the eye inside the medium: not traced
    float c = clamp(-dot(I, N), 0.0, 1.0);
    vec3 d = refract(I, N, 1.0 / u_ior);
    if (dot(d, d) <= 0.0) return vec3(0.0);
    d = normalize(d);
    vec3 w = vec3((1.0 - fresnel_exact(c, 1.0, u_ior)) / (u_ior * u_ior));
    uvec2 px = uvec2(gl_FragCoord.xy);
    vec3 sum = vec3(0.0);
    for (int s = 0; s < u_sss_samples; ++s) {
        uint rng = pcg_hash(px.x + pcg_hash(px.y + pcg_hash(uint(s) + pcg_hash(uint(u_sss_seed)))));
        sum += sss_walk(P, d, w, rng);
    }
    return sum / float(max(u_sss_samples, 1));
}
