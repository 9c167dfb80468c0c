"""The refraction slide's effect: where glass is shaded, and the indices on both sides of its surface.

Slide "Refraction" (PHYSICS.md section 2): the slide's shader refracts per vertex; glfx shades
per fragment by default (option ``shading``). Every interface refracts with the ratio of the
indices on its two sides, ``eta = n1 / n2``: the object's own index (per dispersion sample,
glfx/passes/dispersion.py) and the index of the medium around it, which is the scene's
(:meth:`glfx.Scene.outside_ior`: air, or the object it is ``inside``), uploaded as
``u_ior_outside``. How many interfaces the refracted ray crosses is the multiple-refraction
slide's option ``refraction`` (glfx/passes/multiple_refraction.py).
"""
from __future__ import annotations

from ..materials import Glass
from ..planner import Effect, Option, register_effect

SHADING = Option("shading", "fragment", ("fragment", "vertex"),
                 doc="where glass computes reflection and refraction (opaque materials always shade per fragment)")


@register_effect
class RefractionEffect(Effect):
    """Glass refracts: its shading rate, and the index of the medium around it."""
    name = "refraction"
    order = 11
    options = (SHADING,)

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass)

    def defines(self, scene, index, obj, opts):
        return {f"SHADING_{opts['shading'].upper()}": True}

    def params(self, scene, index, obj, opts):
        return {"u_ior_outside": scene.outside_ior(index)}
