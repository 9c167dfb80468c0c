#version 430 core
// Copy a rendered 2D face into layer u_face of a cube map (moderngl cannot attach cube faces
// to a framebuffer, so faces are drawn into a 2D target and copied here, on the GPU).
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform readonly image2D u_src;
layout(rgba32f, binding = 1) uniform writeonly imageCube u_dst;
uniform int u_face;
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(u_src)))) return;
    imageStore(u_dst, ivec3(p, u_face), imageLoad(u_src, p));
}
