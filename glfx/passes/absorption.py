"""The absorption slide's effect: Beer-Lambert attenuation inside glass that absorbs.

Slide "Transmittance" (PHYSICS.md section 5, statement 7): ``T = exp(-sigma d)`` with
``sigma = -ln(colour) / depth`` per channel (:meth:`glfx.Glass.sigma`). Only glass that absorbs
gets ``USE_ABSORPTION``; the path length ``d`` comes from the thickness passes
(glfx/passes/thickness.py) or from the refraction mode that follows the refracted path.
"""
from __future__ import annotations

from ..materials import Glass
from ..planner import Effect, register_effect


@register_effect
class AbsorptionEffect(Effect):
    """Beer-Lambert absorption: the define only for glass that absorbs (``u_sigma`` is 0 otherwise)."""
    name = "absorption"
    order = 20

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass)

    def defines(self, scene, index, obj, opts):
        return {"USE_ABSORPTION": True} if obj.material.absorbs else {}

    def params(self, scene, index, obj, opts):
        return {"u_sigma": obj.material.sigma()}
