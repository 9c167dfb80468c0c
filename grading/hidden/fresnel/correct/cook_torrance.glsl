// Cook and Torrance's form of the exact reflectance: g = sqrt((n2/n1)^2 - 1 + c^2).
float fresnel_exact(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) {
        return 0.0;
    }
    float c = clamp(cos_i, 0.0, 1.0);
    float eta = n2 / n1;
    float g2 = eta * eta - 1.0 + c * c;
    if (g2 <= 0.0) {
        return 1.0;
    }
    float g = sqrt(g2);
    float a = (g - c) / (g + c);
    float b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return clamp(0.5 * a * a * (1.0 + b * b), 0.0, 1.0);
}

float fresnel_schlick(float cos_i, float n1, float n2) {
    float r0 = (n1 - n2) * (n1 - n2) / ((n1 + n2) * (n1 + n2));
    if (r0 < 1e-14 && abs(n1 - n2) < 1e-6) {
        return 0.0;
    }
    float c = clamp(cos_i, 0.0, 1.0);
    if (n1 > n2) {
        float k = 1.0 - (n1 * n1) / (n2 * n2) * (1.0 - c * c);
        if (k <= 0.0) {
            return 1.0;
        }
        c = sqrt(k);
    }
    float m = 1.0 - c;
    return r0 + (1.0 - r0) * m * m * m * m * m;
}
