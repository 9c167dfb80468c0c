// Lat-long lookup with the u seam handled: at u = 0/1 the implicit derivative of u jumps by ~1
// and would select the coarsest mip level (a visible line). Take, per axis, the smaller of the
// derivatives of u and of fract(u + 0.5), which is continuous across the seam.
// Near the poles a row of texels spans a tiny angle, so du/dx is huge and an isotropic LOD from
// it would blur away the latitude (seen: 30 degree errors looking straight down). The u
// derivative is scaled by sin(theta), the angular footprint along the parallel.
// Sampler: REPEAT in u, CLAMP_TO_EDGE in v, trilinear, no anisotropy (llvmpipe's is broken).
#include "envmap/latlong.glsl"

vec3 latlong_sample(sampler2D tex, vec3 d) {
    vec2 uv = latlong_uv(d);
    vec2 dx = dFdx(uv), dy = dFdy(uv);
    float u2 = fract(uv.x + 0.5);
    float dx2 = dFdx(u2), dy2 = dFdy(u2);
    if (abs(dx2) < abs(dx.x)) dx.x = dx2;
    if (abs(dy2) < abs(dy.x)) dy.x = dy2;
    float s = sin(PI * uv.y);
    dx.x *= s;
    dy.x *= s;
    return textureGrad(tex, uv, dx, dy).rgb;
}

vec3 latlong_sample_lod(sampler2D tex, vec3 d, float lod) {
    return textureLod(tex, latlong_uv(d), lod).rgb;
}
