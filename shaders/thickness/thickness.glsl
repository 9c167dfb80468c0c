// Distance the view ray travels inside the object at this fragment (PHYSICS.md section 5).
// The planner defines at most one THICKNESS_* mode; each comes with its own pass(es) that fill
// u_thickness (its R channel: linear world units along the view ray) before the surface pass;
// glfx/passes/thickness.py.
//   float view_thickness()   at gl_FragCoord (fragment shaders only)
#if defined(THICKNESS_TWO_PASS) || defined(THICKNESS_PEEL) || defined(THICKNESS_ADDITIVE) || defined(THICKNESS_KBUFFER)
uniform sampler2D u_thickness;
float view_thickness() {
    return max(texelFetch(u_thickness, ivec2(gl_FragCoord.xy), 0).r, 0.0);
}
#else
float view_thickness() { return 0.0; }
#endif
