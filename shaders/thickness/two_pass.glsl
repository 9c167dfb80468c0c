// Two-pass thickness (slide "Transmittance"; PHYSICS.md statement 8, corrected):
//   d = |P_b - P_f| = t_b - t_f, t the linear distance from the eye along the pixel's view ray
//   (a float target, never the raw depth buffer). Right only for convex objects.
// t = 0 means the pass drew nothing there. A missing back face gives d = 0; a missing front
// face gives t_b (the segment starts at the eye) when the camera is inside the object
// (start_inside = 1), else 0. A small negative difference from precision is clamped to 0.
float two_pass_thickness(float t_front, float t_back, float start_inside) {
    if (t_back <= 0.0) return 0.0;
    if (t_front <= 0.0) return start_inside > 0.5 ? t_back : 0.0;
    return max(t_back - t_front, 0.0);
}
