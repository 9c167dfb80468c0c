// Normalise first, acos for v, and sin(theta) from sqrt(1 - cos^2).
#include "common/constants.glsl"

vec2 latlong_uv(vec3 d) {
    vec3 n = normalize(d);
    float u = 0.5;
    if (abs(n.x) + abs(n.z) > 0.0) {
        u = 0.5 + atan(n.x, -n.z) * INV_TWO_PI;
    }
    return vec2(u, acos(clamp(n.y, -1.0, 1.0)) * INV_PI);
}

vec3 latlong_dir(vec2 uv) {
    float phi = TWO_PI * uv.x - PI;
    float ct = cos(PI * uv.y);
    float st = sqrt(max(1.0 - ct * ct, 0.0));
    return vec3(st * sin(phi), ct, -st * cos(phi));
}
