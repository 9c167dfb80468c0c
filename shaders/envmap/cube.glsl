// Greene 1986 cube map, OpenGL face selection (spec table "Selection of cube map images"):
//   the largest |component| of d picks the face (+X, -X, +Y, -Y, +Z, -Z = 0..5), then
//   s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2 with (sc, tc) from PHYSICS.md section 9.
// Ties on edges and corners go to Z before Y before X, as Mesa's samplers break them.
// The hardware lookup is texture(samplerCube, d); these functions spell it out for teaching
// and for the float64 twins (glfx.envmap.cube_face_uv, cube_dir).

// (face, s, t) of direction d (need not be unit length; the zero vector gives face 4, (0.5, 0.5)).
vec3 cube_face_uv(vec3 d) {
    vec3 a = abs(d);
    float face, sc, tc, ma;
    if (a.z >= a.x && a.z >= a.y) {
        face = d.z >= 0.0 ? 4.0 : 5.0;
        sc = d.z >= 0.0 ? d.x : -d.x;
        tc = -d.y;
        ma = a.z;
    } else if (a.y >= a.x) {
        face = d.y >= 0.0 ? 2.0 : 3.0;
        sc = d.x;
        tc = d.y >= 0.0 ? d.z : -d.z;
        ma = a.y;
    } else {
        face = d.x >= 0.0 ? 0.0 : 1.0;
        sc = d.x >= 0.0 ? -d.z : d.z;
        tc = -d.y;
        ma = a.x;
    }
    ma = max(ma, 1e-30);
    return vec3(face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0));
}

// Inverse: the unit direction through (s, t) of face `face` (GL order).
vec3 cube_dir(int face, vec2 st) {
    vec2 c = 2.0 * st - 1.0;
    vec3 d;
    if (face == 0)      d = vec3(1.0, -c.y, -c.x);
    else if (face == 1) d = vec3(-1.0, -c.y, c.x);
    else if (face == 2) d = vec3(c.x, 1.0, c.y);
    else if (face == 3) d = vec3(c.x, -1.0, -c.y);
    else if (face == 4) d = vec3(c.x, -c.y, 1.0);
    else                d = vec3(-c.x, -c.y, -1.0);
    return normalize(d);
}
