// Base-2 exponentials and logarithms.
vec3 absorption_sigma(vec3 color, float depth) {
    vec3 c = max(min(color, vec3(1.0)), vec3(1e-4));
    return -log2(c) * 0.6931471805599453 / depth;
}

vec3 beer_lambert(vec3 sigma, float d) {
    float dd = d > 0.0 ? d : 0.0;
    vec3 x = min(sigma * dd, vec3(80.0));
    return exp2(-x * 1.4426950408889634);
}
