"""Anti-aliasing ladder: samples = 1, 2, 4, 8, 16 per pixel against a box-filtered traced reference.

CONVENTIONS.md ``samples=N`` (supersampling, every pass shaded per sub-pixel sample,
:mod:`glfx.passes.antialias`). The scene is the multiple-refraction ladder's glass torus, traced
(depth 4) with the environment evaluated exactly, so the only error left is the pixel's: its
silhouettes, and the thin bright lines that refraction and total internal reflection draw inside.
The reference is the same trace at 4x the resolution with 16 samples each, averaged over each
pixel's 4x4 block: 256 samples per pixel of the box filter (64 with ``quick``).
"""
from __future__ import annotations

import numpy as np

from ..bench import Rung, ladder

BASE = {"envmap": "procedural", "refraction": "traced", "trace_depth": 4}


def box_reference(scene, width, height, factor=4, samples=16, **options):
    """``scene`` rendered at ``factor`` x the size with ``samples`` each, box-filtered back to
    ``width`` x ``height``: ``factor**2 * samples`` samples per pixel. (H, W, 3) float32."""
    from ..renderer import render
    hi = np.asarray(render(scene, width * factor, height * factor, samples=samples, **options), np.float64)
    return hi.reshape(height, factor, width, factor, 3).mean(axis=(1, 3)).astype(np.float32)


@ladder("antialias", title="Anti-aliasing: samples per pixel (traced torus)", order=90)
def build(width, height, quick):
    """Rungs: ``samples`` = 1, 2, 4, 8, 16 (1 and 4 with ``quick``), each traced to depth 4."""
    from .multiple_refraction import torus_scene
    scene = torus_scene()
    factor = 2 if quick else 4
    reference = box_reference(scene, width, height, factor=factor, **BASE)
    note = f"reference: traced depth 4, {factor * factor * 16} samples per pixel, box filter"
    counts = (1, 4) if quick else (1, 2, 4, 8, 16)
    return reference, [Rung(f"{n} sample{'s' if n > 1 else ''}", scene, {**BASE, "samples": n}, note=note)
                       for n in counts]
