// Oliveira & Brauwers 2007, "Real-time refraction through deformable objects" (I3D): march the
// refracted ray T1 against the back faces' heightfield (linear steps, then bisection: the step
// count MARCH_STEPS is the quality knob) and refract again at the exit normal N2:
//   T2 = refract(T1, -N2, n_inside / n_outside);  L = (1 - R2) env(T2) + R2 env(reflect(T1, -N2)).
// The internally reflected share R2 (all of it under TIR) is not followed: it leaves along its
// reflection. Absorption uses the marched path |P2 - P1|. No precomputation: meshes may deform.

RefractionExit oliveira_brauwers_exit(vec3 P, vec3 t) {
    if (!gl_FrontFacing) return exit_none(P, t);
    HeightfieldHit h = heightfield_march(P, t, 0.0);
    if (!h.found) return exit_lost(t, max(heightfield_view_thickness(P), 0.0));
    return exit_found(t, h.normal, h.s);
}

vec3 refracted_radiance(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    return image_space_radiance(P, oliveira_brauwers_exit(P, t), eta, path_length);
}

vec3 refraction_exit(vec3 P, vec3 I, vec3 N, vec3 t, float eta, out float path_length) {
    return image_space_exit(oliveira_brauwers_exit(P, t), eta, path_length);
}
