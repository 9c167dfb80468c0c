// The path light diffuses through to reach P in a thin part (sss_path="shorter", sss/depth_map_lighting.glsl):
// the shorter of the chord toward the light (where it entered P's body) and the body's thickness along the
// inward normal. Light that entered along a long chord - a ring lit nearly along its tube - has a shorter way
// across the part, its thickness; near the light's terminator the chord is the shorter. Both clamped at 0.
// (Diffusion crosses a slab by its thickness: Ishimaru 1978, ch. 9; the chord is Green 2004's depth-map path.)

float thin_part_path(float chord, float thickness) {
    return max(min(chord, thickness), 0.0);
}
