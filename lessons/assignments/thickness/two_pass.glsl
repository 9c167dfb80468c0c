// Assignment "thickness": the two-pass thickness of a convex object (slide "Transmittance:
// calculating d, for convex objects"). Write the function below. glfx composes this file into
// its chunk thickness/two_pass.glsl: the back-face pass calls it per pixel, and Beer-Lambert
// absorbs along the thickness it returns.
//
// Pass 1 draws the front faces and stores t_front, the distance from the eye to the nearest
// front face along the pixel's view ray; pass 2 draws the back faces and gives t_back, the
// distance to the farthest back face. Distances are linear world units along the ray (not the
// raw depth buffer). A pass that drew nothing at this pixel leaves t = 0.
//
//   t_front       distance to the front face, or 0 where there is none
//   t_back        distance to the back face, or 0 where there is none
//   start_inside  1.0 when the camera is inside the object, else 0.0
//
// Return the length of the view ray inside the object, never negative:
//  - both faces present: the segment between them;
//  - no back face: the ray never crossed the object;
//  - no front face: with the camera inside, the segment starts at the eye; otherwise the ray
//    never entered;
//  - front and back silhouettes rasterise slightly differently, so a tiny negative
//    difference is possible: clamp it.
//
// Check your work with:   glfx check .

float two_pass_thickness(float t_front, float t_back, float start_inside) {
    // TODO: your code here
    return 0.0;
}
