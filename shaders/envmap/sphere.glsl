// Miller & Hoffman 1984 sphere map (OpenGL GL_SPHERE_MAP), r in view space, viewer on +Z:
//   m = 2 sqrt(r.x^2 + r.y^2 + (r.z + 1)^2),  s = r.x/m + 1/2,  t = r.y/m + 1/2.
// Singular at r = (0, 0, -1), straight away from the viewer: that one direction is the whole
// rim circle. Near it (m < 1e-6) any rim point will do; (1, 1/2) is used, never the centre
// (which the bare formula with m clamped would give, and which looks back at the viewer).

vec2 sphere_uv(vec3 r) {
    float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
    bool rim_singularity = m < 1e-6;
    return rim_singularity ? vec2(1.0, 0.5) : r.xy / m + 0.5;
}

// Inverse: the ball's normal at (s, t) is n = (2s - 1, 2t - 1, sqrt(1 - x^2 - y^2)); the viewer
// looks along -Z, so r = reflect((0, 0, -1), n). Outside the disc, the rim direction (0, 0, -1).
vec3 sphere_dir(vec2 st) {
    vec2 xy = 2.0 * st - 1.0;
    float rr = dot(xy, xy);
    bool outside_disc = rr >= 1.0;
    vec3 n = outside_disc ? vec3(xy / sqrt(rr), 0.0) : vec3(xy, sqrt(max(0.0, 1.0 - rr)));
    return reflect(vec3(0.0, 0.0, -1.0), n);
}
