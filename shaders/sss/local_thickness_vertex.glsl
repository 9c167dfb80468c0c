// Frostbite's local thickness (Barre-Brisebois & Bouchard 2011), precomputed per vertex in object space
// (programs/local_thickness.comp) and passed on in world units, scaled by how much the model matrix
// stretches the normal's direction (exact for uniform scale).
in float in_local_thickness;
out float v_local_thickness;

void local_thickness_vertex(vec3 n_object) {
    vec3 n = n_object / max(length(n_object), 1e-20);
    v_local_thickness = in_local_thickness * length(mat3(u_model) * n);
}
