"""How each GLSL function is held to its float64 twin: inputs, hard cases and tolerances.

The twins live in the slide modules (``glfx.refraction``, ``glfx.fresnel``, ``glfx.envmap``, ...);
the tables that test them live here, one module per twin module, so a twin module holds only
twins. Each module ``glfx.twin_specs.<stem>`` names its twin module in ``TWINS`` and has a
``TWIN_SPECS`` dict::

    TWIN_SPECS[name] = {
        "sample": sample(rng, n) -> {argument: array}, n seeded random rows,
        "hard": hard() -> {argument: array}, one row per named hard case,
        "hard_labels": the hard cases' names, in row order,
        "atol", "rtol": |glsl - twin| <= atol + rtol |twin| is required (the GLSL runs in float32),
        "chunk": the chunk that defines ``name`` (None for a GLSL built-in),
        "defines": optional compile-time defines the chunk needs,
        "textures": optional textures() -> {sampler uniform: (H, W, C) array}, bound for the GLSL
                    and passed to the twin as keyword arguments of the same names,
    }

tests/test_twins.py walks :func:`registry` through :func:`glfx.glsl.evaluate`. Every input is
on the float32 grid (:func:`f32`), so the GPU sees exactly the twin's inputs and a comparison
measures only float32 arithmetic. This module is the shared helper of the tables.
"""
from __future__ import annotations

import importlib
import math

import numpy as np

MODULES = ("refraction", "fresnel", "absorption", "envmap", "thickness", "multiple_refraction", "caustics", "sss", "envmap_irradiance")
"""The spec modules, by stem (``glfx.twin_specs.<stem>``)."""

TINY = 1e-40
"""A float32 denormal (FLT_MIN is 1.2e-38); the GPU may flush it to zero."""
UP = (0.0, 1.0, 0.0)
DOWN = (0.0, -1.0, 0.0)

K_MARGIN = 5e-3
"""Random rows keep |k| >= K_MARGIN max(eta^2, 1) from the critical angle (k = cos^2 theta_t)."""
MATCH_MARGIN = 2e-2
"""Random index pairs are exactly matched or at least this far apart."""


def f32(a):
    """Round to the float32 grid (returned as float64): both languages then see the same inputs."""
    return np.asarray(a, dtype=np.float64).astype(np.float32).astype(np.float64)


def f32_grid(arrays: dict) -> dict:
    """:func:`f32` of every value of ``arrays``."""
    return {k: f32(v) for k, v in arrays.items()}


def unit(rng, n):
    """``n`` random unit 3-vectors, (n, 3) float64."""
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def table(rows, names):
    """A hard-case table ``[(label, value, ...), ...]`` -> ``(labels, hard)``, ``hard()`` giving
    ``{name: float64 array on the float32 grid}`` with one row per case."""
    labels = tuple(r[0] for r in rows)

    def hard():
        return {name: f32(np.array([r[1 + i] for r in rows], dtype=np.float64)) for i, name in enumerate(names)}
    return labels, hard


def spec(sample, hard, labels, atol, chunk, rtol=0.0, defines=None, textures=None) -> dict:
    """One ``TWIN_SPECS`` entry (see the module docstring)."""
    s = {"sample": sample, "hard": hard, "hard_labels": labels, "atol": atol, "rtol": rtol, "chunk": chunk}
    if defines:
        s["defines"] = defines
    if textures:
        s["textures"] = textures
    return s


def incident(theta_deg, length=1.0):
    """Incident direction at ``theta`` degrees from the normal (0, 1, 0), in the x-y plane."""
    t = math.radians(theta_deg)
    return (length * math.sin(t), -length * math.cos(t), 0.0)


def near_critical(eta, k):
    """Incidence angle (degrees) where ``1 - eta^2 sin^2 = k``, for eta > 1."""
    return math.degrees(math.asin(math.sqrt((1.0 - k) / (eta * eta))))


def near_critical_band(k, eta):
    """Rows too close to the critical angle to compare in float32.

    The float32 error of k grows like eta^2 (k = 1 - eta^2 sin^2), and sqrt(k) turns an error dk
    into dk / (2 sqrt(k)), so the band is |k| < K_MARGIN max(eta^2, 1).
    """
    return np.abs(k) < K_MARGIN * np.maximum(eta * eta, 1.0)


def cos_deg(theta_deg):
    return math.cos(math.radians(theta_deg))


def load(stem: str):
    """The spec module ``glfx.twin_specs.<stem>``."""
    return importlib.import_module(f"{__name__}.{stem}")


def registry() -> dict:
    """``{GLSL function name: (twin module, spec)}`` over every spec module."""
    out = {}
    for stem in MODULES:
        mod = load(stem)
        twins = importlib.import_module(mod.TWINS)
        for name, s in mod.TWIN_SPECS.items():
            if name in out:
                raise RuntimeError(f"twin {name!r} is registered twice ({out[name][0].__name__}, {mod.TWINS})")
            out[name] = (twins, s)
    return out
