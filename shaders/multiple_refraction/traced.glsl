// Whitted 1980, "An improved illumination model for shaded display" (CACM 23(6)): the refracted
// and reflected rays are traced through the scene's triangles, split by exact Fresnel at every
// interface, w -> R w along reflect(d, N) and (1 - R) w along refract(d, N, n1 / n2) (R = 1 under
// TIR), with absorption w *= exp(-sigma t) on every segment, sigma of the medium it crosses.
// After TRACE_DEPTH interfaces, or below TRACE_MIN_WEIGHT, the remaining weight goes on to the
// environment, so a white environment gives exactly 1. The stronger branch is followed; the
// weaker waits on a stack of TRACE_STACK rays (when it is full the weaker goes straight to the
// environment). Each ray reads the environment at its exact direction (mip level 0).
// Nested and touching media by priority (Schmidt & Budge 2002, "Simple nested dielectrics in ray
// traced images", JGT 7(2)): each ray carries the set of media it is inside (a bit mask over
// ranks; rank = nesting depth, then object index, so an object inside another wins); it travels
// in the medium of highest rank, and a surface is an interface only where crossing it changes
// that medium: n1 = index before, n2 = after (air = 1). A surface that leaves the index unchanged
// (a lower-ranked object's, or eta = 1) is passed straight through and does not count toward
// TRACE_DEPTH. Touching media (wine against its glass): model the liquid overlapping slightly into
// the glass wall; in the overlap the liquid (inside the glass, so higher rank) wins, the interface
// is the liquid's own surface with n_liquid / n_glass, and no crack of air opens between them.
// Inside or outside of an object is decided by the geometric normal (dot(d, Ng) > 0 leaves it).
// Mirrors reflect with their colour; diffuse objects end a path with the surface pass's diffuse
// shading (multiple_refraction/trace_opaque.glsl).
#include "multiple_refraction/bvh.glsl"
#include "multiple_refraction/trace_opaque.glsl"
#ifndef TRACE_DEPTH
#define TRACE_DEPTH 8
#endif
#ifndef TRACE_STACK
#define TRACE_STACK 8
#endif
#ifndef TRACE_MIN_WEIGHT
#define TRACE_MIN_WEIGHT 1e-4
#endif
// Path-weight pruning with a bounded error: a weaker branch whose true weight (its throughput
// times the Fresnel weight of the tree it belongs to) still fits in the pixel's budget of
// TRACE_PRUNE goes straight to the environment instead of being traced, and its weight is charged
// to the budget (a whole tree whose weight fits, such as a weak first reflection, too). The
// pruned radiance differs from the traced one by at most the branch's weight
// times max|L - L_env| <= max radiance, so each pixel's error is at most TRACE_PRUNE * max(env)
// (per tree; reflection and refraction trees are weighted R and 1 - R, so in all). 0: exact.
#ifndef TRACE_PRUNE
#define TRACE_PRUNE 0.0
#endif
// per object row k: trace_objects[2k] = (ior, kind, outside ior, its medium rank, -1 if opaque),
// trace_objects[2k+1] = (sigma or colour, row of the object of rank k); integers in w as float bits
layout(std430, binding = 7) readonly buffer TraceObjects { vec4 trace_objects[]; };
uniform int u_trace_self;         // the row of the object being shaded
uniform uvec2 u_trace_outside;    // media around it: its containers' rank bits
uniform float u_trace_epsilon;    // spawn offset along the geometric normal, world units

const int TRACE_GLASS = 0;
const int TRACE_MIRROR = 1;
const int TRACE_DIFFUSE = 2;

struct TraceRay {
    vec3 o;
    vec3 d;
    vec3 w;         // RGB weight
    int depth;      // interfaces met so far
    uvec2 media;    // bit r: inside the medium of rank r (ranks 32..63 in .y)
    int tree;       // which of trace_pair's two trees it belongs to (0, 1)
};

float g_trace_self_ior = 1.5;     // this dispersion sample's index for the object being shaded
float g_trace_importance = 1.0;   // the weight the surface pass gives the tree being traced (R or 1 - R)
bool g_trace_lengths = false;     // the lengths inside are wanted (trace_strongest), not radiance alone

float trace_max(vec3 w) { return max(w.x, max(w.y, w.z)); }

vec3 trace_environment(vec3 d) { return environment_lod(d, 0.0); }

// The medium a ray travels in: the highest rank of its mask, -1 for the scene's air.
int trace_medium(uvec2 media) { return media.y != 0u ? 32 + findMSB(media.y) : findMSB(media.x); }
uvec2 trace_medium_bit(int rank) {
    return rank < 0 ? uvec2(0u) : rank < 32 ? uvec2(1u << uint(rank), 0u) : uvec2(0u, 1u << uint(rank - 32));
}
int trace_medium_row(int rank) { return floatBitsToInt(trace_objects[2 * rank + 1].w); }
float trace_medium_ior(int rank) {
    if (rank < 0) return 1.0;
    int row = trace_medium_row(rank);
    return row == u_trace_self ? g_trace_self_ior : trace_objects[2 * row].x;
}
vec3 trace_medium_sigma(int rank) { return rank < 0 ? vec3(0.0) : trace_objects[2 * trace_medium_row(rank) + 1].xyz; }

// Fresnel split about normal N on the incident side (exact, unpolarised).
void trace_scatter(vec3 d, vec3 N, float n1, float n2, out float R, out vec3 r, out vec3 t) {
    t = refract(d, N, n1 / n2);
    bool total_internal_reflection = dot(t, t) == 0.0;
    R = total_internal_reflection ? 1.0 : fresnel_exact(clamp(-dot(N, d), 0.0, 1.0), n1, n2);
    r = reflect(d, N);
    t = total_internal_reflection ? r : normalize(t);
}

// As glfx.reference.multiple_refraction: the shading normal, unless it sends a direction to the wrong side of
// the geometric surface, where the geometric normal is used instead.
void trace_split(vec3 d, vec3 Ng_inc, vec3 Ns_inc, float n1, float n2, out float R, out vec3 r, out vec3 t) {
    trace_scatter(d, Ns_inc, n1, n2, R, r, t);
    bool wrong = dot(r, Ng_inc) <= 0.0 || (R < 1.0 && dot(t, Ng_inc) >= 0.0);
    if (wrong) trace_scatter(d, Ng_inc, n1, n2, R, r, t);
}

// Advance r to its next interface. False when r has ended: in the environment along r.d with
// weight `sky` (the caller looks it up, once a turn: every call site of a procedural environment
// costs its whole code on every turn on llvmpipe), or on a diffuse object (its radiance added to
// `color`); otherwise r is the stronger child and `weak` the other one (weight 0 when there is none).
// `inside` adds up the lengths of r's segments inside a medium other than air.
bool trace_step(inout TraceRay r, out TraceRay weak, inout vec3 color, out vec3 sky, inout float inside) {
    weak = TraceRay(r.o, r.d, vec3(0.0), r.depth, r.media, r.tree);
    sky = vec3(0.0);
    bool light = g_trace_importance * trace_max(r.w) < TRACE_MIN_WEIGHT;
#ifndef TRACE_ABSORBS
    // No medium absorbs: a ray at the depth limit ends in the environment along its direction
    // whatever it meets (a surface is passed straight through, or ends the path there), so it is
    // not traced. Exact; measured by the path length (trace_strongest), it is traced.
    light = light || (r.depth >= TRACE_DEPTH && !g_trace_lengths);
#endif
    if (light) {
        sky = r.w;
        return false;
    }
    TraceHit h = trace_closest(r.o, r.d);
    if (h.tri < 0) {
        sky = r.w;
        return false;
    }
    int before = trace_medium(r.media);
    if (before >= 0) {
#ifdef TRACE_ABSORBS
        r.w *= exp(-min(trace_medium_sigma(before) * h.t, vec3(80.0)));
#endif
        inside += h.t;
    }
    int row = 2 * trace_tri_object(h.tri);
    vec4 m0 = trace_objects[row], m1 = trace_objects[row + 1];
    int kind = int(m0.y + 0.5);
    vec3 Ng = normalize(trace_tri_face(h.tri));
    vec3 P = r.o + h.t * r.d;
    bool leaving = dot(r.d, Ng) > 0.0;
    vec3 Ng_inc = leaving ? -Ng : Ng;
    uvec2 bit = trace_medium_bit(floatBitsToInt(m0.w));
    uvec2 media_after = leaving ? r.media & ~bit : r.media | bit;
    int after = trace_medium(media_after);
    float n1 = trace_medium_ior(before), n2 = trace_medium_ior(after);
    if (kind == TRACE_GLASS && n1 == n2) {       // no index change: straight on, not counted
        float past = u_trace_epsilon / max(abs(dot(r.d, Ng)), 0.1);    // along d: the ray's line is kept
        if (after >= 0) {                                               // and the step absorbed
#ifdef TRACE_ABSORBS
            r.w *= exp(-min(trace_medium_sigma(after) * past, vec3(80.0)));
#endif
            inside += past;
        }
        r = TraceRay(P + past * r.d, r.d, r.w, r.depth, media_after, r.tree);
        return true;
    }
    if (r.depth >= TRACE_DEPTH) {
        sky = r.w;
        return false;
    }
    vec3 Ns = trace_tri_shading(h.tri, h.uv);
    Ns = dot(Ns, Ns) > 1e-16 ? normalize(Ns) : Ng;
    vec3 Ns_inc = dot(Ns, Ng_inc) < 0.0 ? -Ns : Ns;
    // only the kinds the scene has are compiled in (TRACE_HAS_DIFFUSE, TRACE_HAS_MIRROR)
#ifdef TRACE_HAS_DIFFUSE
    if (kind == TRACE_DIFFUSE) {
        color += r.w * trace_diffuse(P, dot(Ns, Ng) < 0.0 ? -Ns : Ns, m0, m1);
        return false;
    }
#endif
#ifdef TRACE_HAS_MIRROR
    if (kind == TRACE_MIRROR) {
        r = TraceRay(P + u_trace_epsilon * Ng_inc, reflect(r.d, Ns_inc), r.w * m1.xyz, r.depth + 1, r.media, r.tree);
        return true;
    }
#endif
    float R;
    vec3 dr, dt;
    trace_split(r.d, Ng_inc, Ns_inc, n1, n2, R, dr, dt);
    TraceRay refl = TraceRay(P + u_trace_epsilon * Ng_inc, dr, r.w * R, r.depth + 1, r.media, r.tree);
    TraceRay refr = TraceRay(P - u_trace_epsilon * Ng_inc, dt, r.w * (1.0 - R), r.depth + 1, media_after, r.tree);
    bool reflection_stronger = R >= 0.5;
    weak = reflection_stronger ? refr : refl;
    r = reflection_stronger ? refl : refr;
    return true;
}

// All branches of two ray trees, in one loop: `first` and `second` with the weights the surface
// pass gives them (importance: R or 1 - R) and the index of the shaded object each sees (a
// dispersion sample's, or the table's), their radiance in c0 and c1. One loop, not one call per
// tree: llvmpipe runs every instruction of a loop's body on each turn, whether or not any pixel
// needs it, so each inlined copy of the tracer cost its whole body at every pixel (a frame that
// traces nothing took 53-92 ms of the knot's ~200). Each tree has its own pruning budget; the
// second waits at the bottom of the stack while the first is traced.
void trace_pair(TraceRay first, TraceRay second, vec2 importance, vec2 self_ior, out vec3 c0, out vec3 c1) {
    TraceRay stack[TRACE_STACK + 1];
    int sp = 0;
    c0 = vec3(0.0);
    c1 = vec3(0.0);
    float inside = 0.0;
    vec2 budget = vec2(TRACE_PRUNE);  // of true path weight per tree, pruned so far charged against it
    first.tree = 0;
    second.tree = 1;
    // a tree whose whole weight fits its budget goes straight to the environment (a weak reflection)
    if (importance.y * trace_max(second.w) <= budget.y) c1 = second.w * trace_environment(second.d);
    else stack[sp++] = second;
    TraceRay r = first;
    bool go = importance.x * trace_max(first.w) > budget.x;
    if (!go) c0 = first.w * trace_environment(first.d);
    for (;;) {
        if (!go) {
            if (sp == 0) break;
            r = stack[--sp];
        }
        go = false;
        bool one = r.tree == 1;
        g_trace_importance = one ? importance.y : importance.x;
        g_trace_self_ior = one ? self_ior.y : self_ior.x;
        float bud = one ? budget.y : budget.x;
        vec3 color = vec3(0.0);
        for (;;) {
            TraceRay weak;
            vec3 sky;
            bool more = trace_step(r, weak, color, sky, inside);
            float m = more ? g_trace_importance * trace_max(weak.w) : 0.0;
            bool prune = m > 0.0 && m <= bud;
            bud -= prune ? m : 0.0;
            bool keep = m > 0.0 && !prune && m >= TRACE_MIN_WEIGHT && sp < TRACE_STACK + 1;
            // the turn's one environment lookup: where r ended, or the weak branch not kept
            color += (more ? (m > 0.0 && !keep ? weak.w : vec3(0.0)) : sky) * trace_environment(more ? weak.d : r.d);
            if (keep) stack[sp++] = weak;
            if (!more) break;
        }
        budget = one ? vec2(budget.x, bud) : vec2(bud, budget.y);
        c0 += one ? vec3(0.0) : color;
        c1 += one ? color : vec3(0.0);
    }
}

// All branches of the ray tree below `start` (importance g_trace_importance, index g_trace_self_ior).
vec3 trace_paths(TraceRay start) {
    vec3 c0, c1;
    trace_pair(start, TraceRay(start.o, start.d, vec3(0.0), start.depth, start.media, 1),
               vec2(g_trace_importance, 0.0), vec2(g_trace_self_ior), c0, c1);
    return c0;
}

// The stronger branch only: the direction it finally leaves along and its length inside glass.
vec3 trace_strongest(TraceRay r, out float inside) {
    g_trace_lengths = true;
    TraceRay weak;
    vec3 color = vec3(0.0), sky;
    inside = 0.0;
    while (trace_step(r, weak, color, sky, inside)) {}
    return r.d;
}

// The media at the eye: those around the shaded object, and the object's own when a back face is
// seen first (the camera is inside it). The segment from the eye to P absorbs in the top one (as
// glfx.reference.trace_media counts it).
uvec2 trace_eye_media() {
    uvec2 around = u_trace_outside;
    return gl_FrontFacing ? around : around | trace_medium_bit(floatBitsToInt(trace_objects[2 * u_trace_self].w));
}
float trace_eye_segment(vec3 P) { return trace_medium(trace_eye_media()) >= 0 ? distance(P, u_eye) : 0.0; }
vec3 trace_eye_weight(vec3 P) {
    return exp(-min(trace_medium_sigma(trace_medium(trace_eye_media())) * trace_eye_segment(P), vec3(80.0)));
}
// The media past the shaded object's surface (the refracted ray's).
uvec2 trace_through_media() {
    return trace_eye_media() ^ trace_medium_bit(floatBitsToInt(trace_objects[2 * u_trace_self].w));
}

// This dispersion sample's index of the shaded object, from the surface pass's eta = n1 / n2 and
// the index around the object (entering: n1 is the outside; leaving: n2 is). Within float32
// rounding of the table's index it is that index, so that an index-matched neighbour stays
// index-matched (n1 == n2 exactly, passed straight through).
float trace_sample_ior(float eta) {
    float n_out = trace_objects[2 * u_trace_self].z, n = trace_objects[2 * u_trace_self].x;
    float sample_ior = gl_FrontFacing ? n_out / eta : eta * n_out;
    return abs(sample_ior - n) <= 1e-6 * n ? n : sample_ior;
}

// The two trees a glass pixel starts, and the weight the surface pass gives each: the refracted
// ray along t (1 - R, 0 under TIR; the index is this dispersion sample's) and the reflected one
// (R, between the media before and past the surface; the shaded object's index is the table's).
TraceRay trace_refracted_start(vec3 P, vec3 N, vec3 t) {
    return TraceRay(P - u_trace_epsilon * N, t, trace_eye_weight(P), 1, trace_through_media(), 0);
}
TraceRay trace_reflected_start(vec3 P, vec3 I, vec3 N) {
    return TraceRay(P + u_trace_epsilon * N, reflect(I, N), trace_eye_weight(P), 1, trace_eye_media(), 1);
}
float trace_refracted_importance(vec3 I, vec3 N, float eta) {
    return 1.0 - fresnel_exact(clamp(-dot(N, I), 0.0, 1.0), eta, 1.0);
}
float trace_table_ior() { return trace_objects[2 * u_trace_self].x; }
float trace_reflected_importance(vec3 I, vec3 N) {
    g_trace_self_ior = trace_table_ior();
    return fresnel_exact(clamp(-dot(N, I), 0.0, 1.0), trace_medium_ior(trace_medium(trace_eye_media())),
                         trace_medium_ior(trace_medium(trace_through_media())));
}

// Absorption is applied segment by segment above, so glass.glsl gets path_length = 0.
vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    g_trace_self_ior = trace_sample_ior(eta);
    g_trace_importance = trace_refracted_importance(I, N, eta);
    path_length = 0.0;
    return trace_paths(trace_refracted_start(P, N, t));
}

vec3 reflected_radiance(vec3 P, vec3 I, vec3 N) {
    g_trace_importance = trace_reflected_importance(I, N);     // g_trace_self_ior: the table's
    return trace_paths(trace_reflected_start(P, I, N));
}

// refracted_radiance and, when `with_reflection`, reflected_radiance (into `refl`; else it is left
// as it is) of one dispersion sample, traced in one loop (trace_pair): the surface pass's glass shading.
vec3 traced_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, bool with_reflection, inout vec3 refl) {
    vec2 importance = vec2(trace_refracted_importance(I, N, eta), trace_reflected_importance(I, N));
    TraceRay reflected = trace_reflected_start(P, I, N);
    reflected.w = with_reflection ? reflected.w : vec3(0.0);
    vec3 trans, r;
    trace_pair(trace_refracted_start(P, N, t), reflected, importance, vec2(trace_sample_ior(eta), trace_table_ior()),
               trans, r);
    refl = with_reflection ? r : refl;
    return trans;
}

vec3 refraction_exit(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    g_trace_self_ior = trace_sample_ior(eta);
    g_trace_importance = 1.0;
    vec3 e = trace_strongest(TraceRay(P - u_trace_epsilon * N, t, vec3(1.0), 1, trace_through_media(), 0), path_length);
    path_length += trace_eye_segment(P);
    return e;
}
