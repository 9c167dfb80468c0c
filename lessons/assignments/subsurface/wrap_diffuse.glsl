// Assignment "subsurface": wrap lighting (Green 2004, GPU Gems 1 ch. 16; slide "Approximated Sub
// Surface Scattering in GLSL"). Write the two functions below. glfx composes this file into its
// chunk optics/wrap_diffuse.glsl, and the lessons' translucent objects (sss = "wrap") are lit
// with your wrap_diffuse().
//
//   n_dot_l  dot(N, L), N the outward unit normal, L the unit vector toward the light; in [-1, 1]
//   w        the wrap amount in [0, 1]; w = 0 must give Lambert's max(N.L, 0)
//
// Check your work with:   glfx check .

// Green's wrap: D = max(0, (N.L + w) / (1 + w)). Light reaches past the terminator, down to
// N.L = -w, as light scattered below the surface does; a surface facing the light gets 1.
float wrap_diffuse(float n_dot_l, float w) {
    // TODO: your code here
    return 0.0;
}

// Hill 2011's energy-conserving form: Green's D integrates to pi (1 + w) over the sphere of
// directions, Lambert's cosine to pi, so divide D once more by (1 + w).
float wrap_diffuse_normalised(float n_dot_l, float w) {
    // TODO: your code here
    return 0.0;
}
