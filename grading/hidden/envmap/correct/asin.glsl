// Latitude from asin: v = 1/2 - asin(d.y) / pi; u shifted by a whole turn (u is compared modulo 1).
const float PI_ = 3.14159265358979;

vec2 latlong_uv(vec3 d) {
    float r = length(d.xz);
    float u = r > 0.0 ? 1.0 + atan(-d.x, d.z) / (2.0 * PI_) : 0.5;
    float v = 0.5 - asin(clamp(d.y, -1.0, 1.0)) / PI_;
    return vec2(u, v);
}

vec3 latlong_dir(vec2 uv) {
    float phi = 6.283185307 * uv.x - 3.14159265;
    float lat = 1.570796327 - 3.14159265 * uv.y;
    float c = cos(lat);
    return vec3(c * sin(phi), sin(lat), -c * cos(phi));
}
