"""Water-caustics ladder: GSC's angle lookup, the forward mesh at N = 32..256, photons.

Slides "Caustics" and "Water Caustics"; PHYSICS.md section 7, ladder. The pool surface
(:meth:`glfx.caustics.WaterSurface.pool`) over a floor 1 patch width deep, where the light has
begun to fold into cusps, lit by a sun at the zenith. The reference is the float64 photon
histogram with 16 photons per pixel side (256 per pixel); every rung and the reference go
through the same box filter (``box_for(width)`` pixels), so the error is the method's and not
the histogram's noise; the last rung times the reference itself. ``quick``: GSC at N = 32 and
the mesh at N = 64 against a 4-photons-per-pixel-side reference. The scrolling projected
texture (rung 1 of PHYSICS.md) has no link to the waves and is left out.

GSC's error is large by design: its brightness means "this floor point sees the sun", not
irradiance (no focusing, no energy conservation), so it is compared only to show how far an
aesthetic approximation is from the physical field.
"""
from __future__ import annotations

from ..bench import Rung, ladder
from ..caustics import WaterCaustics, WaterSurface

DEPTH = 1.0
REFERENCE_PHOTONS_PER_SIDE = 16


def box_for(width: int) -> int:
    """The shared box filter: about 1/25 of the image width, odd, at least 3 pixels."""
    return max(3, (width // 25) | 1)


def _rung(name, wc, width, height, box, note):
    return Rung(name, render=lambda: wc.render(width, height, box=box), note=note)


@ladder("caustics", title="Water caustics on a pool floor: GSC, the forward mesh and photons", order=70)
def build(width, height, quick):
    surface = WaterSurface.pool(1.0)
    box = box_for(width)
    m_ref = (4 if quick else REFERENCE_PHOTONS_PER_SIDE) * max(width, height)
    exact = WaterCaustics(surface, DEPTH, method="photons", photons=min(m_ref, 8192))
    reference = exact.render(width, height, box=box)
    note = f"reference: {m_ref}^2 float64 photons; box {box} px on every image"
    if quick:
        return reference, [_rung("GSC N=32", WaterCaustics(surface, DEPTH, method="gsc", grid=32), width, height, box,
                                 note + "; GSC is aesthetic (no focusing)"),
                           _rung("mesh N=64", WaterCaustics(surface, DEPTH, grid=64), width, height, box, note)]
    rungs = [_rung("GSC N=128", WaterCaustics(surface, DEPTH, method="gsc", grid=128), width, height, box,
                   note + "; GSC is aesthetic (no focusing)")]
    rungs += [_rung(f"mesh N={n}", WaterCaustics(surface, DEPTH, grid=n), width, height, box, note)
              for n in (32, 64, 128, 256)]
    rungs.append(_rung("mesh N=128, derivatives", WaterCaustics(surface, DEPTH, grid=128, area="derivatives"),
                       width, height, box, note + "; point-sampled A0/A1"))
    rungs.append(_rung(f"photons M={2 * max(width, height)}",
                       WaterCaustics(surface, DEPTH, method="photons", photons=2 * max(width, height), seed=1),
                       width, height, box, note + "; 4 photons per pixel, another seed"))
    rungs.append(Rung(f"photons M={m_ref}", render=lambda: exact.render(width, height, box=box),
                      note=note, reference=True))
    return reference, rungs
