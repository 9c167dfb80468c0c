// Blinn & Newell 1976, latitude-longitude environment map (CONVENTIONS.md):
//   u = 0.5 + atan(d.x, -d.z) / (2 pi),   v = atan(length(d.xz), d.y) / pi   (v = 0 straight up)
// atan(length, y) keeps precision at the poles where acos(d.y) does not.
#include "common/constants.glsl"

vec2 latlong_uv(vec3 d) {
    float r = length(d.xz);
    bool pole = r < 1e-12;                       // atan(0, 0) is undefined: any u will do
    float u = pole ? 0.5 : 0.5 + atan(d.x, -d.z) * INV_TWO_PI;
    float v = atan(r, d.y) * INV_PI;
    return vec2(u, v);
}

// Inverse: phi = 2 pi (u - 0.5), theta = pi v, d = (sin t sin p, cos t, -sin t cos p).
vec3 latlong_dir(vec2 uv) {
    float phi = TWO_PI * (uv.x - 0.5);
    float theta = PI * uv.y;
    return vec3(sin(theta) * sin(phi), cos(theta), -sin(theta) * cos(phi));
}
