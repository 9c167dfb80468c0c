// Image-space heightfields of one object (Oliveira & Brauwers 2007; Davis & Wyman 2007): per
// pixel, the nearest back face's (and, with HEIGHTFIELD_FRONT, front face's) outward unit normal
// (xyz) and its distance r from the eye along the pixel ray (w; 0 where the object is absent).
// A point X with r = |X - eye| is inside when front.w < r < back.w at X's pixel. A ray's exit is
// the first of MARCH_STEPS linear samples that is not inside, refined by MARCH_REFINE bisections.
// Fragment shaders only (gl_FragCoord); every pass that reads them also gets the camera block.
#include "common/camera.glsl"
#include "envmap/environment.glsl"
#include "multiple_refraction/exit_interface.glsl"

#ifndef MARCH_STEPS
#define MARCH_STEPS 32
#endif
#ifndef MARCH_REFINE
#define MARCH_REFINE 8
#endif
uniform sampler2D u_backfaces;
#if defined(HEIGHTFIELD_FRONT)
uniform sampler2D u_frontfaces;   // bound only for Davis & Wyman: declared only then
#endif
uniform float u_march_length;   // no path inside is longer: the object's bounding-sphere diameter

const int HF_INSIDE = 0;
const int HF_BACK = 1;          // crossed the back layer
const int HF_FRONT = 2;         // crossed the front layer
const int HF_LOST = 3;          // off-screen, behind the eye, or outside the object's mask

// The window position (pixels) that sees X; false when X is behind the eye or off-screen.
bool heightfield_window(vec3 X, out vec2 xy) {
    vec4 clip = u_proj * u_view * vec4(X, 1.0);
    xy = vec2(0.0);
    if (clip.w <= 0.0) return false;
    vec2 uv = 0.5 * clip.xy / clip.w + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, vec2(1.0)))) return false;
    xy = uv * u_resolution;
    return true;
}

// Texels whose normals differ by more than this from the nearest texel's lie across a crease
// (a cube's edge): cos 25.8 degrees. A smooth mesh turns far less from one pixel to the next.
#ifndef HEIGHTFIELD_CREASE_COS
#define HEIGHTFIELD_CREASE_COS 0.9
#endif

// Bilinear lookup between texel centres over the covered texels on the nearest texel's side of
// any crease (w = 0 where none is). Blending across a crease would make a normal that belongs to
// neither face: a ray totally reflected by both faces then refracts out through the blend (the
// bright dots along a glass cube's edges), and its reflection turns the wrong way.
vec4 heightfield_sample(sampler2D layer, vec2 xy) {
    vec2 f = xy - 0.5;
    ivec2 i0 = ivec2(floor(f));
    vec2 a = f - vec2(i0);
    ivec2 last = ivec2(u_resolution) - 1;
    vec4 nearest = texelFetch(layer, clamp(ivec2(floor(xy)), ivec2(0), last), 0);
    vec4 sum = vec4(0.0);
    float weight = 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        vec4 v = texelFetch(layer, clamp(i0 + o, ivec2(0), last), 0);
        float w = (o.x == 1 ? a.x : 1.0 - a.x) * (o.y == 1 ? a.y : 1.0 - a.y);
        bool same_side = nearest.w <= 0.0 || dot(v.xyz, nearest.xyz) > HEIGHTFIELD_CREASE_COS;
        if (v.w > 0.0 && same_side) { sum += w * v; weight += w; }
    }
    return weight > 0.0 ? sum / weight : vec4(0.0);
}

int heightfield_state(vec3 X) {
    vec2 xy;
    if (!heightfield_window(X, xy)) return HF_LOST;
    vec4 b = heightfield_sample(u_backfaces, xy);
    if (b.w <= 0.0) return HF_LOST;
    float r = distance(X, u_eye);
    if (r >= b.w) return HF_BACK;
#if defined(HEIGHTFIELD_FRONT)
    vec4 f = heightfield_sample(u_frontfaces, xy);
    if (f.w > 0.0 && r <= f.w) return HF_FRONT;
#endif
    return HF_INSIDE;
}

struct HeightfieldHit {
    bool found;     // false: the ray was lost (see HF_LOST) or never left within u_march_length
    float s;        // distance along the ray to the exit point
    vec3 normal;    // outward unit normal there
};

// March X + s D for s in (s_min, u_march_length]: linear steps, then bisection.
HeightfieldHit heightfield_march(vec3 X, vec3 D, float s_min) {
    HeightfieldHit h = HeightfieldHit(false, 0.0, vec3(0.0));
    float ds = max(u_march_length - s_min, 0.0) / float(MARCH_STEPS);
    float lo = s_min, hi = -1.0;
    int state = HF_INSIDE;
    for (int k = 1; k <= MARCH_STEPS; ++k) {
        float s = s_min + ds * float(k);
        state = heightfield_state(X + s * D);
        if (state != HF_INSIDE) { hi = s; break; }
        lo = s;
    }
    if (hi < 0.0) return h;
    for (int j = 0; j < MARCH_REFINE; ++j) {
        float mid = 0.5 * (lo + hi);
        int sm = heightfield_state(X + mid * D);
        if (sm == HF_INSIDE) lo = mid; else { hi = mid; state = sm; }
    }
    if (state == HF_LOST) return h;
    vec2 xy;
    heightfield_window(X + hi * D, xy);
#if defined(HEIGHTFIELD_FRONT)
    vec4 v = state == HF_BACK ? heightfield_sample(u_backfaces, xy) : heightfield_sample(u_frontfaces, xy);
#else
    vec4 v = heightfield_sample(u_backfaces, xy);   // HF_FRONT needs the front layer
#endif
    float len = length(v.xyz);
    if (len < 1e-8) return h;
    h.found = true;
    h.s = hi;
    h.normal = v.xyz / len;
    return h;
}

// World size of a pixel at X: the smallest step worth taking after a reflection.
float heightfield_pixel_size(vec3 X) {
    return distance(X, u_eye) * 2.0 * u_tan_half_fov / u_resolution.y;
}

// The view ray's length inside at this fragment (back layer minus the fragment's distance), or
// -1 where the back layer does not cover the pixel.
float heightfield_view_thickness(vec3 P) {
    vec4 b = texelFetch(u_backfaces, ivec2(gl_FragCoord.xy), 0);
    return b.w > 0.0 ? max(b.w - distance(P, u_eye), 0.0) : -1.0;
}

// What leaves an exit point: the refracted share, and the internally reflected share sent on
// to the environment along its reflection (so a white environment stays exactly white).
vec3 exit_radiance(vec3 X, vec3 T, vec3 N_out, float eta_out) {
    float R = exit_reflectance(T, N_out, eta_out);
    vec3 refl = reflect(T, exit_normal(T, N_out));
    return (1.0 - R) * environment_at(X, exit_direction(T, N_out, eta_out)) + R * environment_at(X, refl);
}

// Where the refracted ray leaves, as an image-space mode found it.
const int EXIT_FOUND = 0;       // leaves at an exit point with outward normal `normal`, inside along T
const int EXIT_LOST = 1;        // lost: the single interface stands in, along T (flagged)
const int EXIT_NONE = 2;        // the ray refracted out of the object already (camera inside)
struct RefractionExit {
    int kind;
    vec3 T;
    vec3 normal;
    float path_length;          // distance travelled inside, world units
};

RefractionExit exit_found(vec3 T, vec3 N_out, float path) { return RefractionExit(EXIT_FOUND, T, N_out, path); }
RefractionExit exit_lost(vec3 T, float path) { return RefractionExit(EXIT_LOST, T, vec3(0.0), path); }
RefractionExit exit_none(vec3 P, vec3 t) { return RefractionExit(EXIT_NONE, t, vec3(0.0), distance(P, u_eye)); }

// refracted_radiance() of an image-space mode, from its exit (P: the entry point; the exit point
// is P + path_length T).
vec3 image_space_radiance(vec3 P, RefractionExit e, float eta, out float path_length) {
    path_length = e.path_length;
    if (e.kind == EXIT_FOUND) return exit_radiance(P + e.path_length * e.T, e.T, e.normal, 1.0 / eta);
    if (e.kind == EXIT_LOST) g_refraction_coverage = 0.0;
    return environment_at(P, e.T);
}

// The direction the light finally leaves along (its strongest branch), for the exit probe.
vec3 image_space_exit(RefractionExit e, float eta, out float path_length) {
    path_length = e.path_length;
    if (e.kind == EXIT_FOUND) return exit_direction(e.T, e.normal, 1.0 / eta);
    if (e.kind == EXIT_LOST) g_refraction_coverage = 0.0;
    return e.T;
}
