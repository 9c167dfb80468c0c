// Assignment "refract": the refraction direction of [Bec97], as on the slide "Refraction", but
// corrected. Write the function below. glfx composes this file into its chunk
// optics/refract_bec97.glsl, and the lessons' glass refracts with your code.
//
//   L  unit vector from the surface point AWAY from the surface (toward the viewer): L = -I
//   N  unit surface normal on L's side (dot(L, N) >= 0)
//   n  relative index n1 / n2: incident side over far side (GLSL refract's eta; air to glass
//      is 1.0 / 1.5). Careful: the slide's "IOR" is the reciprocal, n2 / n1.
//
// The slide gives  t = (w - k) N - n L  with  w = n (L . N)  and  k = n sqrt(1 + (w - n)(w + n)).
// One factor in k is an erratum: find it (the result must be a unit vector, and equal GLSL's
// refract(-L, N, n)). When the square root's argument is negative there is no refracted ray
// (total internal reflection): return vec3(0.0), as refract() does.
//
// Check your work with:   glfx check .

vec3 refract_bec97(vec3 L, vec3 N, float n) {
    // TODO: your code here
    return vec3(0.0);
}
