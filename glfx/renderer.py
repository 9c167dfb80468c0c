"""Runs a plan: each pass is executed by the executor registered for its ``kind``.

GPU resources (mesh buffers, environment textures, render targets) are cached per context and
keyed on what they are made from, so rendering the same scene again re-uploads nothing and a
changed object or environment invalidates only its own entries.
"""
from __future__ import annotations

import math
import time
import weakref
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


class SamplerError(GlfxError):
    """A program is about to draw with a sampler that no texture of its type is bound to."""


# ----------------------------------------------------------------------------- sampler check

#: GLSL sampler type (glGetActiveUniform's enum) -> (texture target name, GL_TEXTURE_BINDING_* enum)
SAMPLER_TARGETS = {
    **{t: ("1D", 0x8068) for t in (0x8B5D, 0x8B61, 0x8DC9, 0x8DD1)},
    **{t: ("2D", 0x8069) for t in (0x8B5E, 0x8B62, 0x8DCA, 0x8DD2)},
    **{t: ("3D", 0x806A) for t in (0x8B5F, 0x8DCB, 0x8DD3)},
    **{t: ("cube", 0x8514) for t in (0x8B60, 0x8DC5, 0x8DCC, 0x8DD4)},
    **{t: ("2D array", 0x8C1D) for t in (0x8DC1, 0x8DC4, 0x8DCF, 0x8DD7)},
    **{t: ("2D multisample", 0x9104) for t in (0x9108, 0x9109, 0x910A)},
    **{t: ("buffer", 0x8C2C) for t in (0x8DC2, 0x8DD0, 0x8DD8)},
    **{t: ("rectangle", 0x84F6) for t in (0x8B63, 0x8B64, 0x8DCD, 0x8DD5)},
}
_program_names: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
_samplers: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()   # program -> its used samplers
_gl_get = None


def _gl_query():
    """``(glGetIntegerv, glActiveTexture)`` through EGL (ctypes), or ``False`` where unavailable."""
    global _gl_get
    if _gl_get is None:
        try:
            import ctypes
            egl = ctypes.CDLL("libEGL.so.1")
            egl.eglGetProcAddress.restype, egl.eglGetProcAddress.argtypes = ctypes.c_void_p, [ctypes.c_char_p]
            gi, at = egl.eglGetProcAddress(b"glGetIntegerv"), egl.eglGetProcAddress(b"glActiveTexture")
            _gl_get = (ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.POINTER(ctypes.c_int))(gi),
                       ctypes.CFUNCTYPE(None, ctypes.c_uint)(at), ctypes) if gi and at else False
        except (OSError, AttributeError):
            _gl_get = False
    return _gl_get


def _bound(unit, binding):
    """The texture name bound to ``binding`` (GL_TEXTURE_BINDING_*) on ``unit``; None if unknown."""
    q = _gl_query()
    if not q:
        return None
    get, active, ctypes = q
    v, was = ctypes.c_int(0), ctypes.c_int(0)
    get(0x84E0, ctypes.byref(was))                 # GL_ACTIVE_TEXTURE
    active(0x84C0 + unit)
    get(binding, ctypes.byref(v))
    active(was.value)
    return v.value


def check_samplers(prog, what=None) -> None:
    """Raise :class:`SamplerError` unless every sampler ``prog`` uses has a texture of its type.

    Called before each draw (the vertex arrays :meth:`GpuMesh.vao` and
    :func:`glfx.passes.envmap.fullscreen` return check on ``render``). A sampler the program
    declares but the pass never bound keeps unit 0; two sampler types on one unit make the draw
    invalid and the driver drops it silently (the image keeps the background), so this is an error
    that names the program and the sampler.

    Parameters
    ----------
    prog : moderngl.Program
        Only the samplers the linker kept (the ones the program uses) are checked.
    what : str, optional
        The program's name in the message (default: the shader files it was built from).
    """
    samplers = _samplers.get(prog)
    if samplers is None:
        import moderngl
        samplers = _samplers[prog] = [(name, prog[name], SAMPLER_TARGETS[prog[name].gl_type]) for name in prog
                                      if isinstance(prog[name], moderngl.Uniform)
                                      and getattr(prog[name], "gl_type", None) in SAMPLER_TARGETS]
    units: dict = {}
    for name, u, target in samplers:
        for k in range(max(1, u.array_length)):
            unit = u.value if u.array_length <= 1 else u.value[k]
            units.setdefault(int(unit), []).append((name, target))
    label = what or _program_names.get(prog, "a program")
    for unit, users in sorted(units.items()):
        kinds = {t[0] for _, t in users}
        if len(kinds) > 1:
            raise SamplerError(f"{label}: samplers {', '.join(f'{n} ({t[0]})' for n, t in users)} all read "
                               f"texture unit {unit}; two sampler types on one unit make the draw invalid (the driver "
                               f"drops it): bind a texture to each sampler the program uses, or leave the unused "
                               f"one out of the program (#if)")
        name, (kind, binding) = users[0]
        if _bound(unit, binding) == 0:
            raise SamplerError(f"{label}: sampler {name} ({kind}) reads texture unit {unit}, where no {kind} "
                               "texture is bound: the pass never bound one to it")


class CheckedVertexArray:
    """A vertex array whose ``render`` first runs :func:`check_samplers` on its program."""

    def __init__(self, vao, prog):
        self.vao, self.prog = vao, prog

    def render(self, *args, **kwargs):
        check_samplers(self.prog)
        return self.vao.render(*args, **kwargs)

    def __getattr__(self, name):
        return getattr(self.vao, name)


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
        m = _smooth_shaded(mesh)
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
        return CheckedVertexArray(self.vaos[key], prog)

    def release(self):
        for v in self.vaos.values():
            v.release()
        for buf, _ in self.extra.values():
            buf.release()
        self.vbo.release()
        self.ibo.release()


def _smooth_shaded(mesh):
    """The mesh split at creases sharper than 30 degrees, with vertex normals.

    trimesh's tolerances are absolute (faces below about 1e-12 of area get zero normals, vertices
    within 1e-8 merge), so a mesh far from unit size is shaded at unit size and scaled back:
    normals do not depend on scale, and a sphere of radius 1e-7 shades like one of radius 1."""
    import trimesh
    if not len(mesh.faces):
        return mesh
    size = float(np.ptp(np.asarray(mesh.vertices), axis=0).max())
    if 1e-3 <= size <= 1e3 or size == 0.0:
        return trimesh.graph.smooth_shade(mesh, angle=np.radians(30))
    unit = trimesh.Trimesh(np.asarray(mesh.vertices, np.float64) / size, mesh.faces, process=False)
    m = trimesh.graph.smooth_shade(unit, angle=np.radians(30))
    normals = np.asarray(m.vertex_normals, np.float64).copy()
    out = trimesh.Trimesh(np.asarray(m.vertices) * size, m.faces, process=False)
    out.vertex_normals = normals
    return out


# ----------------------------------------------------------------------------- frame

class Frame:
    """Everything a pass executor needs: context, camera, targets, resources, caches.

    Made by :meth:`Renderer.run` (one per sample of a frame), and by :meth:`subframe` for a
    view inside a frame (a dynamic cube map's faces); executors never make one themselves.
    """

    def __init__(self, renderer, scene, plan, width, height, prefix="", jitter=(0.0, 0.0)):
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
        # a sub-pixel sample (samples=N): the image shifted by ``jitter`` pixels (x right, y up), so
        # the fragment at a pixel centre sees the point at centre - jitter; camera_ray agrees
        self.jitter = (float(jitter[0]), float(jitter[1]))
        if self.jitter != (0.0, 0.0):
            shift = np.eye(4)
            shift[0, 3], shift[1, 3] = 2.0 * self.jitter[0] / width, 2.0 * self.jitter[1] / height
            self.proj = shift @ self.proj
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
    def target(self, name, components=4, dtype="f4", depth=True, size=None, mipmaps=False):
        """A cached colour texture (+ depth texture) and framebuffer for this frame size.

        ``mipmaps=True``: the texture has its mip chain from the start (its owner calls
        ``build_mipmaps()`` after drawing). Allocated before the framebuffer attaches it: Mesa
        reallocates a texture's storage the first time it builds mipmaps, and a framebuffer
        made before that keeps drawing into the old storage (draws silently lost)."""
        w, h = size or (self.width, self.height)
        key = ("target", self.prefix + name, w, h, components, dtype, depth, mipmaps)
        if key not in self.cache.items:
            lim = context.limits(self.ctx)
            for limit_name, limit, v in (("GL_MAX_TEXTURE_SIZE", lim["GL_MAX_TEXTURE_SIZE"], max(w, h)),
                                         ("GL_MAX_VIEWPORT_DIMS", lim["GL_MAX_VIEWPORT_DIMS"][0], w),
                                         ("GL_MAX_VIEWPORT_DIMS", lim["GL_MAX_VIEWPORT_DIMS"][1], h)):
                if v > limit:
                    from .errors import LimitError
                    raise LimitError(f"the {w}x{h} render target {name!r} is larger than this driver's {limit_name} "
                                     f"= {limit} (a map size times the number of lights, or the image size): lower it",
                                     limit=limit_name, needed=int(v), available=limit)

        def build():
            tex = self.ctx.texture((w, h), components, dtype=dtype)
            tex.filter = (self.ctx.NEAREST if dtype == "f4" else self.ctx.LINEAR,) * 2
            if mipmaps:
                tex.build_mipmaps()
            dep = self.ctx.depth_texture((w, h)) if depth else None
            if dep is not None:
                dep.compare_func = ""
            try:
                fbo = self.ctx.framebuffer([tex], dep)
            except Exception:
                _release([tex, dep])
                raise
            return {"tex": tex, "depth": dep, "fbo": fbo}

        from .context import gpu_alloc
        nbytes = w * h * (components * int(dtype[1:]) * (4 if mipmaps else 3) // 3 + (4 if depth else 0))
        return self.cache.get(key, lambda: gpu_alloc(f"the {w}x{h} render target {name!r}", nbytes, build,
                                                      "render a smaller image"))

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
        check_uniform_limits(self.ctx, defines or {}, vertex=vertex)
        prog = shaderlib.program(self.ctx, vertex, fragment, geometry, defines, varyings)
        if prog not in _program_names:
            on = sorted(k for k, v in (defines or {}).items() if v is True)
            _program_names[prog] = " + ".join(x for x in (vertex, geometry, fragment) if x) + \
                (f" ({', '.join(on)})" if on else "")
        return prog

    def check_storage(self, what, nbytes, hint=""):
        """Raise LimitError when one storage buffer of ``nbytes`` exceeds GL_MAX_SHADER_STORAGE_BLOCK_SIZE."""
        context.check_limit(self.ctx, "GL_MAX_SHADER_STORAGE_BLOCK_SIZE", int(nbytes), what, hint)

    # ---- uniforms
    def set_uniforms(self, prog, **values):
        """Set the camera uniforms (when the program uses them) and ``values``."""
        base = {
            "u_view": self.view, "u_proj": self.proj, "u_eye": self.eye,
            "u_cam_right": self.right, "u_cam_up": self.up, "u_cam_forward": self.forward,
            "u_tan_half_fov": self.tan_half, "u_aspect": self.aspect,
            "u_resolution": (float(self.width), float(self.height)),
            "u_near": self.near, "u_far": self.far, "u_pixel_offset": self.jitter,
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
        self.closed = False
        _all_renderers.add(self)

    def render(self, scene, width=256, height=256, *, timings=False, plan=None, **options):
        """Render ``scene``; see :func:`render`."""
        p = plan if plan is not None else make_plan(scene, **options)
        from .passes.sss_draws import traced_draws     # sss="traced" accumulates its paths over short draws
        draws = traced_draws(p)
        if draws:
            img = sum(self._run(d, width, height, ("color",), timings, copy=True)["color"][..., :3] * k
                      for d, k in draws) / sum(k for _, k in draws)
            return self._checked(np.ascontiguousarray(img, np.float32), p.scene)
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
        if self.closed:
            raise GlfxError("this Renderer was closed; make a new one (or call glfx.render)")
        width, height = self.check_size(width, height)
        check_scene(plan.scene)
        passes = needed(plan.passes, names)
        n = int(plan.options.get("samples", 1))
        with context.use(self.ctx):
            if n == 1:
                out = self._sample(plan, passes, width, height, names, timings, copy)
            else:
                out = self._supersample(plan, passes, width, height, names, timings, n)
            self.cache.trim()
        return out

    def _supersample(self, plan, passes, width, height, names, timings, n):
        """``samples=n``: one :meth:`_sample` per sub-pixel offset, float reads averaged (a box
        filter, float64 in a fixed order: deterministic); other reads are the first sample's."""
        from .passes.antialias import offsets
        acc, total = {}, {}
        for k, off in enumerate(offsets(n)):
            got = self._sample(plan, passes, width, height, names, timings, True, jitter=off)
            for name, a in got.items():
                if isinstance(a, np.ndarray) and a.dtype.kind == "f":
                    acc[name] = a.astype(np.float64) if k == 0 else acc[name] + a
                elif k == 0:
                    acc[name] = a
            if timings:
                for pname, t in self.last_frame.timings.items():
                    s = total.setdefault(pname, {"gpu_ms": 0.0, "wall_ms": 0.0})
                    s["gpu_ms"] += t["gpu_ms"]
                    s["wall_ms"] += t["wall_ms"]
        if timings:
            self.last_frame.timings = total
        return {name: (a / n).astype(np.float32) if isinstance(a, np.ndarray) and a.dtype.kind == "f" else a
                for name, a in acc.items()}

    def _sample(self, plan, passes, width, height, names, timings, copy=True, jitter=(0.0, 0.0)):
        """One sample of a frame: run ``passes`` on a fresh :class:`Frame` whose camera is shifted by
        ``jitter`` pixels (x right, y up), read ``names``."""
        frame = Frame(self, plan.scene, plan, width, height, jitter=jitter)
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

    def close(self) -> None:
        """Release every GL object this renderer keeps (meshes, maps, targets). The context stays
        open (:func:`glfx.context.close` closes it, and every renderer on it)."""
        if self.closed:
            return
        import moderngl
        if not isinstance(self.ctx.mglo, moderngl.InvalidObject):
            try:
                with context.use(self.ctx):
                    self.cache.clear()
            except GlfxError:      # a lost context: nothing can be released through it
                self.cache.items.clear()
        else:
            self.cache.items.clear()
        self._forget()

    def _forget(self):
        self.closed = True
        self.last_frame = None
        if _renderers.get(id(self.ctx)) is self:
            del _renderers[id(self.ctx)]
        _all_renderers.discard(self)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def check_size(self, width, height):
        """``(width, height)`` as ints, or a ValueError: integers > 0 within the GL maximum."""
        for n, v in (("width", width), ("height", height)):
            if not isinstance(v, (int, np.integer)) or isinstance(v, bool):
                raise ValueError(f"{n} must be an integer number of pixels; got {v!r}")
            if v <= 0:
                raise ValueError(f"{n} must be > 0; got {v}")
        lim = context.limits(self.ctx)
        vw, vh = lim["GL_MAX_VIEWPORT_DIMS"]
        for name, limit, v, side in (("GL_MAX_TEXTURE_SIZE", lim["GL_MAX_TEXTURE_SIZE"], max(width, height), "side"),
                                     ("GL_MAX_VIEWPORT_DIMS", vw, width, "width"),
                                     ("GL_MAX_VIEWPORT_DIMS", vh, height, "height")):
            if v > limit:
                from .errors import LimitError
                raise LimitError(f"image {width}x{height} exceeds this GL's maximum: its {side} {v} is more than "
                                 f"{name} = {limit} pixels", limit=name, needed=int(v), available=limit)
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
    lim = context.limits(ctx)
    return int(min(lim["GL_MAX_TEXTURE_SIZE"], *lim["GL_MAX_VIEWPORT_DIMS"]))


_renderers: dict = {}
_all_renderers: "weakref.WeakSet" = weakref.WeakSet()


def default_renderer(ctx=None) -> Renderer:
    """The renderer :func:`render` uses for ``ctx`` (default: the default context)."""
    ctx = context.get(ctx)
    r = _renderers.get(id(ctx))
    if r is None or r.ctx is not ctx:
        r = _renderers[id(ctx)] = Renderer(ctx)
    return r


def _on_close(ctx, release):
    """glfx.context.close (release=True, ctx current) or a lost context: forget its renderers."""
    for r in [r for r in list(_all_renderers) if r.ctx is ctx]:
        if release:
            r.cache.clear()
        else:
            r.cache.items.clear()
        r._forget()


def _on_evict(ctx, prog):
    """A program left shaderlib's cache: drop the vertex arrays made for it."""
    for r in [r for r in list(_all_renderers) if r.ctx is ctx]:
        for k, v in list(r.cache.items.items()):
            if isinstance(v, GpuMesh):
                vao = v.vaos.pop(id(prog), None)
                if vao is not None:
                    vao.release()
            elif isinstance(k, tuple) and len(k) == 2 and k[0] == "fullscreen-vao" and k[1] == id(prog):
                _release(r.cache.items.pop(k))


context.on_close(_on_close)
shaderlib.on_evict(_on_evict)


#: Default-block uniform components a surface program needs besides its arrays (matrices, vectors,
#: material and camera uniforms), and per element of each define-sized array (each element of a
#: uniform array may take a whole vec4 slot: 4 components).
UNIFORM_BASE = 256
UNIFORM_ARRAYS = {  # define -> (arrays of that length in the fragment stage, in the vertex stage, option, what)
    "NUM_SAMPLES": (2, 1, "wavelengths", "dispersion samples (an index and a weight each)"),
    "NUM_LIGHTS": (5, 0, "the scene's lights", "lights (direction, colour and a light-space frame each)"),
}


def check_uniform_limits(ctx, defines, vertex="") -> None:
    """Raise LimitError when the uniform arrays sized by ``defines`` (wavelengths, lights) would not
    fit GL_MAX_FRAGMENT_UNIFORM_COMPONENTS (GL_MAX_VERTEX_UNIFORM_COMPONENTS per vertex)."""
    frag = vert = UNIFORM_BASE
    parts = []
    for d, (nf, nv, option, what) in UNIFORM_ARRAYS.items():
        n = defines.get(d)
        if isinstance(n, (int, np.integer)) and not isinstance(n, bool) and n > 0:
            frag += 4 * nf * int(n)
            vert += 4 * nv * int(n) if defines.get("SHADING_VERTEX") else 0
            parts.append((int(n), option, what))
    if not parts:
        return
    desc = " and ".join(f"{n} {what}" for n, _, what in parts)
    fix = "use fewer " + " or ".join(option for _, option, _ in parts)
    context.check_limit(ctx, "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS", frag,
                        f"a surface program with {desc} (about {frag} uniform components)", fix)
    context.check_limit(ctx, "GL_MAX_VERTEX_UNIFORM_COMPONENTS", vert,
                        f"a per-vertex surface program with {desc} (about {vert} uniform components)", fix)


def check_scene(scene) -> None:
    """What may have changed since the scene's objects were made: a mesh edited in place (NaN
    vertices) or a transform replaced by a bad one is an error, not an object that vanishes."""
    from .scene import check_object
    for i, obj in enumerate(getattr(scene, "objects", ())):
        check_object(obj, i)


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
