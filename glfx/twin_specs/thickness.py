"""Twin specs of :mod:`glfx.thickness` (see :mod:`glfx.twin_specs` for the format)."""
from __future__ import annotations

import numpy as np

from ..thickness import KBUFFER_EMPTY, kbuffer_key
from . import f32, spec, table

TWINS = "glfx.thickness"


_TWO_PASS_ROWS = [
    ("convex chord", 3.0, 5.0, 0.0),
    ("zero thickness (t_b == t_f)", 3.0, 3.0, 0.0),
    ("small negative from precision (clamped)", 3.0, 3.0 - 2.4e-7, 0.0),
    ("missing back face", 3.0, 0.0, 0.0),
    ("missing front face, camera outside", 0.0, 4.0, 0.0),
    ("camera inside (no front face)", 0.0, 1.25, 1.0),
    ("nothing drawn", 0.0, 0.0, 1.0),
]
_TWO_PASS_LABELS, _two_pass_hard = table(_TWO_PASS_ROWS, ("t_front", "t_back", "start_inside"))


def _two_pass_sample(rng, n):
    tf = rng.uniform(0.0, 10.0, n)
    tb = tf + rng.uniform(-0.01, 3.0, n)
    tf[rng.random(n) < 0.1] = 0.0
    tb[rng.random(n) < 0.1] = 0.0
    return {"t_front": f32(tf), "t_back": f32(tb), "start_inside": f32(rng.random(n) < 0.2)}


_CROSSING_ROWS = [
    ("enter from outside", (0.0, 0.0, 0.0), -2.0),
    ("leave: adds the segment", (0.0, 1.0, 2.0), 2.5),
    ("empty layer: unchanged", (0.5, 1.0, 2.5), 0.0),
    ("camera inside: first back face counts from the eye", (0.0, 1.0, 0.0), 1.5),
    ("back face while outside: dropped", (0.25, 0.0, 3.0), 3.5),
    ("nested entering (overlapping shells)", (0.0, 1.0, 2.0), -2.25),
    ("tangent graze (same t)", (0.0, 1.0, 2.0), 2.0),
]


def _crossing_hard():
    return {"state": f32([r[1] for r in _CROSSING_ROWS]), "crossing": f32([r[2] for r in _CROSSING_ROWS])}


def _crossing_sample(rng, n):
    t_last = rng.uniform(0.0, 10.0, n)
    state = np.stack([rng.uniform(0.0, 5.0, n), rng.integers(0, 3, n).astype(float), t_last], axis=-1)
    c = (t_last + rng.uniform(0.0, 2.0, n)) * np.where(rng.random(n) < 0.5, -1.0, 1.0)
    c[rng.random(n) < 0.1] = 0.0
    return {"state": f32(state), "crossing": f32(c)}


_TERM_ROWS = [
    ("front face", 4.0, 4.5, 1),
    ("back face", 5.0, 4.5, 0),
    ("at the reference distance", 4.5, 4.5, 0),
]
_TERM_LABELS = [r[0] for r in _TERM_ROWS]


def _term_hard():
    return {"t": f32([r[1] for r in _TERM_ROWS]), "t_ref": f32([r[2] for r in _TERM_ROWS]),
            "front": np.array([r[3] for r in _TERM_ROWS], dtype=np.int32)}


def _term_sample(rng, n):
    return {"t": f32(rng.uniform(0.01, 100.0, n)), "t_ref": f32(rng.uniform(0.0, 100.0, n)),
            "front": (rng.random(n) < 0.5).astype(np.int32)}


_ADDITIVE_ROWS = [
    ("closed mesh, camera outside", (0.75, 0.0), 4.0, 0.0),
    ("camera inside: count 1, segment from the eye", (-3.0, 1.0), 4.0, 1.0),
    ("leak (open mesh): count 1 with camera outside", (1.0, 1.0), 4.0, 0.0),
    ("leak: count -1", (-1.0, -1.0), 4.0, 0.0),
    ("small negative from precision (clamped)", (-1e-7, 0.0), 4.0, 0.0),
    ("nothing drawn", (0.0, 0.0), 4.0, 0.0),
]


def _additive_hard():
    return {"acc": f32([r[1] for r in _ADDITIVE_ROWS]), "t_ref": f32([r[2] for r in _ADDITIVE_ROWS]),
            "start_inside": f32([r[3] for r in _ADDITIVE_ROWS])}


def _additive_sample(rng, n):
    acc = np.stack([rng.uniform(-2.0, 4.0, n), rng.integers(-1, 3, n).astype(float)], axis=-1)
    return {"acc": f32(acc), "t_ref": f32(rng.uniform(0.5, 10.0, n)),
            "start_inside": f32(rng.random(n) < 0.3)}


_KEY_LABELS = ["front face", "back face", "tiny distance", "large distance", "empty slot"]


def _key_hard():
    k = kbuffer_key([2.5, 2.5, 1e-6, 1e6, 1.0], [True, False, True, False, True])
    k[-1] = KBUFFER_EMPTY
    return {"key": k}


def _key_sample(rng, n):
    k = kbuffer_key(rng.uniform(1e-3, 1e3, n), rng.random(n) < 0.5)
    k[rng.random(n) < 0.1] = KBUFFER_EMPTY
    return {"key": k}


TWIN_SPECS = {
    "two_pass_thickness": spec(_two_pass_sample, _two_pass_hard, _TWO_PASS_LABELS, 1e-5,
                                "thickness/two_pass.glsl", rtol=1e-6),
    "thickness_crossing": spec(_crossing_sample, _crossing_hard, [r[0] for r in _CROSSING_ROWS], 1e-5,
                                "thickness/layers.glsl", rtol=1e-6),
    "additive_term": spec(_term_sample, _term_hard, _TERM_LABELS, 1e-5, "thickness/additive.glsl", rtol=1e-6),
    "additive_thickness": spec(_additive_sample, _additive_hard, [r[0] for r in _ADDITIVE_ROWS], 1e-5,
                                "thickness/additive.glsl", rtol=1e-6),
    "kbuffer_crossing": spec(_key_sample, _key_hard, _KEY_LABELS, 0.0, "thickness/kbuffer_key.glsl"),
}
"""Cross-language test registry: GLSL function name -> how to compare it with its twin."""
