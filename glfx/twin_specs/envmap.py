"""Twin specs of :mod:`glfx.envmap` (see :mod:`glfx.twin_specs` for the format)."""
from __future__ import annotations

import numpy as np

from ..envmap import CUBE_FACE_NAMES, PI, SUN_DIR, latlong_dir, latlong_uv
from . import f32, spec, table, unit

TWINS = "glfx.envmap"


def _nrm(*v):
    v = np.asarray(v, np.float64)
    return tuple(v / np.linalg.norm(v))


_DIR_ROWS = [
    ("north pole +Y", (0.0, 1.0, 0.0)), ("south pole -Y", (0.0, -1.0, 0.0)),
    ("-Z (centre column, sphere-map centre's opposite)", (0.0, 0.0, -1.0)),
    ("+Z (the u seam)", (0.0, 0.0, 1.0)),
    ("just left of the seam", _nrm(-1e-4, 0.0, 1.0)), ("just right of the seam", _nrm(1e-4, 0.0, 1.0)),
    ("+X (u = 0.75)", (1.0, 0.0, 0.0)), ("-X (u = 0.25)", (-1.0, 0.0, 0.0)),
    ("near the north pole", _nrm(1e-5, 1.0, 1e-5)), ("near the south pole", _nrm(-1e-5, -1.0, 2e-5)),
    ("horizon toward the sun", _nrm(SUN_DIR[0], 0.0, SUN_DIR[2])), ("the sun", tuple(SUN_DIR)),
    ("3 degrees off the sun (edge of its disc)", tuple(latlong_dir(latlong_uv(SUN_DIR) + [0.0, 3.0 / 180]))),
    ("just below the horizon", _nrm(0.3, -1e-4, -1.0)), ("ground at 45 degrees", _nrm(0.0, -1.0, -1.0)),
    ("cube edge x = y", _nrm(1.0, 1.0, 0.0)), ("cube corner x = y = z", _nrm(1.0, 1.0, 1.0)),
    ("cube edge -x = z", _nrm(-1.0, 0.0, 1.0)),
]
_DIR_LABELS, _dir_hard = table(_DIR_ROWS, ("d",))
_SPHERE_ROWS = [
    ("toward the viewer +Z (centre)", (0.0, 0.0, 1.0)),
    ("rim singularity r = (0, 0, -1)", (0.0, 0.0, -1.0)),
    ("just off the singularity", _nrm(1e-3, 0.0, -1.0)), ("very close to it", _nrm(0.0, 1e-6, -1.0)),
    ("+X (s = 1/2 + 1/(2 sqrt 2))", (1.0, 0.0, 0.0)), ("+Y", (0.0, 1.0, 0.0)), ("-Y", (0.0, -1.0, 0.0)),
    ("diagonal away from the viewer", _nrm(1.0, 1.0, -1.0)),
]
_SPHERE_LABELS, _sphere_hard = table(_SPHERE_ROWS, ("r",))
_ST_ROWS = [
    ("centre", (0.5, 0.5)), ("rim +s", (1.0, 0.5)), ("rim -t", (0.5, 0.0)), ("outside the disc", (1.0, 1.0)),
    ("corner 0, 0", (0.0, 0.0)), ("just inside the rim", (0.5 + 0.4999, 0.5)),
]
_ST_LABELS, _st_hard = table(_ST_ROWS, ("st",))
_UV_ROWS = [
    ("u = 0, v = 0 (pole, seam)", (0.0, 0.0)), ("u = 0.5, v = 0 (north pole)", (0.5, 0.0)),
    ("u = 1, v = 1 (south pole, seam)", (1.0, 1.0)), ("u = 0 (seam, +Z)", (0.0, 0.5)), ("u = 1 (seam, +Z)", (1.0, 0.5)),
    ("u = 0.75 (+X)", (0.75, 0.5)), ("centre -Z", (0.5, 0.5)), ("u outside [0, 1] wraps", (1.25, 0.25)),
]
_UV_LABELS, _uv_hard = table(_UV_ROWS, ("uv",))
_CUBE_DIR_ROWS = [(f"face {CUBE_FACE_NAMES[f]} at {st}", f, st)
                  for f in range(6) for st in ((0.5, 0.5), (0.0, 0.0), (1.0, 0.25))]
_CUBE_DIR_LABELS = [r[0] for r in _CUBE_DIR_ROWS]


def _cube_dir_hard():
    return {"face": np.array([r[1] for r in _CUBE_DIR_ROWS], np.int32), "st": f32([r[2] for r in _CUBE_DIR_ROWS])}


_PANEL_ROWS = [
    ("centre of a panel", 0.0, 0.25, 0.0, 0.25, 0.35, 0.22), ("on its edge", 0.33, 0.25, 0.0, 0.25, 0.35, 0.22),
    ("outside", 1.0, -0.5, 0.0, 0.25, 0.35, 0.22), ("across the azimuth wrap", -3.1, 0.15, PI, 0.15, 0.45, 0.25),
]
_PANEL_LABELS, _panel_hard = table(_PANEL_ROWS, ("az", "el", "az0", "el0", "hw", "hh"))


def _dirs_sample(rng, n):
    return {"d": f32(unit(rng, n))}


def _panel_sample(rng, n):
    return {"az": f32(rng.uniform(-PI, PI, n)), "el": f32(rng.uniform(-1.2, 1.2, n)),
            "az0": f32(rng.uniform(-PI, PI, n)), "el0": f32(rng.uniform(-0.5, 0.5, n)),
            "hw": f32(rng.uniform(0.1, 0.6, n)), "hh": f32(rng.uniform(0.1, 0.6, n))}


TWIN_SPECS = {
    # u wraps at the seam: a direction a float32 rounding away from +Z can land on u = 0 or 1,
    # so the random samples are the same unit vectors in both languages (rounded to float32).
    "latlong_uv": spec(_dirs_sample, _dir_hard, _DIR_LABELS, 2e-6, "envmap/latlong.glsl"),
    "latlong_dir": spec(lambda rng, n: {"uv": f32(rng.uniform(0, 1, (n, 2)))}, _uv_hard, _UV_LABELS, 2e-6,
                         "envmap/latlong.glsl"),
    "sphere_uv": spec(lambda rng, n: {"r": f32(unit(rng, n))}, _sphere_hard, _SPHERE_LABELS, 2e-5,
                       "envmap/sphere.glsl"),
    "sphere_dir": spec(lambda rng, n: {"st": f32(rng.uniform(-0.1, 1.1, (n, 2)))}, _st_hard, _ST_LABELS, 2e-5,
                        "envmap/sphere.glsl"),
    "cube_face_uv": spec(_dirs_sample, _dir_hard, _DIR_LABELS, 2e-6, "envmap/cube.glsl"),
    "cube_dir": spec(lambda rng, n: {"face": rng.integers(0, 6, n).astype(np.int32),
                                      "st": f32(rng.uniform(0, 1, (n, 2)))}, _cube_dir_hard, _CUBE_DIR_LABELS,
                      2e-6, "envmap/cube.glsl"),
    "env_white": spec(_dirs_sample, _dir_hard, _DIR_LABELS, 0.0, "envmap/procedural.glsl"),
    # relative 1e-3: Mesa's float32 pow() in the sun's glow, and the sun disc's 1-degree edge
    "env_sky": spec(_dirs_sample, _dir_hard, _DIR_LABELS, 5e-4, "envmap/procedural.glsl", rtol=1e-3),
    "env_panel": spec(_panel_sample, _panel_hard, _PANEL_LABELS, 1e-4, "envmap/procedural.glsl"),
    "env_studio": spec(_dirs_sample, _dir_hard, _DIR_LABELS, 5e-4, "envmap/procedural.glsl", rtol=1e-3),
}
"""Cross-language test registry (walked by tests/test_twins.py): GLSL function name -> sample
and hard inputs, and the tolerance between the float32 GLSL and the float64 twin."""
