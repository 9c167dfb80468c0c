"""How far the view ray travels inside an absorbing object: the thickness passes (PHYSICS.md section 5).

Beer-Lambert needs the path length ``d`` inside the glass; with ``refraction="single"`` it is
the length of the view ray inside the object. :class:`ThicknessEffect` adds one ``thickness``
pass per absorbing glass object, which writes the resource ``thickness[i]`` (R = d, linear
world units) that the surface pass reads as ``u_thickness`` (``shaders/thickness/thickness.glsl``).
Clear glass gets no pass at all.

Modes (option ``thickness``), cheapest first:

=========== ========================== ===================================================
mode        geometry passes            exact for
=========== ========================== ===================================================
two-pass    2 (front, back)            convex objects (the slide's method)
peel        K = ``peel_layers``        meshes whose rays cross at most K surfaces (Everitt)
additive    1 (+ a full-screen resolve) every closed mesh (signed distances, blended)
kbuffer     1 (+ a full-screen resolve) meshes with at most K crossings per pixel; one pass
=========== ========================== ===================================================

``"auto"`` picks from the mesh: closed and convex -> two-pass; closed, not convex -> additive;
open -> peel, with a warning. Every mode measures ``t``, the linear distance from the eye along
the pixel's ray, and pairs crossings by the rules of :mod:`glfx.thickness` (camera inside:
the first segment starts at the eye; unpaired layers are dropped).

Why a k-buffer as the rung beyond peeling: it captures the K nearest crossings, sorted, in a
single geometry pass (peeling needs K passes, dual depth peeling K/2), using storage buffers and
``atomicMin`` that every GL 4.3 driver, llvmpipe included, offers; the read-modify-write
hazard of the original k-buffer (Bavoil et al. 2007) disappears because each slot update is one
atomic operation. Its cost is memory, W x H x K x 4 bytes, instead of passes.
"""
from __future__ import annotations

import contextlib
import warnings
from dataclasses import dataclass

import numpy as np

from ..materials import Glass
from ..planner import Effect, ObjectPart, Option, Pass, Plan, normalise_options, register_effect
from ..renderer import executor
from .envmap import fullscreen
from .surface import object_uniforms

THICKNESS = Option("thickness", "auto", ("auto", "two-pass", "peel", "additive", "kbuffer"),
                   doc="how the distance travelled inside an absorbing object is found")
PEEL_LAYERS = Option("peel_layers", 4, low=1, high=32, kind=int,
                     doc="layers kept by thickness='peel' (one pass each) and 'kbuffer' (its k)")
MODES = THICKNESS.choices[1:]
"""The thickness modes, cheapest first (the option's values but ``"auto"``)."""
PEEL_EPSILON = 1e-5
"""Peeling threshold, as a fraction of the far-plane distance (float32 rounding of t is ~1e-7 of it)."""


# ----------------------------------------------------------------------------- choosing a mode

def mesh_shape(mesh) -> tuple:
    """Whether a mesh is closed and convex, which decides the ``"auto"`` thickness mode.

    Parameters
    ----------
    mesh : trimesh.Trimesh

    Returns
    -------
    closed, convex : bool
        closed: watertight with consistent winding; convex: closed and convex (trimesh's test).
    """
    closed = bool(mesh.is_watertight and mesh.is_winding_consistent)
    return closed, bool(closed and mesh.is_convex)


def choose_mode(obj, requested: str) -> tuple:
    """``(mode, why)``: the thickness mode for ``obj`` given the option value.

    Parameters
    ----------
    obj : glfx.Object
    requested : str
        ``"auto"`` or one of :data:`MODES` (checked by the option, :data:`THICKNESS`).

    Returns
    -------
    mode : str
        One of :data:`MODES`.
    why : str
        The reason, in words, for the plan.
    """
    return _resolve(THICKNESS.check(requested), mesh_shape(obj.mesh))


def _resolve(requested, shape):
    """``choose_mode`` for an option value already checked, given ``mesh_shape``."""
    closed, convex = shape
    how = "closed, convex" if convex else "closed, non-convex" if closed else "open"
    if requested != "auto":
        return requested, f"thickness={requested!r} (mesh {how})"
    mode = "two-pass" if convex else "additive" if closed else "peel"
    return mode, f"auto: mesh {how} -> {mode}"


def camera_inside(scene, obj, shape=None) -> bool:
    """Whether the camera's eye is inside ``obj``: the thickness then starts at the eye.

    Parameters
    ----------
    scene : glfx.Scene
    obj : glfx.Object
    shape : (closed, convex), optional
        :func:`mesh_shape` of ``obj.mesh``, when already known.

    Returns
    -------
    bool
        Always False for an open mesh (inside is undefined there).
    """
    closed, convex = shape or mesh_shape(obj.mesh)
    if not closed:
        return False
    eye = np.append(np.asarray(scene.camera.eye, np.float64), 1.0)
    p = (np.linalg.inv(obj.transform) @ eye)[:3]
    m = obj.mesh
    if convex:
        return bool(np.all(np.einsum("ij,ij->i", m.face_normals, p - m.triangles[:, 0]) < 0.0))
    return bool(m.contains(p[None, :])[0])


def _warn_shape(index, mode, closed, requested):
    if closed:
        return
    if mode == "additive":
        msg = ("additive thickness needs a closed mesh: where the +-1 count does not sum to 0 the "
               "thickness is set to 0 (T = 1); use thickness='peel'")
    else:
        msg = (f"thickness={requested!r} uses {mode}: crossings are paired in order (front face "
               "enters, back face leaves) and unpaired ones are dropped, so where a face is missing "
               "the thickness is 0 (T = 1). Close the mesh for exact absorption")
    warnings.warn(f"object {index}: its mesh is open (not watertight); {msg}", UserWarning, stacklevel=4)


def thickness_pass(scene, index: int, mode: str = "auto", peel_layers: int = 4, warn: bool = True) -> Pass:
    """The ``thickness`` pass that fills ``thickness[index]`` for object ``index``.

    Parameters
    ----------
    scene : glfx.Scene
    index : int
        Object index, 0 <= index < len(scene.objects).
    mode : str, default "auto"
        ``"auto"`` or one of :data:`MODES`.
    peel_layers : int, default 4
        Layers K kept by ``peel`` and ``kbuffer``, 1..32.
    warn : bool, default True
        Warn when the mesh is open.
    """
    obj = scene.objects[index]
    shape = mesh_shape(obj.mesh)
    return _thickness_pass(scene, index, *_resolve(THICKNESS.check(mode), shape), int(PEEL_LAYERS.check(peel_layers)),
                           shape, mode if warn else None)


#: Resources each mode writes besides ``thickness[i]`` (what :func:`thickness_map` reads back).
AUX = {"two-pass": "thickness-front", "peel": "thickness-layers", "additive": "thickness-sum",
       "kbuffer": "thickness-kbuffer"}


def _thickness_pass(scene, index, resolved, why, k, shape, warn_for):
    obj = scene.objects[index]
    if warn_for is not None:
        _warn_shape(index, resolved, shape[0], warn_for)
    inside = camera_inside(scene, obj, shape)
    t_ref = float(np.linalg.norm(obj.centre() - np.asarray(scene.camera.eye, np.float64)))
    how = {"two-pass": "front then back faces, d = t_back - t_front",
           "peel": f"depth peeling, {k} layer(s), d = sum of (leave - enter) pairs",
           "additive": "one additive pass of signed distances, d = sum s (t - t_ref)",
           "kbuffer": f"k-buffer of the {k} nearest crossings in one pass (SSBO atomics)"}[resolved]
    defines = {f"THICKNESS_{resolved.upper().replace('-', '_')}": True}
    if resolved == "kbuffer":
        defines["KBUFFER_K"] = k
    if resolved == "peel":
        defines["PEEL_LAYERS"] = k
    far = scene.clip_planes()[1]
    return Pass(f"thickness[{index}]", "thickness",
                f"view-ray thickness of object {index} for Beer-Lambert: {how} ({why}"
                f"{', camera inside' if inside else ''})",
                object=index, defines=defines,
                params={"mode": resolved, "layers": k, "start_inside": float(inside), "t_ref": t_ref,
                        "epsilon": PEEL_EPSILON * far, "mirrored": bool(np.linalg.det(obj.transform[:3, :3]) < 0)},
                writes=(f"thickness[{index}]", f"{AUX[resolved]}[{index}]"))


@register_effect
class ThicknessEffect(Effect):
    """The path length inside absorbing glass; nothing at all for clear glass."""
    name = "thickness"
    order = 30
    options = (THICKNESS, PEEL_LAYERS)

    def applies(self, scene, index, obj, opts):
        # the other refraction modes follow the refracted path and know its length themselves
        return isinstance(obj.material, Glass) and obj.material.absorbs and opts["refraction"] == "single"

    def in_cube(self, scene, index, obj, opts):
        return False        # the view-ray thickness is the main camera's

    def unused_reason(self, option, scene, opts):
        """``thickness``/``peel_layers`` with an absorbing glass that another refraction mode draws."""
        if option not in ("thickness", "peel_layers") or dict.get(opts, "refraction") == "single":
            return None
        if any(isinstance(o.material, Glass) and o.material.absorbs for o in scene.objects):
            mode = dict.get(opts, "refraction")
            return (f"refraction={mode!r} absorbs along the path it marches or traces inside the glass "
                    "(Beer-Lambert over that path's length), so it needs no view-ray thickness map; the "
                    "thickness modes serve refraction='single'")
        return None

    def plan_object(self, scene, index, obj, opts):
        """The mode is resolved once per object (``auto``: from the mesh's shape), for the define
        of the surface program and the pass together."""
        shape = mesh_shape(obj.mesh)
        resolved, why = _resolve(opts["thickness"], shape)
        p = _thickness_pass(scene, index, resolved, why, opts["peel_layers"], shape, opts["thickness"])
        return ObjectPart({f"THICKNESS_{resolved.upper().replace('-', '_')}": True},
                          {"textures": {"u_thickness": f"thickness[{index}]"}}, [p])


# ----------------------------------------------------------------------------- GL helpers

@contextlib.contextmanager
def _raster(frame, p, depth_func=None, cull=None, blend=False):
    """GL state for one geometry pass; restores moderngl's defaults afterwards."""
    ctx = frame.ctx
    ctx.viewport = (0, 0, frame.width, frame.height)
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
    ctx.front_face = "cw" if p.params.get("mirrored") else "ccw"
    if depth_func is not None:
        ctx.enable(ctx.DEPTH_TEST)
        ctx.depth_func = depth_func
    if cull is not None:
        ctx.enable(ctx.CULL_FACE)
        ctx.cull_face = cull
    if blend:
        ctx.enable(ctx.BLEND)
        ctx.blend_func = ctx.ADDITIVE_BLENDING
    try:
        yield
    finally:
        ctx.depth_func = "<"
        ctx.cull_face = "back"
        ctx.front_face = "ccw"
        ctx.blend_func = ctx.DEFAULT_BLENDING
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)


def _draw_object(frame, p, prog, **uniforms):
    frame.set_uniforms(prog, **object_uniforms(frame, p.object), **uniforms)
    frame.mesh(p.object).vao(frame.ctx, prog).render(frame.ctx.TRIANGLES)


def _geometry_program(frame, fragment, defines=None):
    return frame.program("programs/thickness.vert", f"programs/{fragment}", defines=defines or {})


def _full_screen(frame, p, fragment, textures, defines=None, **uniforms):
    """Full-screen pass into ``thickness[i]`` (RG32F: R thickness, G a per-pixel count)."""
    out = frame.target(f"thickness[{p.object}]", components=2, depth=False)
    out["fbo"].use()
    frame.ctx.viewport = (0, 0, frame.width, frame.height)
    frame.ctx.disable(frame.ctx.DEPTH_TEST | frame.ctx.CULL_FACE | frame.ctx.BLEND)
    prog = frame.program("programs/fullscreen.vert", f"programs/{fragment}", defines=defines or {})
    for unit, (name, tex) in enumerate(textures.items()):
        tex.use(unit)
        prog[name].value = unit
    frame.set_uniforms(prog, **uniforms)
    fullscreen(frame, prog)
    frame.res[f"thickness[{p.object}]"] = out
    return out


class _Layers:
    """K cached peel-layer targets (one cache entry, released together)."""

    def __init__(self, ctx, size, k):
        self.targets = []
        for _ in range(k):
            tex = ctx.texture(size, 1, dtype="f4")
            tex.filter = (ctx.NEAREST, ctx.NEAREST)
            dep = ctx.depth_texture(size)
            dep.compare_func = ""
            self.targets.append({"tex": tex, "depth": dep, "fbo": ctx.framebuffer([tex], dep)})

    def release(self):
        for t in self.targets:
            for o in t.values():
                o.release()


class _KBuffer:
    """The k-buffer's storage buffers: K uint slots and one fragment count per pixel."""

    def __init__(self, ctx, width, height, k):
        self.shape = (height, width, k)
        self.slots = ctx.buffer(reserve=width * height * k * 4)
        self.count = ctx.buffer(reserve=width * height * 4)

    def read_back(self, frame):
        """The slots' keys, (H, W, K) uint32, row 0 at the top (:meth:`glfx.renderer.Frame.read`)."""
        return np.ascontiguousarray(np.frombuffer(self.slots.read(), np.uint32).reshape(self.shape)[::-1])

    def clear(self):
        self.slots.clear(chunk=b"\xff\xff\xff\xff")
        self.count.clear()

    def release(self):
        self.slots.release()
        self.count.release()


# ----------------------------------------------------------------------------- executors

def _two_pass(frame, p):
    i = p.object
    front = frame.target(f"thickness-front[{i}]", components=1)
    front["fbo"].use()
    front["fbo"].clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    with _raster(frame, p, depth_func="<", cull="back"):
        _draw_object(frame, p, _geometry_program(frame, "thickness_front.frag"))
    out = frame.target(f"thickness[{i}]", components=2)
    out["fbo"].use()
    out["fbo"].clear(0.0, 0.0, 0.0, 0.0, depth=0.0)
    prog = _geometry_program(frame, "thickness_back.frag")
    with _raster(frame, p, depth_func=">", cull="front"):
        front["tex"].use(0)
        if "u_front" in prog:                    # a (student's) two_pass_thickness may ignore t_front
            prog["u_front"].value = 0
        _draw_object(frame, p, prog, u_start_inside=p.params["start_inside"])
    frame.res[f"thickness-front[{i}]"] = front
    frame.res[f"thickness[{i}]"] = out


def _peel(frame, p):
    i, k = p.object, p.params["layers"]
    layers = frame.cache.get(("thickness-peel", i, frame.width, frame.height, k),
                             lambda: _Layers(frame.ctx, (frame.width, frame.height), k)).targets
    for n, layer in enumerate(layers):
        layer["fbo"].use()
        layer["fbo"].clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        prog = _geometry_program(frame, "thickness_peel.frag", {"PEEL_FIRST_LAYER": True} if n == 0 else {})
        with _raster(frame, p, depth_func="<"):
            if n > 0:
                layers[n - 1]["tex"].use(0)
                prog["u_previous"].value = 0
            _draw_object(frame, p, prog, u_peel_epsilon=p.params["epsilon"])
    frame.res[f"thickness-layers[{i}]"] = layers
    out = frame.target(f"thickness[{i}]", components=2, depth=False)
    from .. import context
    units = int(context.limits(frame.ctx)["GL_MAX_TEXTURE_IMAGE_UNITS"])
    if units < 2:
        context.check_limit(frame.ctx, "GL_MAX_TEXTURE_IMAGE_UNITS", 2, "the depth-peeling resolve")
    chunk = k if k <= units else units - 1      # one unit is left for the state of the walk so far
    previous = None
    for j, start in enumerate(range(0, k, chunk)):
        part = layers[start:start + chunk]
        last = start + chunk >= k
        dest = out if last else frame.target(f"thickness-peel-state[{i}]{j % 2}", components=4, depth=False)
        defines = {"PEEL_LAYERS": len(part), "PEEL_CHUNK_IN": previous is not None, "PEEL_CHUNK_OUT": not last}
        dest["fbo"].use()
        prog = frame.program("programs/fullscreen.vert", "programs/thickness_peel_resolve.frag", defines=defines)
        for n, layer in enumerate(part):
            layer["tex"].use(n)
        prog["u_layers"].write(np.arange(len(part), dtype="i4").tobytes())
        if previous is not None:
            previous["tex"].use(len(part))
            prog["u_state"].value = len(part)
        frame.ctx.viewport = (0, 0, frame.width, frame.height)
        frame.set_uniforms(prog, u_start_inside=p.params["start_inside"])
        fullscreen(frame, prog)
        previous = dest
    frame.res[f"thickness[{i}]"] = out


def _additive(frame, p):
    i = p.object
    acc = frame.target(f"thickness-sum[{i}]", components=2, depth=False)
    acc["fbo"].use()
    acc["fbo"].clear(0.0, 0.0, 0.0, 0.0)
    with _raster(frame, p, blend=True):
        _draw_object(frame, p, _geometry_program(frame, "thickness_additive.frag"), u_t_ref=p.params["t_ref"])
    frame.res[f"thickness-sum[{i}]"] = acc
    _full_screen(frame, p, "thickness_additive_resolve.frag", {"u_sum": acc["tex"]},
             u_t_ref=p.params["t_ref"], u_start_inside=p.params["start_inside"])


def _kbuffer(frame, p):
    i, k = p.object, p.params["layers"]
    frame.check_storage(f"the k-buffer of {frame.width}x{frame.height} pixels x {k} layers",
                        frame.width * frame.height * k * 4,
                        "lower peel_layers or the image size, or use thickness='peel' (one texture per layer)")
    kb = frame.cache.get(("thickness-kbuffer", frame.width, frame.height, k),
                         lambda: _KBuffer(frame.ctx, frame.width, frame.height, k))
    kb.clear()
    kb.slots.bind_to_storage_buffer(0)
    kb.count.bind_to_storage_buffer(1)
    out = frame.target(f"thickness[{i}]", components=2, depth=False)
    out["fbo"].use()
    defines = {"KBUFFER_K": k}
    with _raster(frame, p):
        _draw_object(frame, p, _geometry_program(frame, "thickness_kbuffer.frag", defines))
    frame.ctx.memory_barrier()
    _full_screen(frame, p, "thickness_kbuffer_resolve.frag", {}, defines, u_start_inside=p.params["start_inside"])
    frame.res[f"thickness-kbuffer[{i}]"] = kb


RUNNERS = {"two-pass": _two_pass, "peel": _peel, "additive": _additive, "kbuffer": _kbuffer}


@executor("thickness")
def run_thickness(frame, p):
    """Fill ``frame.res["thickness[i]"]`` (R: thickness, world units) by ``p.params["mode"]``."""
    RUNNERS[p.params["mode"]](frame, p)


# ----------------------------------------------------------------------------- thickness maps

@dataclass
class ThicknessMap:
    """A thickness pass read back to numpy (rows from the top, as images).

    Attributes
    ----------
    thickness : ndarray (H, W) float32
        Path length along each pixel's view ray, world units, >= 0.
    layers : ndarray (L, H, W) float32
        Distance of each captured crossing, world units; NaN where a layer is empty.
        two-pass: [nearest front face, farthest back face]; peel and kbuffer: K layers in
        order; additive: none (L = 0).
    facing : ndarray (L, H, W) int8
        -1 front face (entering), +1 back face (leaving), 0 empty.
    count : ndarray (H, W) float32
        Per pixel: layers found (peel), fragments seen (kbuffer: > K means layers were lost),
        the +-1 sum (additive: 0 for a closed mesh), or the number of faces drawn (two-pass).
    mode : str
        The mode that ran (``"auto"`` resolved).
    start_inside : bool
        Whether the camera was inside the object.
    """
    thickness: np.ndarray
    layers: np.ndarray
    facing: np.ndarray
    count: np.ndarray
    mode: str
    start_inside: bool


def _layers_from_crossings(c):
    c = np.asarray(c, np.float64)
    t = np.where(c == 0.0, np.nan, np.abs(c)).astype(np.float32)
    return t, np.sign(c).astype(np.int8)


def _crossings(maps, p):
    """(L, H, W) signed crossings the pass captured: two-pass 2, peel and kbuffer K, additive none."""
    i, mode = p.object, p.params["mode"]
    out = maps[f"thickness[{i}]"]
    if mode == "two-pass":
        return np.stack([-maps[f"thickness-front[{i}]"][..., 0], out[..., 1]])
    if mode == "peel":
        return maps[f"thickness-layers[{i}]"][..., 0]
    if mode == "kbuffer":
        from ..thickness import kbuffer_crossing
        return np.moveaxis(kbuffer_crossing(maps[f"thickness-kbuffer[{i}]"]), -1, 0)
    return np.zeros((0,) + out.shape[:2])


def _readback(maps, p, with_layers=True):
    out = maps[f"thickness[{p.object}]"]
    two_pass = p.params["mode"] == "two-pass"
    crossings = _crossings(maps, p) if with_layers or two_pass else np.zeros((0,) + out.shape[:2])
    count = np.sum(crossings != 0, axis=0) if two_pass else out[..., 1]
    if not with_layers:
        crossings = np.zeros((0,) + out.shape[:2])
    layers, facing = _layers_from_crossings(crossings)
    return ThicknessMap(out[..., 0].copy(), layers, facing, np.asarray(count, np.float32), p.params["mode"],
                        bool(p.params["start_inside"]))


def thickness_map(scene, index=0, width=128, height=128, mode="auto", peel_layers=4, *, with_layers=True,
                  ctx=None) -> ThicknessMap:
    """Run one object's thickness pass and read it back: for lessons, tests and the bench.

    Works for any object, absorbing or not (the pass a render would add for absorbing glass).

    Parameters
    ----------
    scene : glfx.Scene
    index : int, default 0
        Object index, 0 <= index < len(scene.objects).
    width, height : int, default 128
        Pixels, > 0.
    mode : str, default "auto"
        ``"auto"``, ``"two-pass"``, ``"peel"``, ``"additive"`` or ``"kbuffer"``.
    peel_layers : int, default 4
        K for ``peel`` and ``kbuffer``, 1..32.
    with_layers : bool, default True
        Also read back every layer (``False``: only the thickness, as a render would use it;
        ``.layers`` is then empty).
    ctx : moderngl.Context, optional
        Defaults to glfx's context.

    Returns
    -------
    ThicknessMap
        ``.thickness`` (H, W) float32 and the per-layer distances ``.layers``.
    """
    from ..renderer import default_renderer
    if not 0 <= int(index) < len(scene.objects):
        raise ValueError(f"object index {index} out of range: the scene has {len(scene.objects)} object(s)")
    opts = normalise_options({"thickness": mode, "peel_layers": peel_layers})
    p = thickness_pass(scene, int(index), opts["thickness"], opts["peel_layers"])
    read = p.writes if with_layers or p.params["mode"] == "two-pass" else p.writes[:1]
    maps = default_renderer(ctx).run(Plan([p], opts, scene), width, height, read=read)
    return _readback(maps, p, with_layers)


def raycast_thickness_map(scene, index=0, width=128, height=128) -> np.ndarray:
    """The exact view-ray thickness of object ``index`` (float64 ray casting, the oracle).

    Parameters
    ----------
    scene : glfx.Scene
    index : int, default 0
        Object index.
    width, height : int, default 128
        Pixels, > 0.

    Returns
    -------
    ndarray (H, W) float64
        World units; counts the segment from the eye when the camera is inside.
    """
    from ..reference import thickness_image
    obj = scene.objects[index]
    cam = scene.camera
    return thickness_image(obj.mesh, cam.eye, cam.target, cam.up, cam.fov_y, width, height, obj.transform)


def _given_map(index, image):
    a = np.asarray(image, np.float64)
    if a.ndim != 2 or not np.all(np.isfinite(a)) or np.any(a < 0):
        raise ValueError(f"thickness for object {index} must be a finite (H, W) array >= 0 (world units); "
                         f"got shape {a.shape}")
    return a.astype(np.float32)


def render_with_thickness(scene, thickness: dict, width=256, height=256, *, ctx=None, **options) -> np.ndarray:
    """Render ``scene`` with the thickness of some objects given, not computed (e.g. the oracle).

    Everything else runs as :func:`glfx.render` with ``options`` would, so comparing the result
    with a normal render isolates the thickness approximation.

    Parameters
    ----------
    scene : glfx.Scene
    thickness : dict of int -> ndarray (H, W)
        Object index to its view-ray thickness map, world units, >= 0, rows from the top.
        Each object must be absorbing glass (only those use a thickness).
    width, height : int, default 256
        Pixels; the maps must have this size.
    ctx : moderngl.Context, optional
    **options
        Render options, as for :func:`glfx.render`.

    Returns
    -------
    ndarray (H, W, 3) float32
        Linear RGB.
    """
    from ..planner import plan as make_plan
    from ..renderer import default_renderer
    p = make_plan(scene, **options)
    given = {int(i): _given_map(i, img) for i, img in thickness.items()}
    uses = {ps.object for ps in p.passes if ps.kind == "thickness"}
    unused = sorted(set(given) - uses)
    if unused:
        raise ValueError(f"object(s) {unused} do not absorb (or do not exist), so no thickness is used for them")
    p = p.with_passes([Pass(ps.name, "upload", f"thickness of object {ps.object} given by the caller (a reference)",
                            object=ps.object, params={"image": given[ps.object], "what": f"given thickness for object "
                                                      f"{ps.object}"}, writes=ps.writes[:1])
                       if ps.kind == "thickness" and ps.object in given else ps for ps in p.passes])
    return default_renderer(ctx).render(scene, width, height, plan=p)
