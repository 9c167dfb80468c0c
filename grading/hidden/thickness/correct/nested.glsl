// The cases in another order.
float two_pass_thickness(float t_front, float t_back, float start_inside) {
    float d = 0.0;
    if (t_front > 0.0 && t_back > 0.0) {
        d = t_back - t_front;
    } else if (t_back > 0.0 && start_inside > 0.5) {
        d = t_back;
    }
    return d < 0.0 ? 0.0 : d;
}
