// Wyman 2005's per-vertex d_N: the distance from the vertex to the far side of the mesh along -N,
// precomputed by ray casting in object space (glfx/passes/multiple_refraction.py) and scaled here to world
// units by how much the model matrix stretches the normal's direction.
in float in_normal_distance;
out float v_normal_distance;

void wyman_vertex(vec3 n_object) {
    v_normal_distance = in_normal_distance * length(mat3(u_model) * n_object);
}
