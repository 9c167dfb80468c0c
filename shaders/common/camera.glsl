// The camera of CONVENTIONS.md: pixel centre (i, j) looks along
// normalize(x*right + y*up + forward), x = (2(j+0.5)/W - 1)(W/H)tan(fov/2), y = (1 - 2(i+0.5)/H)tan(fov/2).
uniform mat4 u_view;
uniform mat4 u_proj;
uniform vec3 u_eye;
uniform vec3 u_cam_right;
uniform vec3 u_cam_up;
uniform vec3 u_cam_forward;
uniform float u_tan_half_fov;
uniform float u_aspect;
uniform vec2 u_resolution;
uniform float u_near;
uniform float u_far;
uniform vec2 u_pixel_offset;   // samples=N: this sample's sub-pixel shift (pixels, x right, y up); 0 otherwise

// World-space unit ray through a window position (gl_FragCoord.xy: pixel centres at +0.5,
// y up from the bottom row, so row i from the top has gl_FragCoord.y = H - i - 0.5).
vec3 camera_ray(vec2 frag_coord) {
    vec2 ndc = 2.0 * (frag_coord - u_pixel_offset) / u_resolution - 1.0;
    vec3 d = ndc.x * u_aspect * u_tan_half_fov * u_cam_right
           + ndc.y * u_tan_half_fov * u_cam_up + u_cam_forward;
    return normalize(d);
}
