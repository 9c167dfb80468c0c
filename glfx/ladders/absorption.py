"""The transmittance ladder: the Beer-Lambert colour through the wine glass, by thickness mode.

Slide "Transmittance" (a colour reached at a depth, PHYSICS.md section 5): each rung is a full
render with one thickness mode (the rungs of glfx/ladders/thickness.py), against the same render
with the float64 ray-cast thickness uploaded in place of the thickness pass (a named reference:
:func:`glfx.passes.thickness.render_with_thickness`), so the colour error is the thickness
approximation's alone. Timed: the whole frame, which shows how peeling grows with K.
"""
from __future__ import annotations

from ..bench import Rung, ladder
from ..passes.thickness import render_with_thickness
from .thickness import exact_thickness, ladder_scene, rungs


@ladder("transmittance", title="Beer-Lambert colour through the wine glass vs exact thickness", order=41)
def build_transmittance(width, height, quick):
    """Reference: the render with the ray-cast thickness; rungs: full renders per mode."""
    scene = ladder_scene()
    reference = render_with_thickness(scene, {0: exact_thickness(width, height)}, width, height)
    return reference, [Rung(n, scene, o) for n, o in rungs(quick)]
