// Green 2004's depth-map thickness (GPU Gems 1 ch. 16; PHYSICS.md section 8): an orthographic light
// space for a directional light, (u, v) = 0.5 + 0.5 (dot(P - o, right), dot(P - o, up)) / extent and
// depth = dot(P - o, direction), the LINEAR distance from the light's plane through o; the path inside
// the object is s = max(0, depth - d_in), d_in the stored distance to the first surface the light
// meets (clamped: the map's bias can make it negative on the lit side).

vec3 light_space(vec3 P, vec3 origin, vec3 right, vec3 up, vec3 direction, float extent) {
    vec3 d = P - origin;
    return vec3(0.5 + 0.5 * dot(d, right) / extent, 0.5 + 0.5 * dot(d, up) / extent, dot(d, direction));
}

float depth_map_path(float depth, float d_in) {
    return max(depth - d_in, 0.0);
}
