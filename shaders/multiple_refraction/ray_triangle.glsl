// Moller & Trumbore 1997, "Fast, minimum storage ray-triangle intersection" (JGT 2(1)):
//   q = cross(d, e2), a = dot(e1, q), s = o - p0, r = cross(s, e1),
//   u = dot(s, q) / a, v = dot(d, r) / a, t = dot(e2, r) / a;  a hit has u, v >= 0, u + v <= 1, t > 0.
// ray_triangle returns vec3(t, u, v), or (-1, 0, 0) for a miss (parallel, outside, behind the origin).
// ray_box is the Kay & Kajiya 1986 slab test: the parameter span (t_near, t_far) inside [lo, hi];
// the box is missed when t_near > t_far. inv_d = 1 / d with zero components made tiny, not 0.
// ray_box_steps is the same test for a box given in steps of a grid, corners lo0 + q * size:
// base = (lo0 - o) * inv_d and step = size * inv_d per ray, so a corner's slab is base + q * step.

// Edges are widened by RAY_TRIANGLE_SLACK (barycentric units) so that float32 rounding cannot
// leave a crack where a ray passes exactly through a shared edge or vertex.
const float RAY_TRIANGLE_SLACK = 1e-5;

vec3 ray_triangle(vec3 o, vec3 d, vec3 p0, vec3 e1, vec3 e2) {
    vec3 q = cross(d, e2);
    float a = dot(e1, q);
    bool parallel = abs(a) < 1e-12;
    if (parallel) return vec3(-1.0, 0.0, 0.0);
    float f = 1.0 / a;
    vec3 s = o - p0;
    float u = f * dot(s, q);
    vec3 r = cross(s, e1);
    float v = f * dot(d, r);
    float t = f * dot(e2, r);
    bool inside = u >= -RAY_TRIANGLE_SLACK && v >= -RAY_TRIANGLE_SLACK && u + v <= 1.0 + RAY_TRIANGLE_SLACK;
    return inside && t > 0.0 ? vec3(t, u, v) : vec3(-1.0, 0.0, 0.0);
}

vec2 ray_box(vec3 o, vec3 inv_d, vec3 lo, vec3 hi) {
    vec3 t0 = (lo - o) * inv_d;
    vec3 t1 = (hi - o) * inv_d;
    vec3 near = min(t0, t1);
    vec3 far = max(t0, t1);
    return vec2(max(max(near.x, near.y), near.z), min(min(far.x, far.y), far.z));
}

vec2 ray_box_steps(vec3 base, vec3 step, vec3 qlo, vec3 qhi) {
    vec3 t0 = base + qlo * step;
    vec3 t1 = base + qhi * step;
    vec3 near = min(t0, t1);
    vec3 far = max(t0, t1);
    return vec2(max(max(near.x, near.y), near.z), min(min(far.x, far.y), far.z));
}
