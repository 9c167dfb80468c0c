// The exact footprint of a caustic-mesh triangle on one pixel (PHYSICS.md section 7): the
// triangle, in pixel units, clipped to the pixel's square by the four half-planes of its sides
// (Sutherland & Hodgman 1974, "Reentrant polygon clipping"), then the clipped polygon's area and
// first moment (the shoelace formula). A triangle's flux shared out by these areas is conserved
// exactly and box-filtered: no pixel-centre sampling, so no moire where the landing triangles
// are about a pixel in size, and no dropped sub-pixel triangles.
//   triangle_pixel_overlap(a, b, c, lo) = vec3(area, moment):  the triangle (a, b, c) clipped to
//   the unit square [lo, lo + 1]^2; area in pixels^2 and its first moment about lo (area times
//   the centroid's offset from lo: well conditioned where the centroid of a sliver is not; the
//   centroid is lo + moment / area); (0, 0, 0) when they do not overlap; either winding.
//   barycentric_weights(p, a, b, c): p's barycentric coordinates in (a, b, c) (the vertex
//   weights of a linear function at p; (1/3, 1/3, 1/3) for a degenerate triangle).

// signed distance of p inside the unit square's side e (x >= 0, x <= 1, y >= 0, y <= 1)
#define COVERAGE_SIDE(e, p) ((e) == 0 ? (p).x : (e) == 1 ? 1.0 - (p).x : (e) == 2 ? (p).y : 1.0 - (p).y)

vec3 triangle_pixel_overlap(vec2 a, vec2 b, vec2 c, vec2 lo) {
    vec2 P[7];
    vec2 Q[7];
    P[0] = a - lo; P[1] = b - lo; P[2] = c - lo;          // relative to the square: small numbers
    int n = 3;
    for (int e = 0; e < 4; ++e) {
        int m = 0;
        for (int i = 0; i < n; ++i) {
            vec2 p = P[i], q = P[i + 1 < n ? i + 1 : 0];
            float dp = COVERAGE_SIDE(e, p), dq = COVERAGE_SIDE(e, q);
            if (dp >= 0.0) Q[m++] = p;
            if ((dp >= 0.0) != (dq >= 0.0)) Q[m++] = p + (q - p) * (dp / (dp - dq));
        }
        n = m;
        for (int i = 0; i < n; ++i) P[i] = Q[i];
    }
    float a2 = 0.0;
    vec2 cs = vec2(0.0);
    for (int i = 0; i < n; ++i) {
        vec2 p = P[i], q = P[i + 1 < n ? i + 1 : 0];
        float k = p.x * q.y - q.x * p.y;
        a2 += k;
        cs += (p + q) * k;
    }
    if (n < 3) return vec3(0.0);
    return vec3(0.5 * abs(a2), cs * (sign(a2) / 6.0));
}

vec3 barycentric_weights(vec2 p, vec2 a, vec2 b, vec2 c) {
    vec2 u = b - a, v = c - a, w = p - a;
    float d = u.x * v.y - u.y * v.x;
    if (abs(d) <= 1e-20) return vec3(1.0 / 3.0);
    float s = (w.x * v.y - w.y * v.x) / d, t = (u.x * w.y - u.y * w.x) / d;
    return vec3(1.0 - s - t, s, t);
}
