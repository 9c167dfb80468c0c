// Analytic HDR environments, evaluated exactly per direction (twins in glfx/envmap.py).
// They need no download and serve as the exact reference of the environment-map ladder.
//   studio: sky gradient, a sun (50x the sky), a checkered ground, four coloured HDR panels
//           (painted over the sky, so they stay saturated after tone mapping, legible through glass).
//   sky:    sky gradient, sun and plain ground.   white: radiance 1 everywhere (the furnace).
#include "common/constants.glsl"

const vec3 SUN_DIR = vec3(0.4558423, 0.5698029, -0.6837635);   // normalize(0.4, 0.5, -0.6)
const float SUN_COS_IN = 0.9990482;                              // cos 2.5 deg
const float SUN_COS_OUT = 0.9981348;                             // cos 3.5 deg

vec3 env_white(vec3 d) {
    return vec3(1.0);
}

vec3 env_sky(vec3 d) {
    float y = clamp(d.y, -1.0, 1.0);
    vec3 horizon = vec3(0.85, 0.80, 0.72);
    vec3 zenith = vec3(0.18, 0.36, 0.85);
    vec3 sky = mix(horizon, zenith, smoothstep(0.0, 0.6, y));
    vec3 ground = vec3(0.30, 0.26, 0.22);
    vec3 c = mix(ground, sky, smoothstep(-0.03, 0.03, y));
    float cs = dot(d, SUN_DIR);
    c += vec3(50.0, 46.0, 38.0) * smoothstep(SUN_COS_OUT, SUN_COS_IN, cs);
    c += vec3(1.5, 1.3, 1.0) * pow(max(cs, 0.0), 64.0);
    return c;
}

// smoothstep with reversed edges (e0 >= e1) is undefined in GLSL: a falling edge is 1 - smoothstep(e1, e0, x).
float env_panel(float az, float el, float az0, float el0, float hw, float hh) {
    float da = abs(mod(az - az0 + PI, TWO_PI) - PI);
    return (1.0 - smoothstep(hw - 0.04, hw, da)) * (1.0 - smoothstep(hh - 0.04, hh, abs(el - el0)));
}

vec3 env_studio(vec3 d) {
    vec3 c = env_sky(d);
    float y = clamp(d.y, -1.0, 1.0);
    if (y < 0.0) {                                   // checkered ground, faded toward the horizon
        vec2 p = d.xz / max(-y, 1e-3);
        float k = smoothstep(-0.15, 0.15, sin(PI * p.x) * sin(PI * p.y));
        float fade = exp(-0.12 * length(p)) * (1.0 - smoothstep(-0.03, 0.0, y));
        c *= mix(1.0, mix(0.35, 1.6, k), fade);
    }
    float r = length(d.xz);
    float az = r > 0.0 ? atan(d.x, -d.z) : 0.0;      // atan(0, 0) is undefined: straight up or down
    float el = atan(y, r);                           // not asin(y): Mesa's asin is good to ~2e-4 only
    c = mix(c, vec3(0.10, 1.60, 0.15), env_panel(az, el, 0.0, 0.20, 0.14, 0.10));    // green, -Z
    c = mix(c, vec3(2.00, 0.12, 0.08), env_panel(az, el, -0.55, 0.10, 0.20, 0.22));  // red, toward -X
    c = mix(c, vec3(0.10, 0.25, 2.00), env_panel(az, el, 0.55, 0.10, 0.20, 0.22));   // blue, toward +X
    c = mix(c, vec3(1.80, 1.40, 0.10), env_panel(az, el, PI, 0.15, 0.45, 0.25));     // yellow, +Z
    return c;
}
