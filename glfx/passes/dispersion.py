"""The dispersion slide's effect: how many wavelengths a dispersive glass is refracted at.

Slide "Dispersion" (PHYSICS.md section 4): ``dispersion="none"`` one index, ``"rgb"`` one per
colour channel (the slide's three-ray trick), ``"spectral"`` ``wavelengths`` samples with
colour-matching weights that sum to white. The samples are computed here on the CPU (the float64
models in :mod:`glfx.dispersion`) and uploaded as ``u_ior_inside[k]`` and ``u_sample_weight[k]``;
the surface program loops over ``NUM_SAMPLES``.
"""
from __future__ import annotations

import numpy as np

from .. import dispersion
from ..materials import Glass
from ..planner import Effect, ObjectPart, Option, register_effect

DISPERSION = Option("dispersion", "rgb", ("none", "rgb", "spectral"), doc="how a dispersive glass spreads colours")
WAVELENGTHS = Option("wavelengths", 16, low=1, high=256, kind=int, doc="samples for dispersion='spectral'")


def dispersion_samples(material, opts):
    """``(mode, indices, weights)``: the per-sample absolute indices and RGB weights.

    A glass whose index does not vary with wavelength gets one sample whatever the option:
    dispersion that a material does not have costs nothing.

    Parameters
    ----------
    material : glfx.Glass
    opts : dict
        With ``"dispersion"`` and ``"wavelengths"``.
    """
    mode = opts["dispersion"]
    if not material.dispersive or mode == "none":
        return "none", np.array([material.ior_d]), np.ones((1, 3))
    if mode == "rgb":
        return "rgb", np.asarray(material.ior_channels(), float), np.eye(3)
    lam = np.asarray(dispersion.spectral_wavelengths(opts["wavelengths"]), float)
    return "spectral", np.asarray(material.ior_at(lam), float), np.asarray(dispersion.spectral_weights(lam), float)


@register_effect
class DispersionEffect(Effect):
    """Glass is refracted once per dispersion sample."""
    name = "dispersion"
    order = 13
    options = (DISPERSION, WAVELENGTHS)

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass)

    def plan_object(self, scene, index, obj, opts):
        mode, ior, w = dispersion_samples(obj.material, opts)
        return ObjectPart({f"DISPERSION_{mode.upper()}": True, "NUM_SAMPLES": len(ior)},
                          {"u_ior_inside": ior.astype("f4"), "u_sample_weight": w.astype("f4")})
