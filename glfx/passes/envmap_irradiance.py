"""Opaque diffuse objects lit by the environment's SH9 irradiance and the scene's lights.

:class:`DiffuseLightingEffect` gives every :class:`glfx.Diffuse` object's surface pass (and, in
the traced mode, every glass object's, whose rays can end on a diffuse hit) the nine irradiance
coefficients of the scene's environment (``u_sh9``, :func:`glfx.envmap_irradiance.sh9_coefficients`,
cached per environment), the scene's directional lights (``DIFFUSE_LIGHTS``,
``u_diffuse_light_to``, ``u_diffuse_light_color``) and the object's checker
(``u_checker_color``, ``u_checker_size``). The shading is shaders/surface/diffuse_lit.glsl; the
tracer reads the checker from its object table (passes/multiple_refraction_traced.py).
"""
from __future__ import annotations

import numpy as np

from .. import envmap_irradiance as lighting
from ..materials import Diffuse, Glass
from ..planner import Effect, register_effect

_SH9_CACHE: dict = {}


def environment_sh9(scene) -> np.ndarray:
    """(9, 3) float32 irradiance coefficients of ``scene.environment`` (cached by environment,
    and for a sphere map by the camera's view, which orients it)."""
    env = scene.environment
    view = scene.camera.view_matrix() if env.kind == "sphere" else None
    key = (env.uid,) + (() if view is None else (np.round(view, 9).tobytes(),))
    if key not in _SH9_CACHE:
        if len(_SH9_CACHE) > 32:
            _SH9_CACHE.clear()
        _SH9_CACHE[key] = lighting.sh9_coefficients(env, view).astype(np.float32)
    return _SH9_CACHE[key]


def _sees_diffuse(scene) -> bool:
    return any(isinstance(o.material, Diffuse) for o in scene.objects)


@register_effect
class DiffuseLightingEffect(Effect):
    """Diffuse objects' irradiance (environment SH9 and lights), and their checker."""
    name = "diffuse_lighting"
    order = 15

    def applies(self, scene, index, obj, opts):
        if isinstance(obj.material, Diffuse):
            return True
        return isinstance(obj.material, Glass) and opts["refraction"] == "traced" and _sees_diffuse(scene)

    def defines(self, scene, index, obj, opts):
        return {"DIFFUSE_LIGHTS": len(scene.lights)} if scene.lights else {}

    def params(self, scene, index, obj, opts):
        p = {"u_sh9": environment_sh9(scene)}
        if scene.lights:
            p["u_diffuse_light_to"] = np.array([[-x for x in li.direction] for li in scene.lights], np.float32)
            p["u_diffuse_light_color"] = np.array([li.color for li in scene.lights], np.float32)
        m = obj.material
        if isinstance(m, Diffuse):
            p["u_checker_color"] = m.checker if m.checker is not None else m.color
            p["u_checker_size"] = m.checker_size if m.checker is not None else 0.0
        return p


def packed_checker(material) -> float:
    """The checker's albedo as the tracer's table holds it: 8 bits per channel in one float32's
    bits (GLSL ``unpackUnorm4x8(floatBitsToUint(x))``; the top byte 64 keeps it a normal float)."""
    c = material.checker if material.checker is not None else material.color
    r, g, b = (int(round(255.0 * x)) for x in c)
    return float(np.array([r | g << 8 | b << 16 | 64 << 24], np.uint32).view(np.float32)[0])
