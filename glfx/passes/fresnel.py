"""The Fresnel slide's effect: which reflectance formula glass uses (option ``fresnel``).

Slide "Fresnel Reflectance" (PHYSICS.md section 3, statements 4, 5 and 10): ``exact`` is the
unpolarised cosine form, ``schlick`` the corrected Schlick approximation
(``shaders/optics/fresnel.glsl``; the dispatcher ``fresnel()`` in
``shaders/optics/fresnel_select.glsl`` picks one by the define ``FRESNEL_*``).
"""
from __future__ import annotations

from ..materials import Glass
from ..planner import Effect, Option, register_effect

FRESNEL = Option("fresnel", "exact", ("exact", "schlick"), doc="Fresnel reflectance formula")


@register_effect
class FresnelEffect(Effect):
    """Glass reflects by the formula ``fresnel`` picks."""
    name = "fresnel"
    order = 12
    options = (FRESNEL,)

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass)

    def defines(self, scene, index, obj, opts):
        return {f"FRESNEL_{opts['fresnel'].upper()}": True}
