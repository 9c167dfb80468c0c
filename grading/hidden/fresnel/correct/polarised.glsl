// The s and p reflectances one by one, cos(theta_t) from sin(theta_t).
float fresnel_exact(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) {
        return 0.0;
    }
    float ci = clamp(cos_i, 0.0, 1.0);
    float st = n1 / n2 * sqrt(max(0.0, 1.0 - ci * ci));
    if (st >= 1.0) {
        return 1.0;
    }
    float ct = sqrt(1.0 - st * st);
    float rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
    float rp = (n1 * ct - n2 * ci) / (n1 * ct + n2 * ci);
    float Rs = rs * rs;
    float Rp = rp * rp;
    return min((Rs + Rp) / 2.0, 1.0);
}

float fresnel_schlick(float cos_i, float n1, float n2) {
    if (n1 == n2 || abs(n1 - n2) < 1e-6) {
        return 0.0;
    }
    float r = (n1 - n2) / (n1 + n2);
    float r0 = r * r;
    float c = min(max(cos_i, 0.0), 1.0);
    if (n2 < n1) {
        float st = n1 / n2 * sqrt(1.0 - c * c);
        if (st >= 1.0) {
            return 1.0;
        }
        c = sqrt(1.0 - st * st);
    }
    float x = 1.0 - c;
    return r0 + (1.0 - r0) * x * x * x * x * x;
}
