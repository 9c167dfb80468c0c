"""The environment-map ladder: how much each map kind and resolution costs in error and time.

The procedural studio environment is exact per direction (``envmap="procedural"`` evaluates
the GLSL twin of :func:`glfx.envmap.env_studio` for every ray), so a glass sphere in front of
the background rendered that way is the reference, with 4 x 4 rays per pixel averaged (the
pixel's mean radiance: a single ray per pixel aliases the sun's glint on the glass, and that
point-sampled render is a rung of its own). Every map rung's error is the map's: its
resolution, and at high resolution the isotropic trilinear filter that mip selection applies
over the pixel footprint (the floor the errors settle on).
The conversion to a map is baked once and cached; the times are per-frame lookup costs.
"""
from __future__ import annotations

import numpy as np

from ..bench import Rung, ladder
from ..renderer import render

#: map kind -> (option that sets its resolution, sizes of the full ladder, sizes with quick=True)
SIZES = {
    "sphere": ("envmap_size", (64, 128, 256, 512, 1024), (64, 256)),
    "latlong": ("envmap_size", (64, 128, 256, 512, 1024), (64, 256)),
    "cube": ("cube_size", (32, 64, 128, 256, 512), (32, 128)),
}
NOTES = {
    "sphere": "one view only; the rim singularity is where refracted rays look",
    "latlong": "height x 2 height; texels wasted at the poles",
    "cube": "6 faces of N x N; about 90/N degrees per texel at a face centre",
}


SUPERSAMPLE = 4


def supersampled(scene, width, height, k, **options):
    """The exact procedural render with k x k rays per pixel, box-filtered: (H, W, 3) float32."""
    big = render(scene, width * k, height * k, envmap="procedural", **options).astype(np.float64)
    return big.reshape(height, k, width, k, 3).mean((1, 3)).astype(np.float32)


def glass_sphere_scene():
    """A glass sphere (n = 1.5) in the studio, seen by the default camera."""
    from ..scenes import glass_sphere
    return glass_sphere()


@ladder("envmap", title="Environment-map lookup (glass sphere in the studio)", order=10)
def build(width, height, quick):
    """Reference: the exact procedural environment; rungs: each map kind at several sizes.

    Parameters
    ----------
    width, height : int
        Image size of every rung, pixels.
    quick : bool
        Two sizes per map kind (for tests and CI) instead of five.
    """
    scene = glass_sphere_scene()
    reference = supersampled(scene, width, height, SUPERSAMPLE)
    rungs = []
    for kind, (option, full, fast) in SIZES.items():
        for n in fast if quick else full:
            texels = 6 * n * n if kind == "cube" else 2 * n * n if kind == "latlong" else n * n
            rungs.append(Rung(f"{kind} {n}", scene, {"envmap": kind, option: n},
                              note=f"{texels / 1e6:.2g} Mtexels; {NOTES[kind]}"))
    rungs.append(Rung("procedural, 1 ray/pixel", scene, {"envmap": "procedural"},
                      note="the exact environment point-sampled: its error is aliasing"))
    return reference, rungs
