// The image-space march's geometry (Umenhoffer, Patow & Szirmay-Kalos 2007, GPU Gems 3 ch. 17):
// where a point projects, how far a ray may step, and where it leaves the glass's bounding sphere.
//   window(v) = (0.5 (x / (z a tan) + 1) W, 0.5 (y / (z tan) + 1) H), v = X - eye, z = v . forward
//   step = min(pixels r alpha / |D_perp|, max(gap, r alpha / 2) / |D . v^|), alpha = 2 tan / H
// so a step moves at most `pixels` pixels on screen and at most the gap to the next layer in depth.

// Window position (pixels, y up) of the point eye + v; (-1, -1) when it is not in front of the eye.
vec2 layered_window(vec3 v, vec3 right, vec3 up, vec3 forward, float tan_half_fov, float aspect, vec2 resolution) {
    float z = dot(v, forward);
    if (z <= 1e-6 * length(v)) return vec2(-1.0);
    vec2 ndc = vec2(dot(v, right) / (aspect * tan_half_fov), dot(v, up) / tan_half_fov) / z;
    return (0.5 * ndc + 0.5) * resolution;
}

// Step length along unit D from eye + v: `pixels` on screen at most, and in eye distance at most
// the gap to the next layer (but never less than half a pixel's world size, so the march advances).
float layered_step(vec3 v, vec3 D, float pixel_angle, float pixels, float gap) {
    float r = length(v);
    float along = dot(D, v) / max(r, 1e-30);
    float perp = sqrt(max(1.0 - along * along, 0.0));
    float size = r * pixel_angle;
    float screen = pixels * size / max(perp, 1e-6);
    float depth = max(gap, 0.5 * size) / max(abs(along), 1e-6);
    return min(screen, depth);
}

// Distance along unit d from o to where it leaves the sphere (centre xyz, radius w); 0 when the
// ray does not meet it ahead.
float layered_sphere_exit(vec3 o, vec3 d, vec4 sphere) {
    vec3 m = o - sphere.xyz;
    float b = dot(m, d);
    float c = dot(m, m) - sphere.w * sphere.w;
    float disc = b * b - c;
    if (disc <= 0.0) return 0.0;
    return max(-b + sqrt(disc), 0.0);
}
