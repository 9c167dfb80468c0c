"""glfx performance figures (issue 2, "Performance"), measured in one run on this machine.

    python benchmarks/perf.py [--frames N] [--out benchmarks/perf.md]

1. context creation: a fresh process creates a headless EGL context (median of 3 processes);
2. ``import glfx`` (lazy) and ``import glfx`` + first use of the public names, in fresh processes;
3. ``glfx.render`` against a hand-written moderngl program doing the same single-interface
   shading (background + a glass sphere: reflect, refract, exact Fresnel, two lat-long lookups
   with the same seam-safe gradients) at 512x512, both reading back an (H, W, 3) float32 image;
   the ratio is the framework's overhead (goal: at most 1.25);
4. frame time of ``glfx.render`` from 128^2 to 1024^2;
5. peak resident memory (ru_maxrss) of ``glfx tour`` and of one 1024^2 render, each in its own process.

Prints a markdown table and writes it to ``--out``.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

VERT = """#version 430 core
in vec3 in_position; in vec3 in_normal;
uniform mat4 u_mvp; out vec3 v_world; out vec3 v_normal;
void main() { v_world = in_position; v_normal = in_normal; gl_Position = u_mvp * vec4(in_position, 1.0); }
"""
LOOKUP = """
uniform sampler2D u_env;
const float PI = 3.14159265358979;
vec3 env(vec3 d) {
    float r = length(d.xz);
    vec2 uv = vec2(r < 1e-12 ? 0.5 : 0.5 + atan(d.x, -d.z) / (2.0 * PI), atan(r, d.y) / PI);
    vec2 dx = dFdx(uv), dy = dFdy(uv);
    float u2 = fract(uv.x + 0.5), dx2 = dFdx(u2), dy2 = dFdy(u2);
    if (abs(dx2) < abs(dx.x)) dx.x = dx2;
    if (abs(dy2) < abs(dy.x)) dy.x = dy2;
    float s = sin(PI * uv.y);
    return textureGrad(u_env, uv, dx * vec2(s, 1.0), dy * vec2(s, 1.0)).rgb;
}
"""
GLASS = """#version 430 core
in vec3 v_world; in vec3 v_normal; out vec4 frag;
uniform vec3 u_eye; uniform float u_ior;
""" + LOOKUP + """
float fresnel(float ci, float n1, float n2) {
    float eta = n1 / n2, k = 1.0 - eta * eta * (1.0 - ci * ci);
    if (k <= 0.0) return 1.0;
    float ct = sqrt(k);
    float rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct), rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    return 0.5 * (rs * rs + rp * rp);
}
void main() {
    vec3 I = normalize(v_world - u_eye);
    vec3 N = normalize(v_normal);
    bool entering = gl_FrontFacing;
    if (!entering) N = -N;
    float n1 = entering ? 1.0 : u_ior, n2 = entering ? u_ior : 1.0;
    float ci = clamp(-dot(N, I), 0.0, 1.0);
    vec3 t = refract(I, N, n1 / n2);
    float R = dot(t, t) == 0.0 ? 1.0 : fresnel(ci, n1, n2);
    vec3 c = R * env(reflect(I, N)) + (dot(t, t) == 0.0 ? vec3(0.0) : (1.0 - R) * env(t));
    frag = vec4(c, 1.0);
}
"""
FULLSCREEN = """#version 430 core
void main() { vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
              gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }
"""
BACKGROUND = """#version 430 core
out vec4 frag; uniform vec2 u_res; uniform vec3 u_right, u_up, u_fwd; uniform float u_tan, u_aspect;
""" + LOOKUP + """
void main() {
    vec2 ndc = 2.0 * gl_FragCoord.xy / u_res - 1.0;
    frag = vec4(env(normalize(ndc.x * u_aspect * u_tan * u_right + ndc.y * u_tan * u_up + u_fwd)), 1.0);
}
"""


class HandWritten:
    """The same frame as ``glfx.render`` of a glass sphere, written directly against moderngl."""

    def __init__(self, ctx, scene, width, height):
        import trimesh
        self.ctx, self.w, self.h = ctx, width, height
        env = scene.environment.data
        self.tex = ctx.texture((env.shape[1], env.shape[0]), 3, np.ascontiguousarray(env, "f4").tobytes(), dtype="f4")
        self.tex.repeat_x, self.tex.repeat_y = True, False
        self.tex.build_mipmaps()
        self.tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
        m = trimesh.graph.smooth_shade(scene.objects[0].mesh, angle=np.radians(30))
        vbo = ctx.buffer(np.hstack([m.vertices, m.vertex_normals]).astype("f4").tobytes())
        ibo = ctx.buffer(np.asarray(m.faces, "i4").tobytes())
        self.glass = ctx.program(vertex_shader=VERT, fragment_shader=GLASS)
        self.bg = ctx.program(vertex_shader=FULLSCREEN, fragment_shader=BACKGROUND)
        self.vao = ctx.vertex_array(self.glass, [(vbo, "3f 3f", "in_position", "in_normal")], index_buffer=ibo)
        self.bg_vao = ctx.vertex_array(self.bg, [])
        self.color = ctx.texture((width, height), 4, dtype="f4")
        self.fbo = ctx.framebuffer([self.color], ctx.depth_texture((width, height)))
        cam = scene.camera
        near, far = scene.clip_planes()
        mvp = cam.projection(width / height, near, far) @ cam.view_matrix()
        self.glass["u_mvp"].write(np.ascontiguousarray(mvp.T, "f4").tobytes())
        self.glass["u_eye"].value = tuple(cam.eye)
        self.glass["u_ior"].value = 1.5
        r, u, f = cam.basis()
        for k, v in dict(u_res=(float(width), float(height)), u_right=tuple(r), u_up=tuple(u), u_fwd=tuple(f),
                         u_tan=float(np.tan(np.radians(cam.fov_y) / 2)), u_aspect=width / height).items():
            self.bg[k].value = v

    def render(self):
        ctx = self.ctx
        self.fbo.use()
        ctx.viewport = (0, 0, self.w, self.h)
        self.fbo.clear(0, 0, 0, 1, depth=1.0)
        self.tex.use(0)
        ctx.disable(ctx.DEPTH_TEST)
        self.bg_vao.render(ctx.TRIANGLES, vertices=3)
        ctx.enable(ctx.DEPTH_TEST)
        self.vao.render(ctx.TRIANGLES)
        ctx.disable(ctx.DEPTH_TEST)
        data = np.frombuffer(self.color.read(), np.float32).reshape(self.h, self.w, 4)
        return np.ascontiguousarray(data[::-1, :, :3])


def timed(fn, frames):
    """Median wall time (ms) of ``fn()`` followed by ``ctx.finish()``, after one warm-up call."""
    from glfx import context
    ctx = context.default()
    fn()
    ts = []
    for _ in range(frames):
        t0 = time.perf_counter()
        fn()
        with context.use(ctx):
            ctx.finish()
        ts.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(ts)


def sphere_scene():
    import glfx
    from glfx import envmap, meshes
    env = envmap.env_studio(envmap.latlong_texel_dirs(512)).astype(np.float32)
    return glfx.Scene(camera=glfx.Camera(eye=(0, 0, 4), fov_y=40.0), environment=glfx.Environment.latlong(env),
                      objects=[glfx.Object(meshes.sphere(1.0, 4), glfx.Glass(ior=1.5))])


def in_child(code: str, repeat: int = 1) -> list:
    """Run ``code`` in fresh interpreters; each prints one number (its last line)."""
    out = []
    for _ in range(repeat):
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
                           cwd=tempfile.gettempdir())
        if r.returncode != 0:
            raise RuntimeError(f"child failed:\n{r.stdout}\n{r.stderr}")
        out.append(float(r.stdout.strip().splitlines()[-1]))
    return out


def startup(rows):
    t = in_child("import time; t=time.perf_counter(); from glfx import context; context.create(); "
                 "print((time.perf_counter()-t)*1e3)", 3)
    rows.append(("context creation (fresh process, EGL)", f"{statistics.median(t):.0f} ms", ""))
    t = in_child("import time; t=time.perf_counter(); import glfx; print((time.perf_counter()-t)*1e3)", 5)
    rows.append(("`import glfx`", f"{statistics.median(t):.1f} ms", "lazy: imports nothing heavy"))
    t = in_child("import time; t=time.perf_counter(); import glfx; glfx.Scene, glfx.Glass, glfx.render, glfx.plan; "
                 "print((time.perf_counter()-t)*1e3)", 3)
    rows.append(("`import glfx` + public names", f"{statistics.median(t):.0f} ms", "numpy and the core modules; trimesh and moderngl load at first render"))


def overhead(rows, frames):
    import glfx
    from glfx import context, metrics
    s = sphere_scene()
    ctx = context.default()
    with context.use(ctx):
        hand = HandWritten(ctx, s, 512, 512)
    ref = _in(ctx, hand.render)
    img = glfx.render(s, 512, 512)
    t_hand, t_glfx = [], []
    for _ in range(3 * frames):  # frame by frame in turn, so a change in machine load affects both alike
        t_hand.append(timed(lambda: _in(ctx, hand.render), 1))
        t_glfx.append(timed(lambda: glfx.render(s, 512, 512), 1))
    t_hand, t_glfx = statistics.median(t_hand), statistics.median(t_glfx)
    ssim = metrics.ssim(img, ref)
    rows.append(("hand-written moderngl, 512x512", f"{t_hand:.1f} ms", "background + glass sphere, read back"))
    rows.append(("glfx.render, same frame, 512x512", f"{t_glfx:.1f} ms",
                 f"**{t_glfx / t_hand:.2f}x** the hand-written frame (SSIM {ssim:.4f} between the two images)"))
    return t_glfx / t_hand


def _in(ctx, fn):
    from glfx import context
    with context.use(ctx):
        return fn()


def scaling(rows, frames):
    import glfx
    s = sphere_scene()
    base = None
    for n in (128, 256, 512, 1024):
        t = timed(lambda: glfx.render(s, n, n), max(3, frames // (1 + n // 512)))
        base = base or t
        rows.append((f"glfx.render {n}x{n}", f"{t:.1f} ms", f"{t / base:.2f}x the 128x128 frame; "
                     f"{t / (n * n / 1e6):.1f} ms per megapixel"))


def memory(rows):
    with tempfile.TemporaryDirectory() as d:
        kb = in_child("import resource, sys; from glfx.cli import main; "
                      f"rc = main(['tour', '--out', {d!r}, '-q']); "
                      "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")[0]
    rows.append(("peak RSS, `glfx tour`", f"{kb / 1024:.0f} MiB", "ru_maxrss of its own process"))
    kb = in_child("import resource, glfx; from glfx import scenes; glfx.render(scenes.builtin('sphere'), 1024, 1024); "
                  "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")[0]
    rows.append(("peak RSS, one 1024x1024 render", f"{kb / 1024:.0f} MiB", "fresh process, built-in sphere"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=15, help="timed frames per measurement (median)")
    ap.add_argument("--out", default=str(HERE / "perf.md"))
    a = ap.parse_args(argv)
    from glfx import context
    info = context.info()
    rows = []
    startup(rows)
    ratio = overhead(rows, a.frames)
    scaling(rows, a.frames)
    memory(rows)
    head = [f"# glfx performance", "",
            f"Measured by `python benchmarks/perf.py` in one run on {info['renderer']} ({info['version']}), "
            f"{os.cpu_count()} CPU cores, Python {sys.version.split()[0]}. Wall-clock medians after a warm-up, "
            "each including `ctx.finish()` and the read-back of an (H, W, 3) float32 image.", "",
            "| measurement | value | note |", "|---|---:|---|"]
    text = "\n".join(head + [f"| {a_} | {b} | {c} |" for a_, b, c in rows]) + "\n"
    text += (f"\nglfx's overhead over hand-written moderngl at 512x512: {ratio:.2f}x "
             f"(goal: at most 1.25x).\n")
    print(text)
    Path(a.out).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
