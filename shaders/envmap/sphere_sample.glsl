// Sphere-map texture lookup. The image is stored like a photograph of a mirrored ball: row 0 is
// the top (+Y of view space), so t is flipped against GL's bottom-up texture rows.
// Neighbouring pixels whose directions straddle r = (0, 0, -1) land on opposite sides of the
// rim: their st derivative is about 1 and would select the coarsest mip level (a grey ring).
// Such a jump is not a footprint, so it is dropped (fragment shaders only: uses dFdx).
#include "envmap/sphere.glsl"

vec3 sphere_sample(sampler2D tex, vec3 r_view) {
    vec2 st = sphere_uv(r_view);
    vec2 dx = dFdx(st), dy = dFdy(st);
    bool across_rim_x = dot(dx, dx) > 0.0625, across_rim_y = dot(dy, dy) > 0.0625;
    if (across_rim_x) dx = vec2(0.0);
    if (across_rim_y) dy = vec2(0.0);
    return textureGrad(tex, vec2(st.x, 1.0 - st.y), vec2(dx.x, -dx.y), vec2(dy.x, -dy.y)).rgb;
}

vec3 sphere_sample_lod(sampler2D tex, vec3 r_view, float lod) {
    vec2 st = sphere_uv(r_view);
    return textureLod(tex, vec2(st.x, 1.0 - st.y), lod).rgb;
}
