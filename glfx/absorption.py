"""Float64 twins of Beer-Lambert absorption (slide "Transmittance": a colour at a depth; PHYSICS.md
section 5 and statement 7). Chunk: ``shaders/optics/beer_lambert.glsl``.

Conventions (CONVENTIONS.md, PHYSICS.md section 0): ``I`` points toward the surface, ``N`` is the unit
normal on the incident side, ``eta = n1 / n2`` as in GLSL ``refract``, ``cos_i = -dot(N, I)``. Material
parameters are validated (``ValueError`` says what and why); per-element inputs are not (NaN in, NaN out).
The cross-language test's inputs and tolerances are in :mod:`glfx.twin_specs`.
"""
from __future__ import annotations

import warnings

import numpy as np

from .numerics import f64 as _f64, non_negative as _non_negative, per_channel as _per_channel, positive as _positive


ABSORPTION_COLOR_MIN = 1e-4
"""Lower clamp for absorption colours: ln(0) is -inf (PHYSICS.md statement 7)."""

BEER_LAMBERT_MAX_EXPONENT = 80.0
"""Cap on sigma*d: exp(-80) ~ 1.8e-35 is still a normal float32 (PHYSICS.md section 5)."""


def absorption_sigma(color, depth):
    """Absorption coefficient from a transmittance colour reached at a depth.

    ``sigma = -ln(clamp(color, 1e-4, 1)) / depth`` per channel (glTF KHR_materials_volume's
    attenuationColor / attenuationDistance), so that ``beer_lambert(sigma, depth) == color``.
    Colours must already be LINEAR (decode pickers with :func:`hex_to_linear`).  A
    component below 1e-4 (pure black) is clamped and a ``UserWarning`` is issued, which
    keeps sigma finite (sigma = inf would give inf * 0 = NaN at d = 0).
    CPU only: sigma is uploaded as a uniform.

    Source: PHYSICS.md statement 7; Khronos glTF KHR_materials_volume.

    Parameters
    ----------
    color : array_like (..., 3) or scalar, float64, linear transmittance in [0, 1].
    depth : array_like (...) or scalar, float64, scene units, distance where T = color, > 0.

    Returns
    -------
    ndarray, shape of color broadcast with depth, float64, 1/scene units, >= 0 and finite.
    """
    c = _f64(color)
    if np.any(np.isnan(c)):
        raise ValueError("absorption colour contains NaN")
    if np.any(c > 1.0):
        raise ValueError(f"absorption colour components must be <= 1 (a transmittance), got {np.max(c)!r}")
    if np.any(c < 0.0):
        raise ValueError(f"absorption colour components must be >= 0 (a transmittance), got {np.min(c)!r}")
    depth = _positive("depth", depth, "absorption_depth: the distance at which T equals the colour")
    if np.any(c < ABSORPTION_COLOR_MIN):
        warnings.warn(
            f"absorption colour component below {ABSORPTION_COLOR_MIN} clamped to it "
            "(ln(0) is -inf); the medium is nearly opaque in that channel",
            UserWarning, stacklevel=2)
    clamped = np.clip(c, ABSORPTION_COLOR_MIN, 1.0)
    return np.maximum(-np.log(clamped), 0.0) / _per_channel("color", c, depth)


BEER_LAMBERT_MAX_PATH = 3.0e38
"""Path lengths are capped here (a finite float32), so no medium transmits everything along any path."""


def beer_lambert(sigma, d):
    """Beer-Lambert transmittance ``T = exp(-min(sigma * max(d, 0), 80))`` per channel.

    ``d < 0`` (rasterisation noise) counts as 0, so ``d = 0`` and ``sigma = 0`` give
    T = 1 exactly; the cap at 80 keeps T a normal float32 (exp(-88) is denormal).
    ``d`` is capped at ``BEER_LAMBERT_MAX_PATH`` = 3e38, so ``sigma = 0`` (no medium) gives
    T = 1 even for ``d = inf``: exp(-0 * inf) is defined as 1.  The GLSL chunk does the same.

    Source: Beer-Lambert law; PHYSICS.md section 5.

    Parameters
    ----------
    sigma : array_like (..., 3) or scalar, float64, 1/scene units, >= 0 and finite.
    d : array_like (...) or scalar, float64, scene units, path length (clamped at >= 0).

    Returns
    -------
    ndarray float64 in [exp(-80), 1], shape of sigma broadcast with d.
    """
    sigma = _non_negative("sigma", sigma, "an absorption coefficient; clamp colours with absorption_sigma")
    d = np.minimum(np.maximum(_f64(d), 0.0), BEER_LAMBERT_MAX_PATH)
    d = _per_channel("sigma", sigma, d)
    with np.errstate(over="ignore"):
        return np.exp(-np.minimum(sigma * d, BEER_LAMBERT_MAX_EXPONENT))
