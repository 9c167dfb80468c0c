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


def _box_rows(angle, axis, shift):
    """The rows (xyz, translation) of a world -> box matrix: a rotation by ``angle`` about
    ``axis`` and the box's centre moved to ``shift`` (world)."""
    a = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    rot = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k      # box -> world
    inv = rot.T
    t = -inv @ np.asarray(shift, np.float64)
    return [np.append(inv[i], t[i]) for i in range(3)]


def _local_sample(rng, n):
    rows = [_box_rows(rng.uniform(0, 2 * PI), rng.normal(size=3), rng.uniform(-0.5, 0.5, 3)) for _ in range(n)]
    half = rng.uniform(0.2, 1.5, (n, 3))
    return {"P": f32(rng.uniform(-2.0, 2.0, (n, 3))), "d": f32(unit(rng, n)),
            "r0": f32([r[0] for r in rows]), "r1": f32([r[1] for r in rows]), "r2": f32([r[2] for r in rows]),
            "lo": f32(-half), "hi": f32(half)}


_I = _box_rows(0.0, (0, 0, 1), (0, 0, 0))
_TABLE = _box_rows(0.0, (0, 0, 1), (0, -1.05, 0))        # the glass_on_table scene's table top
_TILT = _box_rows(0.6, (1, 1, 0), (0.3, 0, 0))
_LOCAL_ROWS = [
    ("inside the box: the exit (a pool floor seen from the water)", (0, 0, 0), _nrm(0.2, -1, 0.1), _I, (-1, -1, -1), (1, 1, 1)),
    ("outside, toward it: the entry (a table below)", (0, 0.2, 0), (0, -1, 0), _TABLE, (-2.5, -0.05, -1.5), (2.5, 0.05, 1.5)),
    ("outside, away from it: a miss (-1)", (0, 0.2, 0), (0, 1, 0), _TABLE, (-2.5, -0.05, -1.5), (2.5, 0.05, 1.5)),
    ("grazing above the table: a miss", (0, 0.2, 0), (1, 0, 0), _TABLE, (-2.5, -0.05, -1.5), (2.5, 0.05, 1.5)),
    ("parallel to two slabs, inside", (0, 0, 0), (1, 0, 0), _I, (-1, -1, -1), (1, 1, 1)),
    ("parallel to two slabs, outside them: a miss", (0, 3, 0), (1, 0, 0), _I, (-1, -1, -1), (1, 1, 1)),
    ("on a face, leaving", (1, 0, 0), (1, 0, 0), _I, (-1, -1, -1), (1, 1, 1)),
    ("on a face, entering: the far face", (1, 0, 0), (-1, 0, 0), _I, (-1, -1, -1), (1, 1, 1)),
    ("a tilted box, from far away", (-4, 0.2, 0.1), _nrm(1, 0, 0), _TILT, (-0.5, -0.4, -0.3), (0.5, 0.4, 0.3)),
    ("a tilted box, from inside", (0.3, 0, 0), _nrm(0.3, 0.5, -1), _TILT, (-0.5, -0.4, -0.3), (0.5, 0.4, 0.3)),
    ("a thin slab edge on", (0, 1, 0), (0, -1, 0), _I, (-1, -1e-3, -1), (1, 1e-3, 1)),
]


def _local_hard():
    return {"P": f32([r[1] for r in _LOCAL_ROWS]), "d": f32([r[2] for r in _LOCAL_ROWS]),
            "r0": f32([r[3][0] for r in _LOCAL_ROWS]), "r1": f32([r[3][1] for r in _LOCAL_ROWS]),
            "r2": f32([r[3][2] for r in _LOCAL_ROWS]), "lo": f32([r[4] for r in _LOCAL_ROWS]),
            "hi": f32([r[5] for r in _LOCAL_ROWS])}


_DIRECTION_ROWS = [
    ("a hit: P + t d - centre", (0.1, 0.2, 0.3), _nrm(0, -1, 0.2), (0, 0, 0), 1.25),
    ("no hit (t = -1): d", (0.1, 0.2, 0.3), _nrm(0, -1, 0.2), (0, 0, 0), -1.0),
    ("t = 0 (on the box, leaving): d", (1, 0, 0), (1, 0, 0), (0, 0.5, 0), 0.0),
    ("P at the centre: t d", (0.4, -0.2, 0.1), _nrm(1, 1, 1), (0.4, -0.2, 0.1), 2.0),
]
_DIRECTION_LABELS, _direction_hard = table(_DIRECTION_ROWS, ("P", "d", "centre", "t"))


def _direction_sample(rng, n):
    t = rng.uniform(-1.0, 3.0, n)
    return {"P": f32(rng.uniform(-2, 2, (n, 3))), "d": f32(unit(rng, n)), "centre": f32(rng.uniform(-1, 1, (n, 3))),
            "t": f32(np.where(t < 0, -1.0, t))}


TWIN_SPECS = {
    # t to 1e-4 + 2e-5 relative: float32 slab tests on boxes of 0.2-1.5 at 2 units from the origin
    "cube_local_hit": spec(_local_sample, _local_hard, tuple(r[0] for r in _LOCAL_ROWS), 1e-4, "envmap/cube_local.glsl",
                           rtol=2e-5),
    "cube_local_direction": spec(_direction_sample, _direction_hard, _DIRECTION_LABELS, 2e-6,
                                 "envmap/cube_local.glsl"),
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
