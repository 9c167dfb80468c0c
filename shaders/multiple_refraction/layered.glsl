// Umenhoffer, Patow & Szirmay-Kalos 2007, "Robust multiple specular reflections and refractions"
// (GPU Gems 3, ch. 17): the scene's glass is depth-peeled from the camera into LAYERED_LAYERS
// layers (outward normal, object, and the signed eye distance c = -r front face, +r back face),
// and the refracted ray is marched through them in image space. A point X at eye distance r is
// inside glass iff the last layer with |c| < r at X's pixel is a front face; where that changes
// the march has crossed an interface (linear steps, then LAYERED_REFINE bisections). There the
// ray splits by exact Fresnel, w -> R w along reflect(d, N), (1 - R) w along refract(d, N, n1/n2)
// (R = 1 under TIR), the stronger branch is followed and the weaker goes to the environment; each
// inside segment absorbs w *= exp(-sigma s). After LAYERED_DEPTH interfaces, or when the ray
// leaves the glass's bounding sphere or the screen, the weight goes on to the environment (a ray
// lost while inside is flagged, coverage 0). Only glass is peeled: opaque objects are not seen.
// Nested media (issue 13): "inside" is the medium, as in the tracer (Schmidt & Budge 2002): the
// resolve pass stores, per pixel, the medium rank after each layer (a front face enters its
// object, a back face leaves it, the highest rank held wins), so a ray in a paperweight that meets
// a bubble's surface crosses glass-air with n = 1.5/1, and a surface inside a higher-ranked medium
// (the glass wall inside the wine that overlaps it) changes nothing and is not an interface.
#include "common/camera.glsl"
#include "envmap/environment.glsl"
#include "multiple_refraction/exit_interface.glsl"
#include "multiple_refraction/layered_step.glsl"

#ifndef LAYERED_LAYERS
#error "LAYERED_LAYERS (peeled layers) must be defined by the planner"
#endif
#ifndef LAYERED_DEPTH
#define LAYERED_DEPTH 8
#endif
#ifndef LAYERED_STEPS
#define LAYERED_STEPS 64
#endif
#ifndef LAYERED_REFINE
#define LAYERED_REFINE 6
#endif
const int LAYERED_PACKED = (LAYERED_LAYERS + 3) / 4;
const int LAYERED_MEDIA = LAYERED_LAYERS + LAYERED_PACKED;
// layers 0..K-1: (outward normal, object row); layers K..: the signed distances c, four per texel;
// layers K + ceil(K/4)..: the medium rank after the first m layers (m = 0..K), four per texel
uniform sampler2DArray u_layers;
uniform vec4 u_layered_bound;     // every glass object inside: centre, radius (world)
uniform float u_layered_pixels;   // longest step on screen, pixels
uniform int u_layered_self;       // the row of the object being shaded
#ifndef LAYERED_ROWS
#error "LAYERED_ROWS (2 per scene object) must be defined by the planner"
#endif
// per object k: [2k] = (ior, 0, outside ior, 0), [2k+1] = (sigma, 0). A uniform array, not a storage
// buffer: a fragment shader that reads storage loses llvmpipe's early depth test (3x the shading)
uniform vec4 u_layered_objects[LAYERED_ROWS];

float g_layered_self_ior = 1.5;

// The environment at the exact direction (mip level 0, as the tracer): the march's control flow
// differs between neighbouring pixels, where implicit texture derivatives are undefined.
vec3 layered_environment(vec3 X, vec3 d) { return environment_lod_at(X, d, 0.0); }

// True when a nearer glass surface than X covers this fragment's pixel: the fragment will lose
// the depth test to it, so its march is skipped (the surface pass shades every fragment of a
// non-convex mesh that arrives before its occluder; the knot has 2-4 per pixel).
bool layered_hidden(vec3 X) {
    float c0 = texelFetch(u_layers, ivec3(ivec2(gl_FragCoord.xy), LAYERED_LAYERS), 0).x;
    return c0 != 0.0 && distance(X, u_eye) > abs(c0) * (1.0 + 1e-5);
}

float layered_ior(int row) { return row == u_layered_self ? g_layered_self_ior : u_layered_objects[2 * row].x; }

// The medium (rank, -1: the scene's air) at texel px after its layer `below` (-1: at the eye).
int layered_medium(ivec2 px, int below) {
    int m = below + 1;
    return int(texelFetch(u_layers, ivec3(px, LAYERED_MEDIA + m / 4), 0)[m % 4]);
}
// Whether the medium at texel px after layer `below` (signed distance cb) differs from `medium`.
// With LAYERED_NESTED (the planner defines it when some glass object is inside another) the
// resolve pass's media are read; without, no object holds another, so the medium is glass
// exactly where the last layer is a front face, and the distances alone decide (one fetch less
// per step).
bool layered_changed(ivec2 px, int below, float cb, int medium) {
#ifdef LAYERED_NESTED
    return layered_medium(px, below) != medium;
#else
    return (below >= 0 && cb < 0.0) != (medium >= 0);
#endif
}
// The index and absorption of the medium of rank `rank`.
float layered_rank_ior(int rank) {
    return rank < 0 ? 1.0 : layered_ior(int(u_layered_objects[2 * rank + 1].w + 0.5));
}
vec3 layered_rank_sigma(int rank) {
    return rank < 0 ? vec3(0.0) : u_layered_objects[2 * int(u_layered_objects[2 * rank + 1].w + 0.5) + 1].xyz;
}

// X's texel and eye distance; false when X is behind the eye or off-screen.
bool layered_pixel(vec3 X, out ivec2 px, out float r) {
    vec2 xy = layered_window(X - u_eye, u_cam_right, u_cam_up, u_cam_forward, u_tan_half_fov, u_aspect, u_resolution);
    r = distance(X, u_eye);
    px = ivec2(floor(xy));
    return xy.x >= 0.0 && xy.y >= 0.0 && xy.x < u_resolution.x && xy.y < u_resolution.y;
}

// The layers about eye distance r at texel px: `below` the last with |c| < r (-1: none) and its c,
// `above` its successor's c (0: none).
void layered_bracket(ivec2 px, float r, out int below, out float c_below, out float c_above) {
    below = -1;
    c_below = 0.0;
    c_above = 0.0;
    for (int j = 0; j < LAYERED_PACKED; ++j) {
        vec4 c = texelFetch(u_layers, ivec3(px, LAYERED_LAYERS + j), 0);
        for (int i = 0; i < 4; ++i) {
            if (c[i] == 0.0) return;
            if (abs(c[i]) >= r) { c_above = c[i]; return; }
            below = 4 * j + i;
            c_below = c[i];
        }
    }
}

const int LAYERED_CROSSED = 0;    // met an interface
const int LAYERED_ESCAPED = 1;    // outside glass, left the bounding sphere or the screen
const int LAYERED_LOST = 2;       // inside glass, off-screen or out of steps
const int LAYERED_ENTER_HIT = -2; // (no nesting) the medium beyond is the crossed surface's object

struct LayeredHit {
    int kind;
    float s_before, s_after;      // the last sample on the ray's side and the first beyond
    int layer;                    // the crossed layer at texel px
    ivec2 px;
    int medium;                   // the medium beyond (rank, -1: air)
};

// The layer nearest eye distance r among the pair about it at texel px: its distance from r.
float layered_candidate(ivec2 px, float r, out int layer) {
    int below;
    float cb, ca;
    layered_bracket(px, r, below, cb, ca);
    float db = below >= 0 ? r - abs(cb) : 1e30;
    float da = ca != 0.0 ? abs(ca) - r : 1e30;
    layer = db <= da ? below : below + 1;
    return min(db, da);
}

// March X + s D, s in (0, s_max], in the medium `medium` until the medium changes.
LayeredHit layered_march(vec3 X, vec3 D, int medium, float s_max) {
    bool inside = medium >= 0;
    LayeredHit h = LayeredHit(inside ? LAYERED_LOST : LAYERED_ESCAPED, 0.0, 0.0, -1, ivec2(0), medium);
    float pixel_angle = 2.0 * u_tan_half_fov / u_resolution.y;
    float lo = 0.0, hi = -1.0, s = 0.0;
    ivec2 px;
    float r;
    if (!layered_pixel(X, px, r)) return h;
    int below;
    float cb, ca;
    layered_bracket(px, r, below, cb, ca);
    // the samples at lo and hi (texel, eye distance, bracket), kept for the crossing below
    ivec2 p0 = px, p1 = px;
    float r0 = r, r1 = r, cb0 = cb, ca0 = ca, cb1 = cb, ca1 = ca;
    int b0 = below, b1 = below;
    bool on1 = true;
    for (int k = 0; k < LAYERED_STEPS; ++k) {
        bool away = dot(D, X + s * D - u_eye) >= 0.0;
        float gap = away ? (ca != 0.0 ? abs(ca) - r : 1e30) : (below >= 0 ? r - abs(cb) : r);
        s += layered_step(X + s * D - u_eye, D, pixel_angle, u_layered_pixels, gap);
        if (s >= s_max) { if (!inside) h.s_before = s_max; return h; }
        if (!layered_pixel(X + s * D, px, r)) { h.s_before = lo; return h; }
        layered_bracket(px, r, below, cb, ca);
        if (layered_changed(px, below, cb, medium)) { hi = s; break; }
        lo = s;
        p0 = px; r0 = r; b0 = below; cb0 = cb; ca0 = ca;
    }
    h.s_before = lo;
    if (hi < 0.0) return h;
    p1 = px; r1 = r; b1 = below; cb1 = cb; ca1 = ca;
    for (int j = 0; j < LAYERED_REFINE; ++j) {
        float mid = 0.5 * (lo + hi);
        bool on = layered_pixel(X + mid * D, px, r), same = on;
        if (on) {
            layered_bracket(px, r, below, cb, ca);
            same = !layered_changed(px, below, cb, medium);
        }
        if (same) { lo = mid; p0 = px; r0 = r; b0 = below; cb0 = cb; ca0 = ca; }
        else { hi = mid; on1 = on; p1 = px; r1 = r; b1 = below; cb1 = cb; ca1 = ca; }
    }
    // the crossed surface: the layer nearest the ray's eye distance among the pair about it at the
    // two samples' texels (as layered_candidate, from the brackets the march already read)
    float db0 = b0 >= 0 ? r0 - abs(cb0) : 1e30, da0 = ca0 != 0.0 ? abs(ca0) - r0 : 1e30;
    float db1 = b1 >= 0 ? r1 - abs(cb1) : 1e30, da1 = ca1 != 0.0 ? abs(ca1) - r1 : 1e30;
    float d0 = min(db0, da0), d1 = on1 ? min(db1, da1) : 1e30;
    int l0 = db0 <= da0 ? b0 : b0 + 1, l1 = db1 <= da1 ? b1 : b1 + 1;
    if (min(d0, d1) >= 1e30) return h;
#ifdef LAYERED_NESTED
    if (on1) h.medium = layered_medium(p1, b1);
    if (h.medium == medium) return h;
#else
    h.medium = medium >= 0 ? -1 : LAYERED_ENTER_HIT;     // leave into air, or enter the object hit
#endif
    h.kind = LAYERED_CROSSED;
    h.s_before = lo;
    h.s_after = hi;
    h.layer = d1 <= d0 ? l1 : l0;
    h.px = d1 <= d0 ? p1 : p0;
    return h;
}

// The crossed surface's outward normal at X, bilinear between the four texels about X's window
// position over those whose nearest layer lies within `tol` of X's eye distance (the same surface);
// the crossed texel's own normal where none does. w of the result: the object row.
vec4 layered_normal(vec3 X, LayeredHit h, float tol) {
    vec4 own = texelFetch(u_layers, ivec3(h.px, h.layer), 0);
    vec2 xy = layered_window(X - u_eye, u_cam_right, u_cam_up, u_cam_forward, u_tan_half_fov, u_aspect, u_resolution);
    float r = distance(X, u_eye);
    vec2 f = xy - 0.5;
    ivec2 i0 = ivec2(floor(f));
    vec2 a = f - vec2(i0);
    ivec2 last = ivec2(u_resolution) - 1;
    vec3 sum = vec3(0.0);
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 p = clamp(i0 + o, ivec2(0), last);
        int layer;
        float d = layered_candidate(p, r, layer);
        if (d > tol || layer < 0 || layer >= LAYERED_LAYERS) continue;
        vec4 v = texelFetch(u_layers, ivec3(p, layer), 0);
        if (abs(v.w - own.w) > 0.5) continue;           // another object
        sum += (o.x == 1 ? a.x : 1.0 - a.x) * (o.y == 1 ? a.y : 1.0 - a.y) * v.xyz;
    }
    vec3 n = dot(sum, sum) > 1e-12 ? sum : own.xyz;
    return vec4(dot(n, n) > 1e-16 ? normalize(n) : vec3(0.0), own.w);
}

// All interfaces of the stronger branch from X along D (in the medium of rank `medium`, -1: air),
// starting with weight w; `path` adds up the lengths inside glass.
vec3 layered_paths(vec3 X, vec3 D, int medium, vec3 w, inout float path, out vec3 D_out) {
    vec3 color = vec3(0.0);
    for (int depth = 1; depth < LAYERED_DEPTH; ++depth) {
        LayeredHit h = layered_march(X, D, medium, layered_sphere_exit(X, D, u_layered_bound));
        float seg = h.kind == LAYERED_CROSSED ? 0.5 * (h.s_before + h.s_after) : h.s_before;
        if (medium >= 0) {
            w *= exp(-min(layered_rank_sigma(medium) * seg, vec3(80.0)));
            path += seg;
        }
        if (h.kind != LAYERED_CROSSED) {
            if (h.kind == LAYERED_LOST) g_refraction_coverage = 0.0;
            break;
        }
        vec3 X_hit = X + 0.5 * (h.s_before + h.s_after) * D;
        vec4 layer = layered_normal(X_hit, h, 3.0 * distance(X_hit, u_eye) * 2.0 * u_tan_half_fov / u_resolution.y);
        vec3 N_out = dot(layer.xyz, layer.xyz) > 0.0 ? layer.xyz : -D;
        if (h.medium == LAYERED_ENTER_HIT) h.medium = int(u_layered_objects[2 * int(layer.w + 0.5)].y);
        float n1 = layered_rank_ior(medium), n2 = layered_rank_ior(h.medium);
        vec3 N = faceforward(N_out, D, N_out);          // on D's side
        vec3 t = refract(D, N, n1 / n2);
        bool total_internal_reflection = dot(t, t) == 0.0;
        float R = total_internal_reflection ? 1.0 : fresnel(clamp(-dot(N, D), 0.0, 1.0), n1, n2);
        vec3 r = reflect(D, N);
        // the weaker branch goes to the environment: one lookup after the branch, not one in each
        // (where neighbouring pixels take different branches, llvmpipe runs both sides)
        vec3 weak_d, weak_w;
        if (R >= 0.5) {                                 // reflection stronger: stay on this side
            weak_d = total_internal_reflection ? r : normalize(t);
            weak_w = total_internal_reflection ? vec3(0.0) : w * (1.0 - R);
            X += h.s_before * D;
            D = r;
            w *= R;
        } else {                                        // transmission stronger: cross
            weak_d = r;
            weak_w = w * R;
            X += h.s_after * D;
            D = normalize(t);
            w *= 1.0 - R;
            medium = h.medium;
        }
        color += weak_w * layered_environment(X, weak_d);
    }
    D_out = D;
    return color + w * layered_environment(X, D);
}

// The medium the refracted ray starts in: the shaded object's own entering it through a front face,
// the one around it (its container's rank, -1: air) leaving it through a back face.
int layered_start_medium() {
    return int(gl_FrontFacing ? u_layered_objects[2 * u_layered_self].y : u_layered_objects[2 * u_layered_self].w);
}

// This dispersion sample's index of the shaded object, from the surface pass's eta = n1 / n2.
float layered_sample_ior(float eta) {
    float n_out = u_layered_objects[2 * u_layered_self].z;
    return gl_FrontFacing ? n_out / eta : eta * n_out;
}

// Absorption is applied per segment, so glass.glsl gets only the eye segment of a camera inside.
vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    if (layered_hidden(P)) {
        path_length = 0.0;
        return layered_environment(P, t);
    }
    g_layered_self_ior = layered_sample_ior(eta);
    float path = 0.0;
    vec3 D_out;
    vec3 c = layered_paths(P, t, layered_start_medium(), vec3(1.0), path, D_out);
    path_length = gl_FrontFacing ? 0.0 : distance(P, u_eye);
    return c;
}

vec3 refraction_exit(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    g_layered_self_ior = layered_sample_ior(eta);
    float path = 0.0;
    vec3 D_out;
    layered_paths(P, t, layered_start_medium(), vec3(1.0), path, D_out);
    path_length = path + (gl_FrontFacing ? 0.0 : distance(P, u_eye));
    return D_out;
}
