"""Twin specs of :mod:`glfx.caustics` (see :mod:`glfx.twin_specs` for the format)."""
from __future__ import annotations

import math

import numpy as np

from ..caustics import (GSC_NO_SUN, HALO_RADIUS_DEG, N_WATER, SUN_RADIUS_DEG, TWIN_SURFACE,
                        WATER_SIGMA)
from . import f32, spec, table

TWINS = "glfx.caustics"



def _tilted(tilt_deg, azimuth_deg):
    """Upward unit normals tilted ``tilt`` degrees from +Y toward azimuth (from +X to +Z)."""
    t, a = np.radians(tilt_deg), np.radians(azimuth_deg)
    return np.stack([np.sin(t) * np.cos(a), np.cos(t), np.sin(t) * np.sin(a)], axis=-1)


def _downward(angle_deg, azimuth_deg):
    """Light directions ``angle`` degrees from straight down."""
    n = _tilted(angle_deg, azimuth_deg)
    return n * np.array([1.0, -1.0, 1.0])


def _surface_sample(rng, n):
    return {"x": f32(rng.uniform(-2.0, 2.0, n)), "z": f32(rng.uniform(-2.0, 2.0, n)),
            "t": f32(rng.uniform(0.0, 10.0, n))}


_SURFACE_LABELS, _surface_hard = table([
    ("origin, t = 0", 0.0, 0.0, 0.0),
    ("patch corner", 0.5, 0.5, 0.0),
    ("far from the origin", 20.0, -20.0, 0.0),
    ("late time", 0.25, -0.75, 60.0),
], ("x", "z", "t"))


def _floor_sample(rng, n):
    xz = rng.uniform(-1.0, 1.0, (n, 2))
    S = np.stack([xz[:, 0], rng.uniform(-0.02, 0.02, n), xz[:, 1]], axis=-1)
    N = _tilted(rng.uniform(0.0, 40.0, n), rng.uniform(0.0, 360.0, n))
    L = _downward(rng.uniform(0.0, 40.0, n), rng.uniform(0.0, 360.0, n))
    return {"S": f32(S), "N": f32(N), "light_dir": f32(L), "eta": f32(np.full(n, 1 / N_WATER)),
            "floor_y": f32(rng.uniform(-3.0, -0.5, n))}


_FLOOR_ROWS = [
    ("sun at the zenith, flat water: straight down", (0.1, 0.0, 0.2), (0, 1, 0), (0, -1, 0), 1 / N_WATER, -1.0),
    ("oblique sun, flat water: Snell", (0.0, 0.0, 0.0), (0, 1, 0), tuple(_downward(40.0, 0.0)), 1 / N_WATER, -1.0),
    ("steep facet (70 deg)", (0.0, 0.01, 0.0), tuple(_tilted(70.0, 30.0)), (0, -1, 0), 1 / N_WATER, -2.0),
    ("grazing sun (85 deg) on flat water", (0.0, 0.0, 0.0), (0, 1, 0), tuple(_downward(85.0, 90.0)), 1 / N_WATER,
     -1.0),
    ("facet facing away from the light", (0.3, 0.0, -0.3), tuple(_tilted(60.0, 0.0)), tuple(_downward(70.0, 0.0)),
     1 / N_WATER, -1.0),
    ("eta > 1: total internal reflection", (0.0, 0.0, 0.0), tuple(_tilted(60.0, 0.0)), (0, -1, 0), 1.5, -1.0),
    ("index matched (eta = 1)", (0.2, 0.0, 0.2), tuple(_tilted(20.0, 45.0)), tuple(_downward(30.0, 10.0)), 1.0, -1.0),
]
_FLOOR_LABELS, _floor_hard = table(_FLOOR_ROWS, ("S", "N", "light_dir", "eta", "floor_y"))


def _weight_sample(rng, n):
    N = _tilted(rng.uniform(0.0, 60.0, n), rng.uniform(0.0, 360.0, n))
    L = _downward(rng.uniform(0.0, 70.0, n), rng.uniform(0.0, 360.0, n))
    return {"light_dir": f32(L), "N": f32(N), "n_water": f32(rng.uniform(1.0, 1.8, n)),
            "sigma": f32(rng.uniform(0.0, 2.0, (n, 3))), "path": f32(rng.uniform(0.0, 5.0, n))}


_WEIGHT_LABELS, _weight_hard = table([
    ("normal incidence: 1 - R0 = 0.980", (0, -1, 0), (0, 1, 0), N_WATER, (0, 0, 0), 1.0),
    ("pure water over 1 m", (0, -1, 0), (0, 1, 0), N_WATER, WATER_SIGMA, 1.0),
    ("grazing 89 deg", tuple(_downward(89.0, 0.0)), (0, 1, 0), N_WATER, (0, 0, 0), 1.0),
    ("facet facing away: 0", tuple(_downward(70.0, 0.0)), tuple(_tilted(60.0, 0.0)), N_WATER, (0, 0, 0), 1.0),
    ("tilted facet toward the light: beam > 1", tuple(_downward(40.0, 180.0)), tuple(_tilted(30.0, 0.0)), N_WATER,
     (0, 0, 0), 1.0),
    ("sigma d capped at 80", (0, -1, 0), (0, 1, 0), N_WATER, (1e3, 50.0, 0.0), 10.0),
    ("index matched: no reflection", (0, -1, 0), tuple(_tilted(10.0, 0.0)), 1.0, (0, 0, 0), 0.0),
], ("light_dir", "N", "n_water", "sigma", "path"))


def _ratio_sample(rng, n):
    return {"dsdx": f32(rng.normal(0.0, 0.01, (n, 2))), "dsdy": f32(rng.normal(0.0, 0.01, (n, 2))),
            "pixel_area": f32(rng.uniform(1e-5, 2e-4, n)), "max_ratio": f32(np.full(n, 1e3))}


_RATIO_LABELS, _ratio_hard = table([
    ("flat: one source pixel per pixel", (0.01, 0.0), (0.0, 0.01), 1e-4, 8e4),
    ("folded sheet (mirrored): |det|", (0.0, 0.01), (0.01, 0.0), 1e-4, 8e4),
    ("stretched to nothing: 0", (0.0, 0.0), (0.0, 0.01), 1e-4, 8e4),
    ("cusp: clamped", (1.0, 0.0), (0.0, 1.0), 1e-4, 8e4),
    ("inf derivatives: clamped", (np.inf, 0.0), (0.0, 1.0), 1e-4, 8e4),
], ("dsdx", "dsdy", "pixel_area", "max_ratio"))


def _triangle_sample(rng, n):
    a0 = rng.uniform(0.0, 1.0, (n, 2))
    b0, c0 = a0 + rng.uniform(-0.01, 0.01, (n, 2)), a0 + rng.uniform(-0.01, 0.01, (n, 2))
    off = rng.uniform(-0.2, 0.2, (n, 2))
    J = rng.normal(0.0, 1.0, (n, 2, 2)) + np.eye(2)

    def land(p):
        return a0 + off + np.einsum("nij,nj->ni", J, p - a0)
    return {"a0": f32(a0), "b0": f32(b0), "c0": f32(c0), "a1": f32(land(a0)), "b1": f32(land(b0)),
            "c1": f32(land(c0)), "max_ratio": f32(np.full(n, 1e3))}


_TRIANGLE_LABELS, _triangle_hard = table([
    ("identity: 1", (0, 0), (0.01, 0), (0, 0.01), (0, 0), (0.01, 0), (0, 0.01), 8e4),
    ("folded (reversed winding): positive", (0, 0), (0.01, 0), (0, 0.01), (0, 0), (0, 0.01), (0.01, 0), 8e4),
    ("focused 4x", (0, 0), (0.02, 0), (0, 0.02), (0.3, 0.3), (0.31, 0.3), (0.3, 0.31), 8e4),
    ("collapsed to a line (cusp): max_ratio", (0, 0), (0.01, 0), (0, 0.01), (0, 0), (0.01, 0), (0.02, 0), 8e4),
    ("collapsed to a point: max_ratio", (0, 0), (0.01, 0), (0, 0.01), (0.5, 0.5), (0.5, 0.5), (0.5, 0.5), 8e4),
], ("a0", "b0", "c0", "a1", "b1", "c1", "max_ratio"))


def _overlap_sample(rng, n):
    lo = rng.integers(-5, 5, (n, 2)).astype(float)
    a = lo + rng.uniform(-1.0, 2.0, (n, 2))
    b = np.where(rng.uniform(size=(n, 1)) < 0.3, a + rng.uniform(-0.3, 0.3, (n, 2)), lo + rng.uniform(-1.0, 2.0, (n, 2)))
    c = lo + rng.uniform(-1.0, 2.0, (n, 2))
    return {"a": f32(a), "b": f32(b), "c": f32(c), "lo": f32(lo)}


_OVERLAP_LABELS, _overlap_hard = table([
    ("inside the pixel: the whole triangle", (3.2, 4.1), (3.9, 4.2), (3.5, 4.8), (3.0, 4.0)),
    ("covers the pixel: 1, moment (1/2, 1/2)", (-2.0, -2.0), (4.0, -2.0), (-2.0, 4.0), (0.0, 0.0)),
    ("reversed winding: the same", (-2.0, -2.0), (-2.0, 4.0), (4.0, -2.0), (0.0, 0.0)),
    ("half the pixel (the diagonal)", (0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.0, 0.0)),
    ("disjoint: 0", (5.0, 5.0), (6.0, 5.0), (5.0, 6.0), (0.0, 0.0)),
    ("touching at a corner only: 0", (1.0, 1.0), (2.0, 1.0), (1.0, 2.0), (0.0, 0.0)),
    ("sharing an edge, outside: 0", (1.0, 0.0), (2.0, 0.0), (1.0, 1.0), (0.0, 0.0)),
    ("collinear (a cusp's line): 0", (-1.0, 0.5), (0.5, 0.5), (2.0, 0.5), (0.0, 0.0)),
    ("a point: 0", (0.5, 0.5), (0.5, 0.5), (0.5, 0.5), (0.0, 0.0)),
    ("a sliver across the pixel", (-3.0, 0.4), (4.0, 0.45), (-3.0, 0.41), (0.0, 0.0)),
    ("clipped to a heptagon", (0.5, -0.4), (1.5, 0.9), (-0.45, 1.2), (0.0, 0.0)),
    ("far from the origin", (1000.2, -700.3), (1000.9, -700.1), (1000.4, -699.2), (1000.0, -701.0 + 1.0)),
], ("a", "b", "c", "lo"))


def _bary_sample(rng, n):
    a, b, c = (rng.uniform(-2.0, 2.0, (n, 2)) for _ in range(3))
    w = rng.dirichlet((1.0, 1.0, 1.0), n)
    p = w[:, :1] * a + w[:, 1:2] * b + w[:, 2:] * c + rng.normal(0.0, 0.2, (n, 2))
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    keep = np.abs(cross) > 0.5                 # well-conditioned triangles (degenerate ones are hard cases)
    a, b, c = (np.where(keep[:, None], v, d) for v, d in ((a, [0.0, 0.0]), (b, [1.0, 0.0]), (c, [0.0, 1.0])))
    return {"p": f32(p), "a": f32(a), "b": f32(b), "c": f32(c)}


_BARY_LABELS, _bary_hard = table([
    ("at vertex a: (1, 0, 0)", (0.0, 0.0), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0)),
    ("the centroid: 1/3 each", (1.0, 1.0), (0.0, 0.0), (3.0, 0.0), (0.0, 3.0)),
    ("outside: a negative weight", (-1.0, 0.5), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0)),
    ("collinear triangle: 1/3 each", (0.3, 0.3), (0.0, 0.0), (1.0, 1.0), (2.0, 2.0)),
    ("a point triangle: 1/3 each", (0.3, 0.3), (0.5, 0.5), (0.5, 0.5), (0.5, 0.5)),
], ("p", "a", "b", "c"))


def _gsc_angle_sample(rng, n):
    tilt = rng.uniform(0.0, 70.0, n)
    tilt = np.where(np.abs(tilt - 48.6) < 1.0, tilt - 2.0, tilt)   # the critical angle's sqrt(k ~ 0)
    sun = np.where(rng.uniform(size=n) < 0.5, 0.0, rng.uniform(0.0, 60.0, n))    # half at the zenith
    return {"N": f32(_tilted(tilt, rng.uniform(0.0, 360.0, n))), "eta": f32(np.full(n, N_WATER)),
            "s": f32(_tilted(sun, rng.uniform(0.0, 360.0, n)))}


_GSC_ANGLE_LABELS, _gsc_angle_hard = table([
    ("flat water: 0", (0, 1, 0), N_WATER, (0, 1, 0)),
    ("small tilt 0.5 deg: about 0.17 deg", tuple(_tilted(0.5, 0.0)), N_WATER, (0, 1, 0)),
    ("tilt 30 deg", tuple(_tilted(30.0, 120.0)), N_WATER, (0, 1, 0)),
    ("tilt 47 deg, just below critical", tuple(_tilted(47.0, 0.0)), N_WATER, (0, 1, 0)),
    ("tilt 50 deg: total internal reflection, pi/2", tuple(_tilted(50.0, 0.0)), N_WATER, (0, 1, 0)),
    ("index matched: 0", tuple(_tilted(20.0, 0.0)), 1.0, (0, 1, 0)),
    ("sun 35 deg, flat water: 0", (0, 1, 0), N_WATER, tuple(_tilted(35.0, 20.0))),
    ("sun 35 deg, normal tilted toward it", tuple(_tilted(10.0, 20.0)), N_WATER, tuple(_tilted(35.0, 20.0))),
], ("N", "eta", "s"))


def _gsc_sun_sample(rng, n):
    rs, rh = math.radians(SUN_RADIUS_DEG), math.radians(HALO_RADIUS_DEG)
    a = rng.uniform(0.0, 1.3 * rh, n)
    a = np.where(np.abs(a - rs) < 1e-5, a + 2e-5, a)   # the disc's edge is a step
    return {"angle": f32(a), "sun_radius": f32(np.full(n, rs)), "halo_radius": f32(np.full(n, rh))}


_RS, _RH = math.radians(SUN_RADIUS_DEG), math.radians(HALO_RADIUS_DEG)
_GSC_SUN_LABELS, _gsc_sun_hard = table([
    ("centre of the disc", 0.0, _RS, _RH),
    ("inside the disc edge", 0.99 * _RS, _RS, _RH),
    ("halo just outside the disc", 1.01 * _RS, _RS, _RH),
    ("halo half way", 0.5 * (_RS + _RH), _RS, _RH),
    ("beyond the halo: 0", 2.0 * _RH, _RS, _RH),
    ("no sun (TIR angle pi/2): 0", GSC_NO_SUN, _RS, _RH),
], ("angle", "sun_radius", "halo_radius"))


_SURFACE_DEFINES = TWIN_SURFACE.defines()
TWIN_SPECS = {
    "water_height": spec(_surface_sample, _surface_hard, _SURFACE_LABELS, 2e-6, "caustics/water_surface.glsl",
                          defines=_SURFACE_DEFINES),
    "water_gradient": spec(_surface_sample, _surface_hard, _SURFACE_LABELS, 5e-5, "caustics/water_surface.glsl",
                            defines=_SURFACE_DEFINES),
    "water_normal": spec(_surface_sample, _surface_hard, _SURFACE_LABELS, 5e-5, "caustics/water_surface.glsl",
                          defines=_SURFACE_DEFINES),
    "refract_to_floor": spec(_floor_sample, _floor_hard, _FLOOR_LABELS, 2e-5, "caustics/refract_to_floor.glsl",
                              rtol=2e-5),
    "caustic_weight": spec(_weight_sample, _weight_hard, _WEIGHT_LABELS, 2e-6, "caustics/caustic_irradiance.glsl",
                            rtol=1e-5),
    "area_ratio": spec(_ratio_sample, _ratio_hard, _RATIO_LABELS, 1e-6, "caustics/area_ratio.glsl", rtol=1e-5),
    "triangle_area_ratio": spec(_triangle_sample, _triangle_hard, _TRIANGLE_LABELS, 1e-6,
                                 "caustics/area_ratio.glsl", rtol=2e-3),
    "triangle_pixel_overlap": spec(_overlap_sample, _overlap_hard, _OVERLAP_LABELS, 2e-5,
                                    "caustics/pixel_coverage.glsl", rtol=1e-4),
    "barycentric_weights": spec(_bary_sample, _bary_hard, _BARY_LABELS, 2e-6, "caustics/pixel_coverage.glsl",
                                rtol=1e-5),
    "gsc_angle": spec(_gsc_angle_sample, _gsc_angle_hard, _GSC_ANGLE_LABELS, 2e-6, "caustics/gsc_sun.glsl",
                       rtol=1e-5),
    "gsc_sun": spec(_gsc_sun_sample, _gsc_sun_hard, _GSC_SUN_LABELS, 1e-6, "caustics/gsc_sun.glsl"),
}
"""Cross-language test registry: GLSL function name -> how to compare it with its twin."""
