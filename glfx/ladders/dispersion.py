"""Chromatic dispersion ladder: one index, three (rgb), then N = 3 to 32 wavelengths.

Slide "Fresnel With Chromatic Dispersion"; PHYSICS.md section 4, ladder. The glass is dense
flint (N-SF11, V_d 25.7), whose fringes are wide enough to see. The reference is the same
renderer with 64 wavelengths (spectral rungs converge to it; 32 is within 4e-5 RMSE at
128 x 128), so each rung's error is its spectral sampling alone, not the tessellation or the
environment map (the environment is evaluated exactly, ``envmap="procedural"``).
"""
from __future__ import annotations

from ..bench import Rung, ladder
from ..materials import Glass
from .fresnel import sphere_scene

REFERENCE_WAVELENGTHS = 64


@ladder("dispersion", title="Dispersion: one index, rgb and spectral (N-SF11 sphere)", order=40)
def build(width, height, quick):
    from ..renderer import render
    scene = sphere_scene(Glass(ior="sf11"), subdivisions=6)
    base = {"envmap": "procedural"}
    reference = render(scene, width, height, dispersion="spectral", wavelengths=REFERENCE_WAVELENGTHS, **base)
    counts = (4, 16) if quick else (3, 4, 8, 16, 32)
    note = f"reference: spectral, {REFERENCE_WAVELENGTHS} wavelengths"
    rungs = [Rung("single eta (none)", scene, {**base, "dispersion": "none"}, note=note),
             Rung("rgb (3 lookups)", scene, {**base, "dispersion": "rgb"}, note=note)]
    rungs += [Rung(f"spectral {n}", scene, {**base, "dispersion": "spectral", "wavelengths": n}, note=note)
              for n in counts]
    if not quick:
        rungs.append(Rung("spectral 16, per vertex", scene,
                          {**base, "dispersion": "spectral", "wavelengths": 16, "shading": "vertex"}, note=note))
    return reference, rungs
