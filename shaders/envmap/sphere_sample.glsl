// Sphere-map texture lookup. The image is stored like a photograph of a mirrored ball: row 0 is
// the top (+Y of view space), so t is flipped against GL's bottom-up texture rows.
#include "envmap/sphere.glsl"

vec3 sphere_sample(sampler2D tex, vec3 r_view) {
    vec2 st = sphere_uv(r_view);
    return texture(tex, vec2(st.x, 1.0 - st.y)).rgb;
}

vec3 sphere_sample_lod(sampler2D tex, vec3 r_view, float lod) {
    vec2 st = sphere_uv(r_view);
    return textureLod(tex, vec2(st.x, 1.0 - st.y), lod).rgb;
}
