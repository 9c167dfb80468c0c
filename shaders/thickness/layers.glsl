// Thickness from sorted crossings (Everitt 2001 depth peeling; Bavoil et al. 2007 k-buffer):
//   d = sum_j (t_2j - t_2j-1)   (PHYSICS.md statement 8: non-convex objects need all layers),
// walked with a winding count so that overlapping shells and a camera inside also work.
// crossing: -t for a front face (entering), +t for a back face (leaving), 0 for an empty layer.
// state = (d, count, t of the last crossing), from (0, 1, 0) with the camera inside, else 0.
// A back face met while outside is dropped; an entering crossing never followed by a leaving
// one adds nothing: unpaired layers (open mesh, too few layers) are dropped.
vec3 thickness_crossing(vec3 state, float crossing) {
    if (crossing == 0.0) return state;
    float t = abs(crossing);
    bool inside = state.y > 0.5;
    float d = state.x + (inside ? max(t - state.z, 0.0) : 0.0);
    float count = crossing < 0.0 ? state.y + 1.0 : max(state.y - 1.0, 0.0);
    return vec3(d, count, t);
}
