"""Thickness ladders: view-ray thickness, and the colour it gives through Beer-Lambert.

Rungs (slides "Transmittance", depth peeling, the k-buffer; PHYSICS.md section 5): the slide's
two passes, depth peeling with K = 1, 2, 4, 8, the one-pass additive signed distance and the
one-pass k-buffer (K = 8). The scene is the wine glass seen from above, where a pixel's ray
crosses up to 8 surfaces (rim, the bowl's four walls, stem and foot), so two-pass and small K
visibly fail.

- ``thickness``: each rung's thickness map against the float64 ray-cast oracle on the same
  mesh, as grey images scaled by the oracle's largest thickness (so RMSE is a fraction of it).
  Timed: the thickness pass alone, read back.
The ``transmittance`` ladder (the colour these thicknesses give through Beer-Lambert) is
glfx/ladders/absorption.py.
"""
from __future__ import annotations

import functools

import numpy as np

from .. import scenes
from ..bench import Rung, ladder
from ..passes.thickness import raycast_thickness_map, thickness_map
from ..scene import Camera, Scene

RUNGS = [("two-pass", {"thickness": "two-pass"})] + \
    [(f"peel K={k}", {"thickness": "peel", "peel_layers": k}) for k in (1, 2, 4, 8)] + \
    [("additive", {"thickness": "additive"}), ("k-buffer K=8", {"thickness": "kbuffer", "peel_layers": 8})]
QUICK = ("two-pass", "peel K=1", "peel K=2", "additive", "k-buffer K=8")


def ladder_scene() -> Scene:
    """The built-in absorbing wine glass, seen from above (up to 8 crossings per pixel)."""
    s = scenes.builtin("wine_glass")
    return Scene(camera=Camera(eye=(0.0, 3.0, 1.2), target=(0.0, 0.1, 0.0), fov_y=38.0),
                 environment=s.environment, objects=s.objects)


@functools.lru_cache(maxsize=4)
def exact_thickness(width, height):
    """The ray-cast thickness of :func:`ladder_scene` (seconds at 128 x 128: computed once)."""
    return raycast_thickness_map(ladder_scene(), 0, width, height)


def rungs(quick):
    return [(n, o) for n, o in RUNGS if not quick or n in QUICK]


def _grey(d, scale):
    return np.repeat((np.asarray(d, np.float32) / scale)[..., None], 3, axis=-1)


@ladder("thickness", title="View-ray thickness (wine glass from above) vs ray casting", order=40)
def build_thickness(width, height, quick):
    """Reference: the ray-cast thickness; rungs: each mode's thickness map (grey, / max)."""
    scene = ladder_scene()
    exact = exact_thickness(width, height)
    scale = float(exact.max())

    def rung(opts):
        def render():
            r = thickness_map(scene, 0, width, height, opts["thickness"], opts.get("peel_layers", 4),
                              with_layers=False)
            return _grey(r.thickness, scale)
        return render
    note = f"thickness / {scale:.4f} world units"
    return _grey(exact, scale), [Rung(n, render=rung(o), note=note) for n, o in rungs(quick)]
