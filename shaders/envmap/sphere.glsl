// Miller & Hoffman 1984 sphere map (OpenGL GL_SPHERE_MAP), r in view space, viewer on +Z:
//   m = 2 sqrt(r.x^2 + r.y^2 + (r.z + 1)^2),  s = r.x/m + 1/2,  t = r.y/m + 1/2.
// Singular at r = (0, 0, -1), straight away from the viewer: the whole rim circle. Guarded.

vec2 sphere_uv(vec3 r) {
    float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
    m = max(m, 1e-6);
    return r.xy / m + 0.5;
}

// Inverse: the ball's normal at (s, t) is n = (2s - 1, 2t - 1, sqrt(1 - x^2 - y^2)); the viewer
// looks along -Z, so r = reflect((0, 0, -1), n). Outside the disc, the rim direction.
vec3 sphere_dir(vec2 st) {
    vec2 xy = 2.0 * st - 1.0;
    float rr = dot(xy, xy);
    if (rr >= 1.0) xy /= sqrt(rr);
    vec3 n = vec3(xy, sqrt(max(0.0, 1.0 - dot(xy, xy))));
    return reflect(vec3(0.0, 0.0, -1.0), n);
}
