"""Surface shading of each object: the slide's refraction shader and its material options.

Effects here choose the object's ``MATERIAL_*``, ``SHADING_*``, ``FRESNEL_*``, ``REFRACTION_*``
and the dispersion samples (``NUM_SAMPLES``, indices and weights uploaded as uniforms).
Absorption adds ``USE_ABSORPTION`` only when the glass absorbs.
"""
from __future__ import annotations

import numpy as np

from ..materials import Diffuse, Glass, Mirror
from ..planner import Effect, register_effect
from ..renderer import executor
from .envmap import bind_env


def dispersion_samples(material, opts):
    """``(mode, indices, weights)``: the per-sample absolute indices and RGB weights.

    A glass whose index does not vary with wavelength gets one sample whatever the option:
    dispersion that a material does not have costs nothing.
    """
    from .. import optics
    mode = opts["dispersion"]
    if not material.dispersive or mode == "none":
        return "none", np.array([material.ior_d]), np.ones((1, 3))
    if mode == "rgb":
        return "rgb", np.asarray(material.ior_channels(), float), np.eye(3)
    lam = np.asarray(optics.spectral_wavelengths(opts["wavelengths"]), float)
    return "spectral", np.asarray(material.ior_at(lam), float), np.asarray(optics.spectral_weights(lam), float)


@register_effect
class MaterialEffect(Effect):
    """What every object needs: its material, shading rate and, for glass, Fresnel,
    refraction and dispersion."""
    name = "material"
    order = 10

    def applies(self, scene, index, obj, opts):
        return True

    def defines(self, scene, index, obj, opts):
        m = obj.material
        base = next((c for c in (Glass, Mirror, Diffuse) if isinstance(m, c)), type(m))  # subclasses shade as their base
        d = {f"MATERIAL_{base.__name__.upper()}": True}
        if isinstance(m, Glass):
            d[f"SHADING_{opts['shading'].upper()}"] = True
            d[f"FRESNEL_{opts['fresnel'].upper()}"] = True
            d[f"REFRACTION_{opts['refraction'].upper().replace('-', '_')}"] = True
            mode, ior, _ = dispersion_samples(m, opts)
            d[f"DISPERSION_{mode.upper()}"] = True
            d["NUM_SAMPLES"] = len(ior)
        else:
            d["SHADING_FRAGMENT"] = True
        return d

    def params(self, scene, index, obj, opts):
        m = obj.material
        if isinstance(m, Glass):
            _, ior, w = dispersion_samples(m, opts)
            return {"u_ior_inside": ior.astype("f4"), "u_sample_weight": w.astype("f4"),
                    "u_ior_outside": 1.0, "u_sigma": m.sigma()}
        if isinstance(m, (Mirror, Diffuse)):
            return {"u_color": m.color}
        return {}


@register_effect
class AbsorptionEffect(Effect):
    """Beer-Lambert absorption, only for glass that absorbs."""
    name = "absorption"
    order = 20

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass) and obj.material.absorbs

    def defines(self, scene, index, obj, opts):
        return {"USE_ABSORPTION": True}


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
    try:
        gm.vao(ctx, prog).render(ctx.TRIANGLES)
    finally:
        ctx.front_face = "ccw"
        ctx.disable(ctx.DEPTH_TEST)
