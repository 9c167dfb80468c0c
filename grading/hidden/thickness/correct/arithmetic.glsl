// Selects instead of early returns.
float two_pass_thickness(float t_front, float t_back, float start_inside) {
    float inside = step(0.5, start_inside);
    float both = max(t_back - t_front, 0.0);
    float no_front = inside * t_back;
    float d = t_front > 0.0 ? both : no_front;
    return t_back > 0.0 ? d : 0.0;
}
