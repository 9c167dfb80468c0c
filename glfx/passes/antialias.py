"""Anti-aliasing: ``samples=N`` sub-pixel samples per pixel, box-filtered (supersampling).

Every pass of a frame runs once per sample with the camera shifted by a sub-pixel offset
(the projection matrix translated in clip space, and ``camera_ray`` shifted by the same
amount), and the reads are averaged in linear radiance. So every pass is shaded per sample:
image-space refraction, the tracer and the background, not only silhouette coverage (MSAA
would shade a refracting surface once per pixel and keep its aliasing inside the object).

The offsets are Direct3D's standard multisample patterns (D3D11_STANDARD_MULTISAMPLE_PATTERN,
in 1/16 pixel): rotated-grid, one sample per row and column of the 16-grid, deterministic.
``samples=1`` renders the pixel centre and nothing else, bit-identical to a render without
the option.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..planner import Effect, Option, register_effect

#: Sub-pixel offsets (x right, y up, in pixels) of each supported sample count.
PATTERNS = {
    1: ((0, 0),),
    2: ((4, 4), (-4, -4)),
    4: ((-2, -6), (6, -2), (-6, 2), (2, 6)),
    8: ((1, -3), (-1, 3), (5, 1), (-3, -5), (-5, 5), (-7, -1), (3, 7), (7, -7)),
    16: ((1, 1), (-1, -3), (-3, 2), (4, -1), (-5, -2), (2, 5), (5, 3), (3, -5),
         (-2, 6), (0, -7), (-4, -6), (-6, 4), (-8, 0), (7, -4), (6, 7), (-7, -8)),
}


def offsets(samples: int) -> np.ndarray:
    """(N, 2) float64 sub-pixel offsets in pixels (x right, y up), each in [-0.5, 0.5)."""
    return np.asarray(PATTERNS[int(samples)], np.float64) / 16.0


@dataclass(frozen=True)
class SamplesOption(Option):
    """An integer that must be one of the pattern sizes (``"4"``, 4.0, True are errors)."""

    def check(self, value):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"option samples must be an integer, one of 1, 2, 4, 8, 16 ({self.doc}); "
                             f"got {value!r} ({type(value).__name__})")
        if int(value) not in PATTERNS:
            raise ValueError(f"option samples={int(value)} is not one of 1, 2, 4, 8, 16: the sub-pixel "
                             "patterns are the rotated grids of 1, 2, 4, 8 and 16 samples")
        return int(value)


SAMPLES = SamplesOption("samples", 1, tuple(PATTERNS), kind=int,
                        doc="anti-aliasing: sub-pixel samples per pixel, every pass shaded per sample, "
                            "box-filtered in linear radiance")


@register_effect
class AntiAliasing(Effect):
    """Reads ``samples`` for every scene; the renderer does the sampling (:meth:`Renderer._run`)."""
    name = "anti-aliasing"
    order = 1
    options = (SAMPLES,)

    def applies_to_scene(self, scene, opts):
        opts["samples"]        # every scene has edges: the option is never unused
        return False

    def plan_notes(self, scene, opts):
        n = opts["samples"]
        if n == 1:
            return []
        return [f"samples={n}: every pass runs {n} times with the camera jittered by a sub-pixel rotated-grid "
                f"offset, averaged (box filter) in linear radiance: about {n}x the time of samples=1"]
