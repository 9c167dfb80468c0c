"""Runs a plan: each pass is executed by the executor registered for its ``kind``.

GPU resources (mesh buffers, environment textures, render targets) are cached per context and
keyed on what they are made from, so rendering the same scene again re-uploads nothing and a
changed object or environment invalidates only its own entries.
"""
from __future__ import annotations

import math
import time
from collections import Counter, OrderedDict

import numpy as np

from . import context, shaderlib
from .errors import GlfxError
from .planner import plan as make_plan

EXECUTORS: dict = {}


def executor(kind: str):
    """Decorator: register ``fn(frame, pass_)`` as the executor of passes of ``kind``."""
    def deco(fn):
        EXECUTORS[kind] = fn
        return fn
    return deco


class RenderError(GlfxError):
    """A render produced unusable output (NaN or inf pixels)."""


# ----------------------------------------------------------------------------- GPU cache

class GpuCache:
    """Per-context LRU store of GL objects keyed by what they were built from.

    ``stats`` counts hits and misses, and ``stats["missed"]`` the misses per kind of key
    (``key[0]``: ``"mesh"``, ``"env-src"``, ``"target"``, ...). Nothing is released while a
    frame may still use it: :meth:`trim` evicts the least recently used entries beyond
    ``limit`` and is called after each frame.
    """

    def __init__(self, ctx, limit: int = 48):
        self.ctx = ctx
        self.limit = limit
        self.items: OrderedDict = OrderedDict()
        self.stats = {"hits": 0, "misses": 0, "missed": Counter()}

    def get(self, key, build):
        if key in self.items:
            self.items.move_to_end(key)
            self.stats["hits"] += 1
            return self.items[key]
        self.stats["misses"] += 1
        self.stats["missed"][key[0] if isinstance(key, tuple) and key else key] += 1
        value = build()
        self.items[key] = value
        return value

    def trim(self):
        """Release the least recently used entries beyond ``limit``."""
        while len(self.items) > self.limit:
            _, old = self.items.popitem(last=False)
            _release(old)

    def drop(self, pred):
        for k in [k for k in self.items if pred(k)]:
            _release(self.items.pop(k))

    def clear(self):
        self.drop(lambda k: True)


def _release(obj):
    objs = obj if isinstance(obj, (tuple, list)) else obj.values() if isinstance(obj, dict) else [obj]
    for o in objs:
        if hasattr(o, "release"):
            try:
                o.release()
            except Exception:  # noqa: BLE001 - releasing twice is harmless
                pass


class GpuMesh:
    """Vertex buffer (position, normal) and index buffer of one object's mesh, in object space.

    ``shaded`` is the mesh as drawn (split at creases sharper than 30 degrees), so per-vertex
    data for :meth:`attribute` lines up with its vertices.
    """

    def __init__(self, ctx, mesh):
        import trimesh
        m = trimesh.graph.smooth_shade(mesh, angle=np.radians(30)) if len(mesh.faces) else mesh
        v = np.asarray(m.vertices, np.float32)
        n = np.asarray(m.vertex_normals, np.float32)
        self.shaded = m
        self.vbo = ctx.buffer(np.hstack([v, n]).astype("f4").tobytes())
        self.ibo = ctx.buffer(np.asarray(m.faces, np.int32).tobytes())
        self.count = int(m.faces.size)
        self.extra: dict = {}   # attribute name -> (buffer, format)
        self.vaos: dict = {}

    def attribute(self, ctx, name, build):
        """Add the extra per-vertex float attribute ``name`` once: ``build(shaded)`` returns a
        (V,) or (V, k) array (k <= 4) for the vertices of :attr:`shaded`. Programs that do
        not declare ``name`` ignore it."""
        if name not in self.extra:
            a = np.asarray(build(self.shaded), np.float32)
            a = a.reshape(len(a), -1)
            if len(a) != len(self.shaded.vertices) or not 1 <= a.shape[1] <= 4 or not np.all(np.isfinite(a)):
                raise ValueError(f"vertex attribute {name}: need {len(self.shaded.vertices)} finite rows of "
                                 f"1 to 4 floats, got shape {a.shape}")
            self.extra[name] = (ctx.buffer(np.ascontiguousarray(a).tobytes()), f"{a.shape[1]}f")
            for v in self.vaos.values():
                v.release()
            self.vaos.clear()
        return self.extra[name][0]

    def vao(self, ctx, prog):
        key = id(prog)
        if key not in self.vaos:
            content = [(self.vbo, "3f 3f", "in_position", "in_normal")]
            content += [(buf, fmt, name) for name, (buf, fmt) in sorted(self.extra.items())]
            self.vaos[key] = ctx.vertex_array(prog, content, index_buffer=self.ibo, skip_errors=True)
        return self.vaos[key]

    def release(self):
        for v in self.vaos.values():
            v.release()
        for buf, _ in self.extra.values():
            buf.release()
        self.vbo.release()
        self.ibo.release()


# ----------------------------------------------------------------------------- frame

class Frame:
    """Everything a pass executor needs: context, camera, targets, resources, caches.

    Made by :meth:`Renderer.run` (one per sample of a frame), and by :meth:`subframe` for a
    view inside a frame (a dynamic cube map's faces); executors never make one themselves.
    """

    def __init__(self, renderer, scene, plan, width, height, prefix=""):
        self.renderer = renderer
        self.ctx = renderer.ctx
        self.cache = renderer.cache
        self.scene, self.plan, self.opts = scene, plan, plan.options
        self.width, self.height = width, height
        self.prefix = prefix
        self.res: dict = {}
        cam = scene.camera
        self.near, self.far = scene.clip_planes()
        self.aspect = width / height
        self.view = cam.view_matrix()
        self.proj = cam.projection(self.aspect, self.near, self.far)
        self.right, self.up, self.forward = cam.basis()
        self.eye = np.asarray(cam.eye, np.float64)
        self.tan_half = math.tan(math.radians(cam.fov_y) / 2)
        self.timings: dict = {}

    def subframe(self, camera, width, height, prefix):
        """A sub-frame seeing the same scene through ``camera`` at ``width`` x ``height``: it reads
        this frame's resources, and its render targets are its own (cached under ``prefix``)."""
        from dataclasses import replace
        sub = Frame(self.renderer, replace(self.scene, camera=camera), self.plan, width, height,
                    prefix=f"{self.prefix}{prefix}/")
        sub.res = {k: v for k, v in self.res.items() if k != "color"}
        return sub

    # ---- targets
    def target(self, name, components=4, dtype="f4", depth=True, size=None):
        """A cached colour texture (+ depth texture) and framebuffer for this frame size."""
        w, h = size or (self.width, self.height)
        key = ("target", self.prefix + name, w, h, components, dtype, depth)

        def build():
            tex = self.ctx.texture((w, h), components, dtype=dtype)
            tex.filter = (self.ctx.NEAREST if dtype == "f4" else self.ctx.LINEAR,) * 2
            dep = self.ctx.depth_texture((w, h)) if depth else None
            if dep is not None:
                dep.compare_func = ""
            fbo = self.ctx.framebuffer([tex], dep)
            return {"tex": tex, "depth": dep, "fbo": fbo}
        return self.cache.get(key, build)

    def execute(self, p):
        """Run pass ``p`` on this frame with the executor registered for its kind."""
        fn = EXECUTORS.get(p.kind)
        if fn is None:
            raise GlfxError(f"no executor registered for pass kind {p.kind!r} (pass {p.name})")
        fn(self, p)

    def read(self, name, copy=True) -> np.ndarray:
        """Resource ``name`` of this frame as numpy, row 0 at the top.

        A render target or texture gives (H, W, C) (float32 for float textures); a list of them
        (L, H, W, C); anything else is read by its own ``read_back(frame)`` method (the
        k-buffer's slots, for instance).
        """
        if name not in self.res:
            have = ", ".join(sorted(self.res)) or "none"
            raise GlfxError(f"this frame has no resource {name!r} (it has {have}): the plan does not write it")
        return read_resource(self, self.res[name], copy)

    def mesh(self, index):
        obj = self.scene.objects[index]
        m = obj.mesh
        # the geometry's hash (trimesh recomputes it when vertices or faces change) as well as the
        # object's identity: a freed mesh's id can be reused by a different mesh
        key = ("mesh", id(m), hash(m))
        return self.cache.get(key, lambda: GpuMesh(self.ctx, m))

    def program(self, vertex, fragment=None, geometry=None, defines=None, varyings=()):
        return shaderlib.program(self.ctx, vertex, fragment, geometry, defines, varyings)

    # ---- uniforms
    def set_uniforms(self, prog, **values):
        """Set the camera uniforms (when the program uses them) and ``values``."""
        base = {
            "u_view": self.view, "u_proj": self.proj, "u_eye": self.eye,
            "u_cam_right": self.right, "u_cam_up": self.up, "u_cam_forward": self.forward,
            "u_tan_half_fov": self.tan_half, "u_aspect": self.aspect,
            "u_resolution": (float(self.width), float(self.height)),
            "u_near": self.near, "u_far": self.far,
        }
        base.update(values)
        for k, v in base.items():
            if k in prog:
                set_uniform(prog, k, v)


def read_texture(tex, copy=True) -> np.ndarray:
    """A 2-D texture's level 0 as (H, W, C), row 0 at the top (GL row 0 is the bottom); with
    ``copy=False``, a read-only flipped view of the bytes read."""
    dtype = {"f4": np.float32, "f1": np.uint8, "u4": np.uint32, "i4": np.int32}.get(tex.dtype, np.float32)
    w, h = tex.size
    a = np.frombuffer(tex.read(), dtype).reshape(h, w, tex.components)[::-1]
    return np.ascontiguousarray(a) if copy else a


def read_resource(frame, r, copy=True):
    if hasattr(r, "read_back"):
        return r.read_back(frame)
    if isinstance(r, (list, tuple)):
        return np.stack([read_resource(frame, x) for x in r])
    return read_texture(r["tex"] if isinstance(r, dict) else r, copy)


def needed(passes, read) -> list:
    """The passes that produce the resources in ``read``: a pass is needed when it writes a
    resource that is read, or that a needed pass reads (a pass that declares no writes always
    runs). The order is kept."""
    want, keep = set(read), []
    for p in reversed(passes):
        if not p.writes or want.intersection(p.writes):
            keep.append(p)
            want.update(p.reads)
    return keep[::-1]


def set_uniform(prog, name, value):
    """Set a uniform from numpy or python values (matrices are given row-major, as numpy)."""
    u = prog[name]
    if getattr(u, "array_length", 1) > 1:
        u.write(np.ascontiguousarray(value, dtype="f4").tobytes())
        return
    if isinstance(value, np.ndarray) and value.ndim == 2 and value.shape[0] == value.shape[1]:
        u.write(np.ascontiguousarray(value.T, dtype="f4").tobytes())
        return
    if isinstance(value, np.ndarray):
        value = tuple(float(x) for x in value.ravel()) if value.size > 1 else float(value.ravel()[0])
    u.value = value


# ----------------------------------------------------------------------------- renderer

class Renderer:
    """Renders scenes on one context, keeping GPU resources between renders."""

    def __init__(self, ctx=None):
        self.ctx = context.get(ctx)
        self.cache = GpuCache(self.ctx)
        self.last_frame = None

    def render(self, scene, width=256, height=256, *, timings=False, plan=None, **options):
        """Render ``scene``; see :func:`render`."""
        p = plan if plan is not None else make_plan(scene, **options)
        img = self._run(p, width, height, ("color",), timings, copy=False)["color"]
        return self._checked(np.ascontiguousarray(img[..., :3]), p.scene)      # one copy of the read-back

    def run(self, plan, width, height, *, read=("color",), timings=False) -> dict:
        """Run ``plan`` at ``width`` x ``height`` and read back the resources named in ``read``.

        The one way a plan runs: :func:`glfx.render`, the probes (thickness maps, refraction
        exits, light paths, the G-buffer), the ladders and the figures all come here. Only the
        passes the read resources need run (:func:`needed`), so reading a thickness map or a
        caustic map costs that pass and what it reads, not the whole frame.

        Parameters
        ----------
        plan : glfx.planner.Plan
            From :func:`glfx.plan` (its passes may be replaced by probes: :meth:`Plan.with_passes`).
        width, height : int
            Pixels, > 0 and within the GL maximum.
        read : str or sequence of str, default ("color",)
            Resources to read back (``"color"``, ``"thickness[0]"``, ``"caustics[1]"``, ...).
        timings : bool, default False
            Record each pass's GPU and wall time in ``self.last_frame.timings``.

        Returns
        -------
        dict
            Resource name -> numpy array, row 0 at the top (:meth:`Frame.read`); ``"color"`` is
            (H, W, 4) float32 linear RGB and the coverage alpha.

        Notes
        -----
        Sampling lives here and only here: a frame is one :class:`Frame` per sample, and a later
        ``samples=N`` (jittered sub-pixel camera offsets, every pass run per sample, the reads
        averaged with a box filter) or a live view's progressive accumulation loops over
        :meth:`_sample` with the offsets and averages what it returns.
        """
        return self._run(plan, width, height, (read,) if isinstance(read, str) else tuple(read), timings)

    def _run(self, plan, width, height, names, timings, copy=True):
        width, height = self.check_size(width, height)
        passes = needed(plan.passes, names)
        with context.use(self.ctx):
            out = self._sample(plan, passes, width, height, names, timings, copy)
            self.cache.trim()
        return out

    def _sample(self, plan, passes, width, height, names, timings, copy=True):
        """One sample of a frame: run ``passes`` on a fresh :class:`Frame`, read ``names``."""
        frame = Frame(self, plan.scene, plan, width, height)
        for ps in passes:
            if timings:
                q = self.ctx.query(time=True)
                t0 = time.perf_counter()
                with q:
                    frame.execute(ps)
                self.ctx.finish()
                frame.timings[ps.name] = {"gpu_ms": q.elapsed / 1e6, "wall_ms": (time.perf_counter() - t0) * 1e3}
            else:
                frame.execute(ps)
        self.last_frame = frame
        return {name: frame.read(name, copy) for name in names}

    def check_size(self, width, height):
        """``(width, height)`` as ints, or a ValueError: integers > 0 within the GL maximum."""
        for n, v in (("width", width), ("height", height)):
            if not isinstance(v, (int, np.integer)) or isinstance(v, bool):
                raise ValueError(f"{n} must be an integer number of pixels; got {v!r}")
            if v <= 0:
                raise ValueError(f"{n} must be > 0; got {v}")
        limit = _max_size(self.ctx)
        if width > limit or height > limit:
            raise ValueError(f"image {width}x{height} exceeds this GL's maximum of {limit} pixels per side")
        return int(width), int(height)

    def _checked(self, img, scene):
        bad = ~np.isfinite(img)
        if bad.any():
            raise RenderError(f"render produced {int(bad.any(-1).sum())} pixels with NaN or inf "
                              f"(first at row/col {tuple(int(x) for x in np.argwhere(bad)[0][:2])}); "
                              "a shader divided by zero or normalised a zero vector")
        if not img.any():
            import warnings
            src = "its environment is black" if _black_environment(scene.environment) else \
                "the environment is not black, so a pass or shader wrote zeros"
            warnings.warn(f"render is entirely black ({img.shape[1]}x{img.shape[0]}): {src}", RuntimeWarning,
                          stacklevel=3)
        return img


@executor("upload")
def run_upload(frame, p):
    """Put an image made elsewhere into resource ``p.writes[0]``: how a plan uses a named
    reference (the ray-cast thickness, the photon histogram) in place of a pass.

    ``p.params["image"]`` is (H, W) or (H, W, C) float32 with C <= 4, row 0 at the top, the
    frame's size (or ``p.params["size"]``); ``p.params["what"]`` names it in errors.
    """
    img = np.asarray(p.params["image"], np.float32)
    img = img[..., None] if img.ndim == 2 else img
    w, h = p.params.get("size") or (frame.width, frame.height)
    if img.ndim != 3 or img.shape[:2] != (h, w) or not 1 <= img.shape[2] <= 4:
        raise ValueError(f"{p.params.get('what', p.name)} is {img.shape[1:2] and img.shape[1]}x{img.shape[0]} "
                         f"pixels with {img.shape[2:] or 0} channel(s); the frame needs {w}x{h}, 1 to 4 channels")
    name = p.writes[0]
    out = frame.target(f"upload/{name}", components=img.shape[2], depth=False, size=(w, h))
    out["tex"].write(np.ascontiguousarray(img[::-1]).tobytes())
    frame.res[name] = out


def _black_environment(env) -> bool:
    return env.kind != "procedural" and env.data is not None and not np.any(env.data)


def _max_size(ctx):
    i = ctx.info
    vals = [i.get("GL_MAX_TEXTURE_SIZE")]
    vp = i.get("GL_MAX_VIEWPORT_DIMS")
    if vp:
        vals += list(vp)
    vals = [int(v) for v in vals if v]
    return min(vals) if vals else 8192


_renderers: dict = {}


def default_renderer(ctx=None) -> Renderer:
    ctx = context.get(ctx)
    r = _renderers.get(id(ctx))
    if r is None:
        r = _renderers[id(ctx)] = Renderer(ctx)
    return r


def render(scene, width=256, height=256, *, ctx=None, **options) -> np.ndarray:
    """Render ``scene`` to an (H, W, 3) float32 linear RGB image, row 0 at the top.

    Parameters
    ----------
    scene : Scene
    width, height : int, default 256
        Pixels, > 0 and within the GL maximum.
    ctx : moderngl.Context, optional
        Defaults to glfx's lazily created EGL context.
    **options
        Rungs of the accuracy ladders (``envmap``, ``shading``, ``fresnel``, ``refraction``,
        ``dispersion``, ``wavelengths``, ``thickness``, ``peel_layers``, ...); see
        :data:`glfx.planner.OPTIONS`.
    """
    return default_renderer(ctx).render(scene, width, height, **options)
