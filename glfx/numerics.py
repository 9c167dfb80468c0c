"""Small float64 helpers shared by the twin modules (one copy of each, instead of one per module).

Twins are vectorised over leading axes (a vector is an array whose last axis has length 3).
The validators raise ``ValueError`` that names the quantity and says why it must hold; they are
for material parameters, not per-element inputs (NaN in gives NaN out there).
"""
from __future__ import annotations

import numpy as np

IOR_WHY = "a refractive index; air is 1.0"
ETA_WHY = "eta = n1/n2 is a ratio of refractive indices"


def f64(x):
    """``x`` as a float64 array."""
    return np.asarray(x, dtype=np.float64)


def vec3(name, x):
    """``x`` as float64 with a last axis of 3, or a ValueError naming ``name``."""
    a = f64(x)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"{name} must be a 3-vector (last axis of length 3), got shape {a.shape}")
    return a


def dot(a, b):
    """Dot product over the last axis."""
    return np.sum(a * b, axis=-1)


def smoothstep(e0, e1, x):
    """GLSL ``smoothstep``: 0 below e0, 1 above e1, a cubic in between."""
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def safe_div(num, den):
    """``num / den`` with 0 denominators replaced by 1 (the caller selects those rows away)."""
    return num / np.where(den == 0.0, 1.0, den)


def per_channel(name, v, s):
    """Broadcast a per-element scalar ``s`` against ``v`` (scalar or RGB, as GLSL ``vec3 * float``)."""
    if v.ndim == 0:
        return s
    if v.shape[-1] != 3:
        raise ValueError(f"{name} must be a scalar or an RGB vector (last axis 3), got shape {v.shape}")
    return s[..., None] if s.ndim > 0 else s


def finite(name, x, why):
    """``x`` as float64, or a ValueError when it holds NaN or inf."""
    a = f64(x)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got NaN or inf ({why})")
    return a


def positive(name, x, why):
    """``x`` as float64, finite and > 0, or a ValueError saying why it must be."""
    a = finite(name, x, why)
    if np.any(a <= 0.0):
        raise ValueError(f"{name} must be > 0, got {np.min(a)!r} ({why})")
    return a


def non_negative(name, x, why):
    """``x`` as float64, finite and >= 0, or a ValueError saying why it must be."""
    a = finite(name, x, why)
    if np.any(a < 0.0):
        raise ValueError(f"{name} must be >= 0, got {np.min(a)!r} ({why})")
    return a


def in_range(name, x, lo, hi, why):
    """``x`` as float64, finite and within [lo, hi], or a ValueError saying why it must be."""
    a = finite(name, x, why)
    if np.any((a < lo) | (a > hi)):
        bad = a[(a < lo) | (a > hi)].flat[0]
        raise ValueError(f"{name} must lie in [{lo}, {hi}], got {bad!r} ({why})")
    return a
