"""Surface shading of each object: the surface pass, and the material every object has.

:class:`MaterialEffect` chooses the object's ``MATERIAL_*`` (and ``SHADING_FRAGMENT`` for the
opaque ones). The slides' effects add the rest, each in its own module: refraction
(``SHADING_*``, ``u_ior_outside``), fresnel (``FRESNEL_*``), dispersion (``DISPERSION_*``,
``NUM_SAMPLES``), absorption (``USE_ABSORPTION``), multiple_refraction (``REFRACTION_*``),
thickness, sss, caustics, envmap. :func:`run_surface` draws the object with them.
"""
from __future__ import annotations

import numpy as np

from ..materials import Diffuse, Glass, Mirror
from ..planner import Effect, register_effect
from ..renderer import executor
from .envmap import bind_env


@register_effect
class MaterialEffect(Effect):
    """What every object needs: its material (subclasses shade as their base class)."""
    name = "material"
    order = 10

    def applies(self, scene, index, obj, opts):
        return True

    def defines(self, scene, index, obj, opts):
        m = obj.material
        base = next((c for c in (Glass, Mirror, Diffuse) if isinstance(m, c)), type(m))
        d = {f"MATERIAL_{base.__name__.upper()}": True}
        if not isinstance(m, Glass):
            d["SHADING_FRAGMENT"] = True
        return d

    def params(self, scene, index, obj, opts):
        m = obj.material
        return {"u_color": m.color} if isinstance(m, (Mirror, Diffuse)) else {}


def bind_textures(frame, prog, textures: dict, first_unit=1):
    """Bind frame resources to sampler uniforms: ``{"u_thickness": "thickness[0]"}``."""
    unit = first_unit
    for uniform, res in textures.items():
        if uniform not in prog:
            continue
        r = frame.res[res]
        tex = r["tex"] if isinstance(r, dict) else r
        tex.use(unit)
        prog[uniform].value = unit
        unit += 1
    return unit


def object_uniforms(frame, index):
    obj = frame.scene.objects[index]
    m = obj.transform
    nm = np.linalg.inv(m[:3, :3]).T
    return {"u_model": m, "u_normal_matrix": nm}


@executor("surface")
def run_surface(frame, p):
    ctx = frame.ctx
    color = frame.res["color"]
    color["fbo"].use()
    ctx.viewport = (0, 0, frame.width, frame.height)
    ctx.enable(ctx.DEPTH_TEST)
    ctx.disable(ctx.CULL_FACE | ctx.BLEND)
    prog = frame.program("programs/surface.vert", "programs/surface.frag", defines=p.defines)
    bind_env(frame, prog, resource=p.params.get("env_resource", "env"))   # a dynamic cube map, if planned
    bind_textures(frame, prog, p.params.get("textures", {}))
    uniforms = {k: v for k, v in p.params.items() if k.startswith("u_")}
    frame.set_uniforms(prog, **object_uniforms(frame, p.object), **uniforms)
    gm = frame.mesh(p.object)
    # a mirroring transform reverses the winding: keep gl_FrontFacing meaning "outside"
    mirrored = np.linalg.det(frame.scene.objects[p.object].transform[:3, :3]) < 0
    ctx.front_face = "cw" if mirrored else "ccw"
    if p.params.get("cull_back"):
        ctx.enable(ctx.CULL_FACE)
    try:
        if p.params.get("depth_prepass"):
            depth = frame.program("programs/surface.vert", "programs/depth_only.frag")
            frame.set_uniforms(depth, **object_uniforms(frame, p.object))
            color["fbo"].color_mask = (False, False, False, False)
            try:
                gm.vao(ctx, depth).render(ctx.TRIANGLES)
            finally:
                color["fbo"].color_mask = (True, True, True, True)
            ctx.depth_func = "<="
        gm.vao(ctx, prog).render(ctx.TRIANGLES)
    finally:
        ctx.front_face = "ccw"
        ctx.depth_func = "<"
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE)


# ----------------------------------------------------------------------------- nearest fragment only

CULL_BACK = True
"""Cull the back faces of a surface pass that asks for :func:`nearest_only` where :func:`culled` allows."""
DEPTH_PREPASS = True
"""Elsewhere draw the object's depth alone before its surface pass, so that an expensive shader
(the layered march, the tracer) runs once per pixel, for the nearest fragment, not for every
fragment that arrives before its occluder."""


def culled(scene, index) -> bool:
    """Whether object ``index``'s back faces may be culled in its surface pass when only the nearest
    fragment is shaded: for a closed (watertight) mesh with the eye outside its bounding box the
    nearest is never a back face."""
    o = scene.objects[index]
    lo, hi = o.bounds()
    eye = np.asarray(scene.camera.eye, np.float64)
    return bool(o.mesh.is_watertight) and not bool(np.all((eye >= lo) & (eye <= hi)))


def nearest_only(scene, index, self_hiding: bool = False) -> dict:
    """Surface-pass params that shade only each pixel's nearest fragment of object ``index``, for a
    shader that sees the surfaces behind by itself (the layered march, the tracer): back faces culled
    where :func:`culled` allows (measured faster than a pre-pass: layered sphere_capsule 52 against
    62 ms), else a depth-only pre-pass. ``self_hiding``: the pre-pass as well, for a shader so
    expensive that front faces hidden by the object's own front faces (the knot's strands) must not
    run it either (traced knot, depth 4 pruned 0.2: 724 ms with neither, 424 culled, 380 pre-pass)."""
    cull = CULL_BACK and culled(scene, index)
    return {"cull_back": cull, "depth_prepass": DEPTH_PREPASS and (self_hiding or not cull)}
