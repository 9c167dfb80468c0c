"""Twin specs of :mod:`glfx.envmap_irradiance` (shaders/surface/diffuse_lit.glsl)."""
from __future__ import annotations

import numpy as np

from . import f32, f32_grid, spec, table, unit

TWINS = "glfx.envmap_irradiance"

_S = 1.0 / np.sqrt(3.0)
_BASIS_ROWS = [(f"{what}, Y_{i}", n, i) for what, n in (
    ("pole +z", (0.0, 0.0, 1.0)), ("pole -z", (0.0, 0.0, -1.0)), ("up +y", (0.0, 1.0, 0.0)),
    ("+x", (1.0, 0.0, 0.0)), ("diagonal", (_S, _S, _S)), ("diagonal -", (-_S, _S, -_S))) for i in range(9)]
_BASIS_LABELS, _basis_hard = table(_BASIS_ROWS, ("normal", "index"))


def _basis_sample(rng, n):
    return {"normal": f32(unit(rng, n)), "index": rng.integers(0, 9, n)}


def _basis_hard_int():
    h = _basis_hard()
    return {"normal": h["normal"], "index": h["index"].astype(np.int64)}


_CHECKER_ROWS = [
    ("origin (even cell)", (0.0, 0.0, 0.0), 0.5),
    ("just inside the odd cell", (0.5, 0.0, 0.0), 0.5),
    ("negative coordinate (floor, not truncation)", (-0.25, 0.0, 0.0), 0.5),
    ("two odd coordinates (even)", (0.75, 0.0, 0.75), 0.5),
    ("three odd coordinates (odd)", (0.75, 0.75, 0.75), 0.5),
    ("large coordinates", (1000.25, -3.0, 77.5), 0.25),
    ("size 0: no checker", (0.75, 0.0, 0.0), 0.0),
    ("negative size: no checker", (0.75, 0.0, 0.0), -1.0),
]
_CHECKER_LABELS, _checker_hard = table(_CHECKER_ROWS, ("position", "size"))


def _checker_sample(rng, n):
    size = rng.choice([0.1, 0.25, 0.5, 1.0], n)       # exact in binary: cell edges agree in float32
    # keep samples off the cell edges, where float32 and float64 division may pick different cells
    p = (np.floor(rng.uniform(-40, 40, (n, 3))) + rng.uniform(0.01, 0.99, (n, 3))) * size[:, None]
    return f32_grid({"position": p, "size": size})


TWIN_SPECS = {
    "sh9_basis": spec(_basis_sample, _basis_hard_int, _BASIS_LABELS, 2e-6, "surface/diffuse_lit.glsl"),
    "checker": spec(_checker_sample, _checker_hard, _CHECKER_LABELS, 0.0, "surface/diffuse_lit.glsl"),
}
