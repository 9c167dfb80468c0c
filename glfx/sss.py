"""Float64 twins of the subsurface-scattering chunks (``shaders/sss/*.glsl``), PHYSICS.md section 8.

Each function here has a GLSL function of the same name and argument order; :data:`TWIN_SPECS`
tells the cross-language test (tests/test_twins.py) how to compare them through
:func:`glfx.glsl.evaluate`. The slide-level formulas with twins in :mod:`glfx.optics`
(``wrap_diffuse``, ``jensen_fdr``, ``dipole_rd``, ``dipole_total_reflectance``,
``scattering_albedo``, ``reduced_albedo``) are used, not repeated; ``jensen_fdr`` is registered
here because its GLSL lives beside ``dipole_rd`` in ``optics/dipole.glsl``.

The rungs of ``sss=`` (glfx/passes/sss.py) are built from these pieces:

- ``wrap``: :func:`glfx.optics.wrap_diffuse` plus Green's :func:`scatter_band`;
  :func:`wrap_diffuse_normalised` is Hill's energy-conserving variant (shown, not a rung);
- ``frostbite``: :func:`frostbite_back_light` times a local translucency;
- ``depth-map``: :func:`light_space` and :func:`depth_map_path`;
- ``dipole``: :func:`dipole_profile` and :func:`dipole_cumulative` from the precomputed
  :func:`dipole_coefficients`.
"""
from __future__ import annotations

import math

import numpy as np

from . import optics
from .optics import _TINY, _f32_grid, _table, _unit, jensen_fdr  # the twins' input helpers

__all__ = ["wrap_diffuse_normalised", "scatter_band", "frostbite_back_light", "light_space",
           "depth_map_path", "dipole_coefficients", "dipole_profile", "dipole_cumulative",
           "jensen_fdr", "TWIN_SPECS"]


def _f64(x):
    return np.asarray(x, dtype=np.float64)


def _positive(name, x, why):
    a = _f64(x)
    if not np.all(np.isfinite(a)) or np.any(a <= 0.0):
        raise ValueError(f"{name} must be finite and > 0 ({why}); got {a.ravel()[:3].tolist()}")
    return a


def _dot(a, b):
    return np.sum(a * b, axis=-1)


# ----------------------------------------------------------------------------- wrap lighting

def wrap_diffuse_normalised(n_dot_l, w):
    """Energy-conserving wrap lighting, ``max(0, (N.L + w) / (1 + w)^2)``.

    Green's wrap ``(N.L + w)/(1 + w)`` integrates to ``pi (1 + w)`` over the sphere of
    directions, Lambert's cosine to ``pi``; dividing once more by ``1 + w`` restores Lambert's
    total (Hill 2011, "Righting Wrap").

    Parameters
    ----------
    n_dot_l : array_like (...), float64, unitless, dot(N, L) in [-1, 1].
    w : array_like (...), float64, unitless, wrap amount in [0, 1] (0 is Lambert).

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    return optics.wrap_diffuse(n_dot_l, w) / (1.0 + _f64(w))


def scatter_band(diffuse, width):
    """Green's scatter band near the terminator, ``smoothstep(0, W, D) (1 - smoothstep(W, 2W, D))``.

    The chapter writes the second factor ``smoothstep(2W, W, D)``; GLSL leaves ``smoothstep``
    undefined for edge0 >= edge1, and ``1 - smoothstep(W, 2W, D)`` is the same curve written
    within the specification. The band rises from 0 at D = 0 to 1 at D = W and falls back to 0
    at D = 2W, where D is the wrapped diffuse term.

    Parameters
    ----------
    diffuse : array_like (...), float64, unitless, the wrapped diffuse term D in [0, 1].
    width : array_like (...), float64, unitless, band half-width W > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    d = _f64(diffuse)
    w = _positive("width", width, "the scatter band's half-width in units of the diffuse term")
    return _smoothstep(0.0, w, d) * (1.0 - _smoothstep(w, 2.0 * w, d))


def _smoothstep(e0, e1, x):
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


# ----------------------------------------------------------------------------- Frostbite

def frostbite_back_light(V, L, N, distortion, power, scale):
    """Barre-Brisebois & Bouchard's back light, ``saturate(V . -(L + N delta))^p * scale``.

    ``L + N delta`` is the light vector bent toward the surface normal by the distortion delta
    and, as in the original, not renormalised (which also keeps ``L = -N delta`` finite).

    Parameters
    ----------
    V : array_like (..., 3), float64, unit vector from the surface toward the eye.
    L : array_like (..., 3), float64, unit vector from the surface toward the light.
    N : array_like (..., 3), float64, unit outward normal.
    distortion : array_like (...), float64, unitless, delta >= 0.
    power : array_like (...), float64, unitless, p > 0.
    scale : array_like (...), float64, unitless, >= 0.

    Returns
    -------
    ndarray (...) float64 in [0, scale].
    """
    V, L, N = (_f64(x) for x in (V, L, N))
    p = _positive("power", power, "the exponent of the back-light lobe")
    x = np.clip(-_dot(V, L + N * _f64(distortion)[..., None]), 0.0, 1.0)
    return x ** p * _f64(scale)


# ----------------------------------------------------------------------------- Green's depth map

def light_space(P, origin, right, up, direction, extent):
    """Orthographic light space of a directional light: ``(u, v, depth)``.

    ``u = 0.5 + 0.5 dot(P - o, right) / extent``, ``v`` likewise with ``up``, and
    ``depth = dot(P - o, direction)``, the linear distance travelled from the light's plane through
    ``o`` (PHYSICS.md section 8: linear distance, orthographic for a directional light).

    Parameters
    ----------
    P : array_like (..., 3), float64, world position.
    origin : array_like (..., 3), float64, centre of the light's plane, world units.
    right, up : array_like (..., 3), float64, unit axes of the plane.
    direction : array_like (..., 3), float64, unit direction the light travels.
    extent : array_like (...), float64, half-size of the map, world units, > 0.

    Returns
    -------
    ndarray (..., 3) float64: u and v in [0, 1] inside the map, depth in world units.
    """
    d = _f64(P) - _f64(origin)
    e = _positive("extent", extent, "the light map's half-size")
    return np.stack([0.5 + 0.5 * _dot(d, _f64(right)) / e, 0.5 + 0.5 * _dot(d, _f64(up)) / e,
                     _dot(d, _f64(direction))], axis=-1)


def depth_map_path(depth, d_in):
    """Green's distance travelled inside the object, ``s = max(0, depth - d_in)``.

    ``depth`` is the shaded point's distance from the light's plane and ``d_in`` the stored
    distance to the first surface the light meets; the bias of the map can make the
    difference negative on the lit side, hence the clamp.

    Parameters
    ----------
    depth : array_like (...), float64, world units.
    d_in : array_like (...), float64, world units.

    Returns
    -------
    ndarray (...) float64 >= 0, world units.
    """
    return np.maximum(_f64(depth) - _f64(d_in), 0.0)


# ----------------------------------------------------------------------------- dipole

def dipole_coefficients(sigma_a, sigma_s_prime, eta):
    """Jensen's dipole constants per channel, derived in float64 for upload.

    Parameters
    ----------
    sigma_a : array_like (...), float64, 1/length, >= 0.
    sigma_s_prime : array_like (...), float64, 1/length, >= 0; sigma_a + sigma_s' > 0.
    eta : array_like (...), float64, unitless, relative index in [1, 3].

    Returns
    -------
    dict of ndarray (...) float64
        ``sigma_tr = sqrt(3 sigma_a sigma_t')`` (1/length), ``z_r = 1/sigma_t'`` and
        ``z_v = z_r (1 + 4A/3)`` (length), ``alpha_prime = sigma_s'/sigma_t'``.
    """
    alpha = optics.reduced_albedo(sigma_a, sigma_s_prime)
    sigma_t = _f64(sigma_a) + _f64(sigma_s_prime)
    f = jensen_fdr(eta)
    A = (1.0 + f) / (1.0 - f)
    z_r = 1.0 / sigma_t
    return {"sigma_tr": np.sqrt(3.0 * _f64(sigma_a) * sigma_t), "z_r": z_r,
            "z_v": z_r * (1.0 + 4.0 / 3.0 * A), "alpha_prime": alpha}


def _pole_terms(r, sigma_tr, z):
    d = np.sqrt(r * r + z * z)
    return d, np.exp(-sigma_tr * d)


def dipole_profile(r, sigma_tr, z_r, z_v, alpha_prime):
    """Jensen's R_d(r) from precomputed coefficients, per channel.

    ``R_d = alpha'/(4 pi) sum_{z in (z_r, z_v)} z (1 + sigma_tr d) e^(-sigma_tr d) / d^3``,
    ``d = sqrt(r^2 + z^2)``; equal to :func:`glfx.optics.dipole_rd`.

    Parameters
    ----------
    r : array_like (...), float64, length, >= 0.
    sigma_tr, z_r, z_v, alpha_prime : array_like (..., 3), float64
        From :func:`dipole_coefficients` (1/length, length, length, unitless); z_r, z_v > 0.

    Returns
    -------
    ndarray (..., 3) float64 >= 0, 1/length^2.
    """
    r = _f64(r)[..., None]
    s = _f64(sigma_tr)
    total = 0.0
    for z in (_positive("z_r", z_r, "the real source's depth"), _positive("z_v", z_v, "the virtual source's height")):
        d, e = _pole_terms(r, s, z)
        total = total + z * (1.0 + s * d) * e / (d * d * d)
    return _f64(alpha_prime) / (4.0 * math.pi) * total


def dipole_cumulative(r, sigma_tr, z_r, z_v, alpha_prime):
    """The dipole's reflectance within radius r, ``P(r) = int_0^r R_d(r') 2 pi r' dr'``, closed form.

    With ``d' = r' dr' / d`` and ``d/dd (-e^(-sigma d)/d) = (1 + sigma d) e^(-sigma d)/d^2``:
    ``P(r) = alpha'/2 sum_z (e^(-sigma_tr z) - z e^(-sigma_tr d)/d)``. ``P(inf)`` is
    :func:`glfx.optics.dipole_total_reflectance`. The dipole rung uses it for the disc around the
    shaded point, where point samples of the 1/r^3 peak would be poor.

    Parameters
    ----------
    r : array_like (...), float64, length, >= 0.
    sigma_tr, z_r, z_v, alpha_prime : array_like (..., 3), float64, as :func:`dipole_profile`.

    Returns
    -------
    ndarray (..., 3) float64 in [0, P(inf)], unitless.
    """
    r = _f64(r)[..., None]
    s = _f64(sigma_tr)
    total = 0.0
    for z in (_positive("z_r", z_r, "the real source's depth"), _positive("z_v", z_v, "the virtual source's height")):
        d, e = _pole_terms(r, s, z)
        total = total + np.exp(-s * z) - z * e / d
    return 0.5 * _f64(alpha_prime) * total


# ----------------------------------------------------------------------------- registry

_WRAP_N_ROWS = [
    ("Lambert (w = 0), lit", 0.5, 0.0),
    ("Lambert (w = 0), facing away", -0.5, 0.0),
    ("full wrap (w = 1), back side", -1.0, 1.0),
    ("n_dot_l = -w (terminator)", -0.25, 0.25),
    ("n_dot_l = 1, w = 1 (1/2)", 1.0, 1.0),
    ("denormal n_dot_l", _TINY, 0.0),
]
_WRAP_N_LABELS, _wrap_n_hard = _table(_WRAP_N_ROWS, ("n_dot_l", "w"))


def _wrap_n_sample(rng, n):
    return _f32_grid({"n_dot_l": rng.uniform(-1.0, 1.0, n), "w": rng.random(n)})


_BAND_ROWS = [
    ("D = 0 (band starts)", 0.0, 0.3),
    ("D = W (peak, 1)", 0.3, 0.3),
    ("D = 2W (band ends)", 0.6, 0.3),
    ("D beyond 2W", 0.9, 0.3),
    ("narrow band W = 1e-3 at its peak", 1e-3, 1e-3),
    ("wide band W = 0.5, D = 1", 1.0, 0.5),
    ("denormal D", _TINY, 0.2),
]
_BAND_LABELS, _band_hard = _table(_BAND_ROWS, ("diffuse", "width"))


def _band_sample(rng, n):
    return _f32_grid({"diffuse": rng.random(n), "width": rng.uniform(0.02, 0.5, n)})


_FB_ROWS = [
    ("light straight behind, no distortion", (0, 0, 1), (0, 0, -1), (0, 0, 1), 0.0, 4.0, 1.0),
    ("light in front (no back light)", (0, 0, 1), (0, 0, 1), (0, 0, 1), 0.2, 4.0, 1.0),
    ("L = -N delta (bent vector is zero)", (0, 0, 1), (0, 0, -1), (0, 0, 1), 1.0, 2.0, 1.0),
    ("grazing view, distortion 0.5", (1, 0, 0), (-0.6, 0.0, -0.8), (0, 0, 1), 0.5, 3.0, 2.0),
    ("power 1, scale 0", (0, 0, 1), (0, 0, -1), (0, 1, 0), 0.3, 1.0, 0.0),
    ("high power 64", (0, 0.6, 0.8), (0, 0, -1), (0, 0, 1), 0.1, 64.0, 1.0),
]
_FB_LABELS, _fb_hard = _table(_FB_ROWS, ("V", "L", "N", "distortion", "power", "scale"))


def _fb_sample(rng, n):
    return _f32_grid({"V": _unit(rng, n), "L": _unit(rng, n), "N": _unit(rng, n),
                      "distortion": rng.uniform(0.0, 1.0, n), "power": rng.uniform(0.5, 16.0, n),
                      "scale": rng.uniform(0.0, 4.0, n)})


_LS_ROWS = [
    ("the plane's centre", (0, 0, 0), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), 1.0),
    ("a corner of the map", (1, 1, 0.5), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), 1.0),
    ("behind the plane (negative depth)", (0.2, 0.1, -0.3), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), 2.0),
    ("oblique light, far origin", (0.3, -0.2, 0.5), (0, 4, 0), (1, 0, 0), (0, 0, 1), (0, -1, 0), 1.5),
]
_LS_LABELS, _ls_hard = _table(_LS_ROWS, ("P", "origin", "right", "up", "direction", "extent"))


def _ls_sample(rng, n):
    d = _unit(rng, n)
    helper = np.where(np.abs(d[:, 1:2]) > 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    right = np.cross(d, helper)
    right /= np.linalg.norm(right, axis=-1, keepdims=True)
    up = np.cross(right, d)
    return _f32_grid({"P": rng.uniform(-2, 2, (n, 3)), "origin": rng.uniform(-3, 3, (n, 3)), "right": right,
                      "up": up, "direction": d, "extent": rng.uniform(0.5, 3.0, n)})


_PATH_ROWS = [
    ("on the lit surface (s = 0)", 1.0, 1.0),
    ("behind by bias (clamped to 0)", 0.999, 1.0),
    ("through a unit sphere", 2.0, 0.0),
    ("denormal difference", 1.0, 1.0 - 1e-7),
]
_PATH_LABELS, _path_hard = _table(_PATH_ROWS, ("depth", "d_in"))


def _path_sample(rng, n):
    return _f32_grid({"depth": rng.uniform(0.0, 4.0, n), "d_in": rng.uniform(0.0, 4.0, n)})


def _coeff_rows(sa, ssp, eta):
    c = dipole_coefficients(np.asarray(sa, float), np.asarray(ssp, float), eta)
    return tuple(tuple(float(x) for x in c[k]) for k in ("sigma_tr", "z_r", "z_v", "alpha_prime"))


_WAX = _coeff_rows((0.05, 0.2, 0.6), (8.0, 8.0, 8.0), 1.3)
_MILK = _coeff_rows((0.0014, 0.0025, 0.0142), (0.70, 1.22, 1.90), 1.3)
_CLEAR = _coeff_rows((0.0, 0.0, 0.0), (1.0, 2.0, 4.0), 1.0)
_DARK = _coeff_rows((2.0, 5.0, 9.0), (0.5, 0.5, 0.5), 1.5)
_DIPOLE_ROWS = [
    ("r = 0 (finite: z_r > 0)", 0.0) + _WAX,
    ("denormal r", _TINY) + _WAX,
    ("near the source", 0.05) + _WAX,
    ("a mean free path away", 1.0) + _MILK,
    ("no absorption (sigma_tr = 0)", 0.5) + _CLEAR,
    ("far from the source (tiny values)", 40.0) + _WAX,
    ("strong absorption", 0.2) + _DARK,
]
_DIPOLE_NAMES = ("r", "sigma_tr", "z_r", "z_v", "alpha_prime")
_DIPOLE_LABELS, _dipole_hard = _table(_DIPOLE_ROWS, _DIPOLE_NAMES)


def _dipole_sample(rng, n):
    sa = rng.uniform(0.0, 1.0, (n, 3)) ** 2
    ssp = rng.uniform(0.5, 10.0, (n, 3))
    c = dipole_coefficients(sa, ssp, rng.uniform(1.0, 1.6, (n, 1)))
    return _f32_grid({"r": rng.uniform(0.0, 3.0, n), **c})


_FDR_ROWS = [("eta = 1 (index matched)", 1.0), ("eta = 1.3 (skin, milk)", 1.3), ("eta = 1.5 (glass)", 1.5),
             ("eta = 3 (top of the fit)", 3.0)]
_FDR_LABELS, _fdr_hard = _table(_FDR_ROWS, ("eta",))


def _fdr_sample(rng, n):
    return _f32_grid({"eta": rng.uniform(1.0, 3.0, n)})


def _spec(sample, hard, labels, atol, chunk, rtol=0.0):
    return {"sample": sample, "hard": hard, "hard_labels": labels, "atol": atol, "rtol": rtol, "chunk": chunk}


TWIN_SPECS = {
    "jensen_fdr": _spec(_fdr_sample, _fdr_hard, _FDR_LABELS, 1e-6, "optics/dipole.glsl"),
    "wrap_diffuse_normalised": _spec(_wrap_n_sample, _wrap_n_hard, _WRAP_N_LABELS, 1e-6,
                                     "optics/wrap_diffuse.glsl"),
    "scatter_band": _spec(_band_sample, _band_hard, _BAND_LABELS, 2e-6, "sss/scatter_band.glsl"),
    "frostbite_back_light": _spec(_fb_sample, _fb_hard, _FB_LABELS, 2e-5, "sss/frostbite.glsl", rtol=1e-4),
    "light_space": _spec(_ls_sample, _ls_hard, _LS_LABELS, 2e-6, "sss/light_space.glsl", rtol=1e-6),
    "depth_map_path": _spec(_path_sample, _path_hard, _PATH_LABELS, 1e-6, "sss/light_space.glsl"),
    "dipole_profile": _spec(_dipole_sample, _dipole_hard, _DIPOLE_LABELS, 1e-5, "sss/dipole_profile.glsl",
                            rtol=1e-4),
    "dipole_cumulative": _spec(_dipole_sample, _dipole_hard, _DIPOLE_LABELS, 2e-6, "sss/dipole_profile.glsl",
                               rtol=1e-4),
}
"""Cross-language test registry: GLSL function name -> how to compare it with its twin."""
