"""Twin specs of Beer-Lambert absorption (:mod:`glfx.absorption`; shaders/optics/beer_lambert.glsl).
"""
from __future__ import annotations

import math

from . import TINY, f32_grid, spec, table

TWINS = "glfx.absorption"


_BEER_ROWS = [
    ("d = 0 (T = 1 exactly)", (1.0, 2.0, 3.0), 0.0),
    ("sigma = 0 (T = 1 exactly)", (0.0, 0.0, 0.0), 5.0),
    ("negative d (clamped to 0)", (1.0, 2.0, 3.0), -0.5),
    ("one channel clear", (0.0, 0.5, 4.0), 1.0),
    ("sigma*d exactly at the cap 80", (80.0, 40.0, 8.0), 1.0),
    ("huge sigma*d (capped, normal float)", (1e4, 1e5, 1e6), 1e4),
    ("sigma*d overflows float32 (capped)", (1e30, 1e30, 1e30), 1e30),
    ("denormal sigma", (TINY, TINY, 1.0), 1.0),
    ("denormal d", (1.0, 2.0, 3.0), TINY),
    ("black absorption colour clamped at 1e-4", tuple(-math.log(1e-4) for _ in range(3)), 1.0),
]
_BEER_LABELS, _beer_hard = table(_BEER_ROWS, ("sigma", "d"))


def _beer_sample(rng, n):
    sigma = rng.uniform(0.0, 10.0, (n, 3))
    sigma[rng.random((n, 3)) < 0.1] = 0.0
    d = rng.uniform(-0.5, 10.0, n)
    return f32_grid({"sigma": sigma, "d": d})


_SIGMA_ROWS = [
    ("clear (colour 1: sigma = 0)", (1.0, 1.0, 1.0), 1.0),
    ("half at unit depth", (0.5, 0.5, 0.5), 1.0),
    ("black clamped at 1e-4", (0.0, 0.25, 1.0), 2.0),
    ("thin depth", (0.9, 0.5, 0.1), 0.01),
    ("deep", (0.9, 0.5, 0.1), 100.0),
]
_SIGMA_LABELS, _sigma_hard = table(_SIGMA_ROWS, ("color", "depth"))


def _sigma_sample(rng, n):
    color = rng.uniform(1e-3, 1.0, (n, 3))
    depth = rng.uniform(0.05, 10.0, n)
    return f32_grid({"color": color, "depth": depth})


TWIN_SPECS = {
    "beer_lambert": spec(_beer_sample, _beer_hard, _BEER_LABELS, 1e-6, "optics/beer_lambert.glsl"),
    "absorption_sigma": spec(_sigma_sample, _sigma_hard, _SIGMA_LABELS, 1e-6, "optics/beer_lambert.glsl",
                              rtol=1e-5),
}
