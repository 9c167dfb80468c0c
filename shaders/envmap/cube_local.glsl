// Parallax-corrected ("local") cube map lookups (Bjorke 2004, GPU Gems ch. 19; Lagarde & Zanuttini
// 2012): a cube map rendered from `centre` shows what lies around that point, so a ray leaving P
// along d sees a nearby box where the ray meets it, and the cube holds that point in the direction
// hit - centre, not d. Used for dynamic cube maps, against the opaque solid boxes drawn into them
// (a table, a pool floor); a ray that meets none reads d (the environment, far away).
//   float cube_local_hit(P, d, r0, r1, r2, lo, hi)   ray parameter of the nearest hit in front of P
//           with the box [lo, hi] in its own frame (r0..r2: the rows of world -> box, xyz and the
//           translation in w), the exit where P is inside, -1 where the ray misses it
//   vec3 cube_local_direction(P, d, centre, t)        the lookup direction: P + t d - centre, or d
//           for t <= 0 (no hit)
// Twins: glfx.envmap.cube_local_hit, glfx.envmap.cube_local_direction.
float cube_local_hit(vec3 P, vec3 d, vec4 r0, vec4 r1, vec4 r2, vec3 lo, vec3 hi) {
    vec3 o = vec3(dot(r0.xyz, P) + r0.w, dot(r1.xyz, P) + r1.w, dot(r2.xyz, P) + r2.w);
    vec3 v = vec3(dot(r0.xyz, d), dot(r1.xyz, d), dot(r2.xyz, d));
    // a component of 0 (a ray parallel to a slab) as 1e-20 of the same sign: t = +-1e20 * gap
    vec3 safe = mix(v, mix(vec3(-1e-20), vec3(1e-20), greaterThanEqual(v, vec3(0.0))), lessThan(abs(v), vec3(1e-20)));
    vec3 ta = (lo - o) / safe, tb = (hi - o) / safe;
    vec3 tn = min(ta, tb), tf = max(ta, tb);
    float t0 = max(max(tn.x, tn.y), tn.z), t1 = min(min(tf.x, tf.y), tf.z);
    if (t0 > t1 || t1 <= 0.0) return -1.0;
    return t0 > 0.0 ? t0 : t1;
}

vec3 cube_local_direction(vec3 P, vec3 d, vec3 centre, float t) {
    return t > 0.0 ? P + t * d - centre : d;
}
