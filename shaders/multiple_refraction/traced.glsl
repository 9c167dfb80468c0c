// Whitted 1980, "An improved illumination model for shaded display" (CACM 23(6)): the refracted
// and reflected rays are traced through the scene's triangles, split by exact Fresnel at every
// interface, w -> R w along reflect(d, N) and (1 - R) w along refract(d, N, n1 / n2) (R = 1 under
// TIR), with absorption w *= exp(-sigma t) on every segment inside glass. After TRACE_DEPTH
// interfaces, or below TRACE_MIN_WEIGHT, the remaining weight goes on to the environment, so a
// white environment gives exactly 1. The stronger branch is followed; the weaker waits on a stack
// of TRACE_STACK rays (when it is full the weaker goes straight to the environment).
// Each ray reads the environment at its exact direction (mip level 0): a point-sampled reference.
// Inside or outside is decided by the geometric normal (dot(d, Ng) > 0 leaves the object hit), and
// an interface refracts with the object's index and the index of the medium around it (the
// table's third column: glfx.Scene.outside_ior, air unless the object is inside another one);
// objects must not overlap. Mirrors reflect with their colour; diffuse objects end a path with
// the surface pass's diffuse shading (multiple_refraction/trace_opaque.glsl).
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
// per object row k: trace_objects[2k] = (ior, kind, outside ior, 0), trace_objects[2k+1] = (sigma or colour, 0)
layout(std430, binding = 7) readonly buffer TraceObjects { vec4 trace_objects[]; };
uniform int u_trace_self;         // the row of the object being shaded
uniform float u_trace_epsilon;    // spawn offset along the geometric normal, world units

const int TRACE_GLASS = 0;
const int TRACE_MIRROR = 1;
const int TRACE_DIFFUSE = 2;

struct TraceRay {
    vec3 o;
    vec3 d;
    vec3 w;         // RGB weight
    int depth;      // interfaces met so far
};

float g_trace_self_ior = 1.5;     // this dispersion sample's index for the object being shaded

float trace_max(vec3 w) { return max(w.x, max(w.y, w.z)); }

vec3 trace_environment(vec3 d) { return environment_lod(d, 0.0); }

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

// Advance r to its next interface. False when r has ended (its radiance added to `color`);
// otherwise r is the stronger child and `weak` the other one (weight 0 when there is none).
// `inside` adds up the lengths of r's segments inside glass.
bool trace_step(inout TraceRay r, out TraceRay weak, inout vec3 color, inout float inside) {
    weak = TraceRay(r.o, r.d, vec3(0.0), r.depth);
    if (trace_max(r.w) < TRACE_MIN_WEIGHT) {
        color += r.w * trace_environment(r.d);
        return false;
    }
    TraceHit h = trace_closest(r.o, r.d);
    if (h.tri < 0) {
        color += r.w * trace_environment(r.d);
        return false;
    }
    int j = 6 * h.tri;
    int row = 2 * floatBitsToInt(trace_tris[j].w);
    vec4 m0 = trace_objects[row], m1 = trace_objects[row + 1];
    int kind = int(m0.y + 0.5);
    vec3 Ng = normalize(cross(trace_tris[j + 1].xyz, trace_tris[j + 2].xyz));
    vec3 P = r.o + h.t * r.d;
    bool leaving = dot(r.d, Ng) > 0.0;
    if (leaving && kind == TRACE_GLASS) {
        r.w *= exp(-min(m1.xyz * h.t, vec3(80.0)));
        inside += h.t;
    }
    if (r.depth >= TRACE_DEPTH) {
        color += r.w * trace_environment(r.d);
        return false;
    }
    vec3 Ng_inc = leaving ? -Ng : Ng;
    vec3 Ns = (1.0 - h.uv.x - h.uv.y) * trace_tris[j + 3].xyz + h.uv.x * trace_tris[j + 4].xyz
            + h.uv.y * trace_tris[j + 5].xyz;
    Ns = dot(Ns, Ns) > 1e-16 ? normalize(Ns) : Ng;
    vec3 Ns_inc = dot(Ns, Ng_inc) < 0.0 ? -Ns : Ns;
    if (kind == TRACE_DIFFUSE) {
        color += r.w * trace_diffuse(P, dot(Ns, Ng) < 0.0 ? -Ns : Ns, m0, m1);
        return false;
    }
    if (kind == TRACE_MIRROR) {
        r = TraceRay(P + u_trace_epsilon * Ng_inc, reflect(r.d, Ns_inc), r.w * m1.xyz, r.depth + 1);
        return true;
    }
    float n = row == 2 * u_trace_self ? g_trace_self_ior : m0.x, n_out = m0.z;
    float R;
    vec3 dr, dt;
    trace_split(r.d, Ng_inc, Ns_inc, leaving ? n : n_out, leaving ? n_out : n, R, dr, dt);
    TraceRay refl = TraceRay(P + u_trace_epsilon * Ng_inc, dr, r.w * R, r.depth + 1);
    TraceRay refr = TraceRay(P - u_trace_epsilon * Ng_inc, dt, r.w * (1.0 - R), r.depth + 1);
    bool reflection_stronger = R >= 0.5;
    weak = reflection_stronger ? refr : refl;
    r = reflection_stronger ? refl : refr;
    return true;
}

// All branches of the ray tree below `start`.
vec3 trace_paths(TraceRay start) {
    TraceRay stack[TRACE_STACK];
    int sp = 0;
    vec3 color = vec3(0.0);
    float inside = 0.0;
    TraceRay r = start;
    for (;;) {
        TraceRay weak;
        while (trace_step(r, weak, color, inside)) {
            if (trace_max(weak.w) <= 0.0) continue;
            if (trace_max(weak.w) < TRACE_MIN_WEIGHT || sp == TRACE_STACK) color += weak.w * trace_environment(weak.d);
            else stack[sp++] = weak;
        }
        if (sp == 0) break;
        r = stack[--sp];
    }
    return color;
}

// The stronger branch only: the direction it finally leaves along and its length inside glass.
vec3 trace_strongest(TraceRay r, out float inside) {
    TraceRay weak;
    vec3 color = vec3(0.0);
    inside = 0.0;
    while (trace_step(r, weak, color, inside)) {}
    return r.d;
}

// A back face of the shaded object seen first: the camera is inside, and the segment from the
// eye to P is inside glass too (as glfx.reference.trace_glass counts it).
float trace_eye_segment(vec3 P) { return gl_FrontFacing ? 0.0 : distance(P, u_eye); }
vec3 trace_eye_weight(vec3 P) {
    return exp(-min(trace_objects[2 * u_trace_self + 1].xyz * trace_eye_segment(P), vec3(80.0)));
}

// This dispersion sample's index of the shaded object, from the surface pass's eta = n1 / n2 and
// the index around the object (entering: n1 is the outside; leaving: n2 is).
float trace_sample_ior(float eta) {
    float n_out = trace_objects[2 * u_trace_self].z;
    return gl_FrontFacing ? n_out / eta : eta * n_out;
}

// Absorption is applied segment by segment above, so glass.glsl gets path_length = 0.
vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    g_trace_self_ior = trace_sample_ior(eta);
    path_length = 0.0;
    return trace_paths(TraceRay(P - u_trace_epsilon * N, t, trace_eye_weight(P), 1));
}

vec3 reflected_radiance(vec3 P, vec3 I, vec3 N) {
    g_trace_self_ior = trace_objects[2 * u_trace_self].x;
    return trace_paths(TraceRay(P + u_trace_epsilon * N, reflect(I, N), trace_eye_weight(P), 1));
}

vec3 refraction_exit(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    g_trace_self_ior = trace_sample_ior(eta);
    vec3 e = trace_strongest(TraceRay(P - u_trace_epsilon * N, t, vec3(1.0), 1), path_length);
    path_length += trace_eye_segment(P);
    return e;
}
