"""Image-space multiple refraction: back- and front-face layers, Wyman's precompute, the exit probe.

Slide "Multiple Refractions" (PHYSICS.md section 6). Three rungs between the single interface and
the traced reference share one idea: the glass object's far side is rasterised into a layer per
pixel, so the refracted ray can find its second interface in image space.

=================  ===========================  ==============================================
``refraction=``    passes before the surface    the second interface
=================  ===========================  ==============================================
``wyman``          back faces, ``d_N`` (once)   P2 = P1 + d~ T1 (Wyman 2005), normal at P2's pixel
``two-interface``  back faces                   march T1 against the back layer (Oliveira &
                                                Brauwers 2007), ``march_steps`` linear steps
``davis-wyman``    back faces, front faces      the same against both layers, and on total
                                                internal reflection reflect and march again,
                                                up to ``tir_bounces`` times (Davis & Wyman 2007)
=================  ===========================  ==============================================

A layer (resource ``backfaces[i]`` / ``frontfaces[i]``) is an RGBA32F target holding the nearest
back (front) face's outward world normal and its distance from the eye along the pixel ray
(w = 0 where the object is absent). Where an exit point lands off-screen or outside the layer's
mask, the single interface stands in and the pixel is flagged: the surface pass writes alpha 0
into the colour target (:func:`coverage`). These modes know the refracted path, so the
thickness passes (``refraction="single"`` only) are not planned.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .. import context
from ..materials import Glass
from ..planner import Effect, Option, Pass, register_effect
from ..planner import plan as make_plan
from ..renderer import default_renderer, executor
from .envmap import bind_env
from .surface import bind_textures, object_uniforms

REFRACTION = Option("refraction", "single", ("single", "wyman", "two-interface", "davis-wyman", "layered", "traced"),
                    doc="how many interfaces the refracted ray crosses and how")
MARCH_STEPS = Option("march_steps", 32, low=1, high=1024, kind=int, doc="linear steps of the image-space ray march")
TIR_BOUNCES = Option("tir_bounces", 2, low=0, high=16, kind=int,
                     doc="total internal reflections followed (Davis & Wyman)")
IMAGE_SPACE_MODES = ("wyman", "two-interface", "davis-wyman")
MARCH_REFINE = 8
"""Bisection steps after the linear march: the exit is found to 1/256 of a step."""


# ----------------------------------------------------------------------------- geometry on the CPU

def normal_distances(mesh) -> np.ndarray:
    """Wyman's ``d_N`` in float64 (the twin of :func:`gpu_normal_distances`, seconds per mesh).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The mesh as drawn (vertex normals outward), object space.

    Returns
    -------
    ndarray, shape (V,), float64
        World units of ``mesh``; 0 where the ray along ``-N`` meets nothing (an open mesh).
    """
    from ..reference.multiple_refraction import first_hits
    v = np.asarray(mesh.vertices, np.float64)
    n = np.asarray(mesh.vertex_normals, np.float64)
    n = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    scale = float(np.ptp(v, axis=0).max()) or 1.0
    eps = 1e-6 * scale
    hit, _, t = first_hits(mesh, v - eps * n, -n)
    return np.where(hit, t + eps, 0.0)


def gpu_normal_distances(ctx, gpu_mesh) -> np.ndarray:
    """Wyman's ``d_N`` for the vertices of ``gpu_mesh.shaded``, ray cast on the GPU through the
    tracer's BVH (``programs/normal_distance.vert``, transform feedback): milliseconds, float32.

    Parameters
    ----------
    ctx : moderngl.Context
    gpu_mesh : glfx.renderer.GpuMesh

    Returns
    -------
    ndarray, shape (V,), float32
        Object units; 0 where the ray along ``-N`` meets nothing.
    """
    import moderngl

    from .. import context, shaderlib
    from .multiple_refraction_traced import bind_bvh, bvh_buffers, pack_scene
    m = gpu_mesh.shaded
    tri = np.asarray(m.triangles, np.float64)
    nodes, tris, _ = pack_scene(tri, np.zeros_like(tri), np.zeros(len(tri), np.int64))
    scale = float(np.ptp(m.vertices, axis=0).max()) or 1.0
    bvh = bvh_buffers(ctx, nodes, tris, f"Wyman's d_N of a {len(tri)}-triangle mesh", "use a coarser mesh")
    bufs = list(bvh.values())
    try:
        bind_bvh(bvh)
        if context.limits(ctx)["GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS"] < 2:
            # GL 4.3 guarantees no storage buffers in vertex shaders: the same ray cast in a compute shader
            return _compute_normal_distances(ctx, m, 1e-5 * scale)
        prog = shaderlib.program(ctx, "programs/normal_distance.vert", varyings=("out_distance",))
        prog["u_epsilon"].value = 1e-5 * scale
        out = ctx.buffer(reserve=4 * len(m.vertices))
        vao = ctx.vertex_array(prog, [(gpu_mesh.vbo, "3f 3f", "in_position", "in_normal")])
        fbo = ctx.simple_framebuffer((1, 1))   # surfaceless EGL: draws need some framebuffer bound
        bufs += [out, vao, fbo]
        fbo.use()
        vao.transform(out, mode=moderngl.POINTS, vertices=len(m.vertices))
        return np.frombuffer(out.read(), np.float32).copy()
    finally:
        for o in bufs:
            o.release()


def _compute_normal_distances(ctx, m, epsilon) -> np.ndarray:
    """:func:`gpu_normal_distances` in a compute shader (programs/normal_distance.comp), for drivers
    whose GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS is below the two buffers the vertex version reads
    (bound by the caller)."""
    from .. import context, shaderlib
    n = len(m.vertices)
    context.check_limit(ctx, "GL_MAX_COMPUTE_WORK_GROUP_COUNT", (n + 63) // 64,
                        f"Wyman's d_N of {n} vertices (work groups of 64)", "use a coarser mesh")
    verts = np.zeros((n, 2, 4), np.float32)
    verts[:, 0, :3] = np.asarray(m.vertices, np.float32)
    verts[:, 1, :3] = np.asarray(m.vertex_normals, np.float32)
    cs = shaderlib.compute(ctx, "programs/normal_distance.comp")
    bufs = [ctx.buffer(verts.tobytes()), ctx.buffer(reserve=4 * n)]
    try:
        bufs[0].bind_to_storage_buffer(0)
        bufs[1].bind_to_storage_buffer(2)
        cs["u_count"].value, cs["u_epsilon"].value = n, float(epsilon)
        cs.run((n + 63) // 64)
        context.read_barrier(ctx)
        return np.frombuffer(bufs[1].read(), np.float32).copy()
    finally:
        for b in bufs:
            b.release()


def march_length(obj) -> float:
    """The longest straight path inside ``obj``: its bounding-sphere diameter, world units."""
    v = obj.world_vertices()
    c = (v.min(0) + v.max(0)) / 2
    return float(2.0 * np.linalg.norm(v - c, axis=1).max())


# ----------------------------------------------------------------------------- the effect

def layer_pass(scene, index: int, layer: str) -> Pass:
    """The pass that rasterises object ``index``'s nearest ``"back"`` or ``"front"`` faces."""
    if layer not in ("back", "front"):
        raise ValueError(f"layer must be 'back' or 'front'; got {layer!r}")
    name = f"{layer}faces[{index}]"
    mirrored = bool(np.linalg.det(scene.objects[index].transform[:3, :3]) < 0)
    return Pass(name, "heightfield",
                f"object {index}'s nearest {layer} faces: outward normal + eye distance (RGBA32F)",
                object=index, params={"layer": layer, "mirrored": mirrored}, writes=(name,))


@register_effect
class MultipleRefractionEffect(Effect):
    """How many interfaces glass refracts at (``REFRACTION_*``), and for the image-space modes
    (Wyman, Oliveira & Brauwers, Davis & Wyman) the second interface's layers."""
    name = "multiple_refraction"
    order = 40
    options = (REFRACTION, MARCH_STEPS, TIR_BOUNCES)

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass)

    def defines(self, scene, index, obj, opts):
        mode = opts["refraction"]
        d = {f"REFRACTION_{mode.upper().replace('-', '_')}": True}
        if mode in ("two-interface", "davis-wyman"):
            d.update(MARCH_STEPS=opts["march_steps"], MARCH_REFINE=MARCH_REFINE)
        if mode == "davis-wyman":
            d.update(HEIGHTFIELD_FRONT=True, TIR_BOUNCES=opts["tir_bounces"])
        return d

    def params(self, scene, index, obj, opts):
        if opts["refraction"] not in IMAGE_SPACE_MODES:
            return {}
        textures = {"u_backfaces": f"backfaces[{index}]"}
        if opts["refraction"] == "davis-wyman":
            textures["u_frontfaces"] = f"frontfaces[{index}]"
        return {"textures": textures, "u_march_length": march_length(obj)}

    def in_cube(self, scene, index, obj, opts):
        # another object's cube map has no layers of this one, and no tracer of its own
        return True if opts["refraction"] == "single" else {"refraction": "single"}

    def object_passes(self, scene, index, obj, opts):
        if opts["refraction"] not in IMAGE_SPACE_MODES:
            return []
        passes = [layer_pass(scene, index, "back")]
        if opts["refraction"] == "davis-wyman":
            passes.append(layer_pass(scene, index, "front"))
        if opts["refraction"] == "wyman":
            passes.append(Pass(f"normal-distance[{index}]", "normal-distance",
                               f"Wyman's d_N for object {index}'s vertices: ray cast along -N (once per mesh)",
                               object=index, writes=(f"normal-distance[{index}]",)))
        return passes


# ----------------------------------------------------------------------------- executors

@executor("heightfield")
def run_heightfield(frame, p):
    ctx = frame.ctx
    name = p.writes[0]
    target = frame.target(name, components=4, dtype="f4", depth=True)
    target["fbo"].use()
    ctx.viewport = (0, 0, frame.width, frame.height)
    target["fbo"].clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    ctx.disable(ctx.BLEND)
    ctx.enable(ctx.DEPTH_TEST | ctx.CULL_FACE)
    ctx.front_face = "cw" if p.params.get("mirrored") else "ccw"
    ctx.cull_face = "front" if p.params["layer"] == "back" else "back"
    try:
        prog = frame.program("programs/surface.vert", "programs/heightfield.frag",
                             defines={"SHADING_FRAGMENT": True})
        frame.set_uniforms(prog, **object_uniforms(frame, p.object))
        frame.mesh(p.object).vao(ctx, prog).render(ctx.TRIANGLES)
    finally:
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE)
        ctx.cull_face = "back"
        ctx.front_face = "ccw"
    frame.res[name] = target


@executor("normal-distance")
def run_normal_distance(frame, p):
    gm = frame.mesh(p.object)
    gm.attribute(frame.ctx, "in_normal_distance", lambda shaded: gpu_normal_distances(frame.ctx, gm))


# ----------------------------------------------------------------------------- flags and the probe

def coverage(renderer=None) -> np.ndarray:
    """Where the last render's image-space exits were found: (H, W) float32, row 0 at the top.

    1 where the mode found the second interface (and on everything that is not glass), 0 where
    the exit point was off-screen or outside the back-face mask and the single interface stood in.

    Parameters
    ----------
    renderer : glfx.renderer.Renderer, optional
        Defaults to the default context's renderer (the one :func:`glfx.render` uses).
    """
    frame = _last_frame(renderer, "color", "coverage() reads the last render's colour target: render something first")
    return frame.read("color")[..., 3].copy()


def _last_frame(renderer, name, why):
    r = renderer or default_renderer()
    frame = r.last_frame
    if frame is None or name not in frame.res:
        raise ValueError(why)
    return frame


def read_layer(name: str = "backfaces[0]", renderer=None) -> dict:
    """A back- or front-face layer of the last render, for looking at.

    Parameters
    ----------
    name : str, default "backfaces[0]"
        ``"backfaces[i]"`` or ``"frontfaces[i]"``; the last render must have planned it.
    renderer : glfx.renderer.Renderer, optional
        Defaults to the default context's renderer.

    Returns
    -------
    dict
        ``normal`` (H, W, 3) float32 outward unit normals, ``distance`` (H, W) float32 from the
        eye along the pixel ray, ``mask`` (H, W) bool where the layer has a face. Row 0 at the top.
    """
    r = renderer or default_renderer()
    frame = r.last_frame
    if frame is None or name not in frame.res:
        have = sorted(k for k in (frame.res if frame else {}) if "faces[" in k)
        raise ValueError(f"the last render has no layer {name!r} (it has {have or 'none'}); render with "
                         "refraction='wyman', 'two-interface' or 'davis-wyman' first")
    with context.use(r.ctx):
        a = frame.read(name)
    mask = a[..., 3] > 0
    return {"normal": np.where(mask[..., None], a[..., :3], 0.0).astype(np.float32),
            "distance": np.where(mask, a[..., 3], 0.0).astype(np.float32), "mask": mask}


def refraction_exits(scene, width: int = 128, height: int = 128, *, ctx=None, **options) -> dict:
    """Where each pixel's refracted light leaves the glass, as a refraction mode computes it.

    The plan for ``options`` runs as for :func:`glfx.render`, except that every glass object's
    surface pass is replaced by a probe that follows the refracted ray of the first dispersion
    sample along its strongest branch (the same chunk code as the render).

    Parameters
    ----------
    scene : Scene
    width, height : int, default 128
        Pixels, > 0.
    ctx : moderngl.Context, optional
    **options
        Render options (``refraction``, ``march_steps``, ``tir_bounces``, ``trace_depth``, ...).

    Returns
    -------
    dict
        ``direction`` (H, W, 3) float32 unit exit direction (the reflection where the ray is
        totally reflected at entry); ``path_length`` (H, W) float32 world units inside glass;
        ``covered`` (H, W) bool, False where an image-space exit fell back to the single
        interface; ``glass`` (H, W) bool, pixels showing glass; ``tir`` (H, W) bool, total
        internal reflection at the first interface. Row 0 is the top.
    """
    plan = make_plan(scene, **options)
    probes, first = [], True
    for ps in plan.passes:
        if ps.kind != "surface":
            probes.append(ps)
        elif isinstance(scene.objects[ps.object].material, Glass):
            probes.append(replace(ps, name=f"refraction-probe[{ps.object}]", kind="refraction-probe",
                                  reason=f"where object {ps.object}'s refracted light leaves it",
                                  params={**ps.params, "clear": first}, writes=PROBE_OUTPUTS))
            first = False
    out = default_renderer(ctx).run(plan.with_passes(probes), width, height, read=PROBE_OUTPUTS) if not first else {}
    if first:                             # no glass: nothing to probe
        a = b = np.zeros((height, width, 4), np.float32)
    else:
        a, b = out["refraction-exit"], out["refraction-flags"]
    glass = b[..., 1] > 0.5
    return {"direction": np.ascontiguousarray(a[..., :3]), "path_length": np.ascontiguousarray(a[..., 3]),
            "covered": ~glass | (b[..., 0] > 0.5), "glass": glass, "tir": glass & (b[..., 2] > 0.5)}


PROBE_OUTPUTS = ("refraction-exit", "refraction-flags")


@executor("refraction-probe")
def run_refraction_probe(frame, p):
    """Draw one glass object with programs/refraction_probe.frag into the probe's two targets
    (exit direction and path length; flags), cleared by the first probe of the plan."""
    c, w, h = frame.ctx, frame.width, frame.height

    def build():
        exit_tex, flags_tex = (c.texture((w, h), 4, dtype="f4") for _ in range(2))
        depth = c.depth_texture((w, h))
        return {"fbo": c.framebuffer([exit_tex, flags_tex], depth), "exit": exit_tex, "flags": flags_tex,
                "depth": depth}
    t = frame.cache.get(("target", frame.prefix + "refraction-probe", w, h), build)
    t["fbo"].use()
    c.viewport = (0, 0, w, h)
    if p.params.get("clear"):
        t["fbo"].clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    c.enable(c.DEPTH_TEST)
    c.disable(c.CULL_FACE | c.BLEND)
    prog = frame.program("programs/surface.vert", "programs/refraction_probe.frag", defines=p.defines)
    bind_env(frame, prog)
    bind_textures(frame, prog, p.params.get("textures", {}))
    uniforms = {k: v for k, v in p.params.items() if k.startswith("u_")}
    frame.set_uniforms(prog, **object_uniforms(frame, p.object), **uniforms)
    frame.mesh(p.object).vao(frame.ctx, prog).render(frame.ctx.TRIANGLES)
    c.disable(c.DEPTH_TEST)
    frame.res["refraction-exit"], frame.res["refraction-flags"] = t["exit"], t["flags"]
