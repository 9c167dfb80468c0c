// The lesson's corrected sin/tan form, angles from acos and asin; Schlick with pow().
float fresnel_exact(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) {
        return 0.0;
    }
    float c = clamp(cos_i, 0.0, 1.0);
    float theta = acos(c);
    float s = n1 / n2 * sin(theta);
    if (s >= 1.0) {
        return 1.0;
    }
    if (theta < 1e-3) {
        float r = (n1 - n2) / (n1 + n2);
        return r * r;
    }
    float phi = asin(s);
    float a = sin(theta - phi) / sin(theta + phi);
    float b = tan(theta - phi) / tan(theta + phi);
    return clamp(0.5 * (a * a + b * b), 0.0, 1.0);
}

float fresnel_schlick(float cos_i, float n1, float n2) {
    if (abs(n1 - n2) < 1e-6) {
        return 0.0;
    }
    float r0 = pow((n1 - n2) / (n1 + n2), 2.0);
    float c = clamp(cos_i, 0.0, 1.0);
    if (n1 > n2) {
        float s = n1 / n2 * sqrt(max(1.0 - c * c, 0.0));
        if (s >= 1.0) {
            return 1.0;
        }
        c = sqrt(1.0 - s * s);
    }
    return r0 + (1.0 - r0) * pow(max(1.0 - c, 0.0), 5.0);
}
