// Assignment "caustics": where the sunlight refracted by the water lands on the pool floor
// (slides "Caustics", "Water Caustics"; the forward caustic mesh). Write the function below.
// glfx composes this file into its chunk caustics/refract_to_floor.glsl, and the caustic mesh
// (glfx.caustics.WaterCaustics, method = "mesh") lands every grid vertex with your code.
//
//   S          a point on the water surface (world units)
//   N          the unit surface normal at S, pointing UP out of the water (N.y > 0)
//   light_dir  the unit direction the sunlight TRAVELS (downward, light_dir.y < 0)
//   eta        n_air / n_water = 1/1.333 (GLSL refract's eta: incident side over far side)
//   floor_y    height of the floor plane, below S
//
// Refract the light into the water, T = refract(light_dir, N, eta), and follow it to the floor:
//   x1 = S + T (floor_y - S.y) / T.y.
// Return x1 with its y set exactly to floor_y. A facet facing away from the light
// (dot(light_dir, N) >= 0), or a T that does not go down (T.y > -1e-6), never reaches the floor:
// return the point straight below S, vec3(S.x, floor_y, S.z), so no NaN or inf leaves the function.
//
// Check your work with:   glfx check .

vec3 refract_to_floor(vec3 S, vec3 N, vec3 light_dir, float eta, float floor_y) {
    // TODO: your code here
    return vec3(0.0);
}
