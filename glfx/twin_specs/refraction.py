"""Twin specs of the refraction directions (:mod:`glfx.refraction`; built-ins and optics/refract_bec97.glsl).
"""
from __future__ import annotations

import math

import numpy as np

from ..numerics import dot
from . import (DOWN, TINY, UP, f32_grid, incident, near_critical, near_critical_band, spec,
               table, unit)

TWINS = "glfx.refraction"


# TWIN_SPECS[name] describes how to compare the GLSL function `name` with its twin:
#   sample(rng, n) -> {argument name: float64 array}, n random rows ((n,) or (n, 3));
#   hard()         -> {argument name: float64 array}, one row per named hard case;
#   hard_labels    -> tuple of the hard cases' names, in row order;
#   atol, rtol     -> |glsl - twin| <= atol + rtol * |twin| is required (float32 GLSL);
#   chunk          -> the GLSL chunk that defines it (None for GLSL builtins).
# Every input lies on the float32 grid, so the GPU sees exactly the twin's inputs and the
# comparison measures only float32 arithmetic.  Random samples stay out of the places where
# the answer is discontinuous or ill-conditioned in float32:
#   - the critical angle, |k| < K_MARGIN max(eta^2, 1) (see near_critical_band): refract
#     jumps from a unit tangent to the zero vector there and sqrt(k) has infinite slope;
#   - nearly equal indices, 0 < |n1 - n2| < MATCH_MARGIN: the grazing reflectance climbs
#     from 0 to 1 within about |1 - eta| of cos_i = 0, next to the early-out |n1 - n2| < 1e-6;
#   - dot(Nref, I) within 1e-3 of 0 for faceforward.
# Exactly-critical inputs are therefore not hard cases; the near-critical ones sit at a
# stated distance (k = +-4e-3 for n = 1.5), checked against a float32 emulation of the twins
# (worst error a third of atol or less).  refract_bec97_slide's result grows like n, hence
# its larger atol.
_REFRACT_ROWS = [
    ("normal incidence, air to glass", incident(0.0), UP, 1 / 1.5),
    ("normal incidence, glass to air", incident(0.0), UP, 1.5),
    ("45 deg, air to glass", incident(45.0), UP, 1 / 1.5),
    ("grazing 89.9 deg, air to glass", incident(89.9), UP, 1 / 1.5),
    ("exactly grazing, air to glass", incident(90.0), UP, 1 / 1.5),
    ("exactly grazing, glass to air (TIR)", (1.0, 0.0, 0.0), UP, 1.5),
    ("just below critical, glass to air (k=+4e-3)", incident(near_critical(1.5, 4e-3)), UP, 1.5),
    ("just above critical, glass to air (k=-4e-3, TIR)", incident(near_critical(1.5, -4e-3)), UP, 1.5),
    ("TIR 60 deg, glass to air", incident(60.0), UP, 1.5),
    ("eta = 1, N facing I (returns I)", incident(30.0), UP, 1.0),
    ("eta = 1, N facing away (returns reflect(I, N))", incident(30.0), DOWN, 1.0),
    ("N facing away, air to glass", incident(30.0), DOWN, 1 / 1.5),
    ("non-normalised I (|I| = 2) and N (|N| = 0.5)", incident(30.0, 2.0), (0.0, 0.5, 0.0), 1 / 1.5),
    ("air to diamond 2.42, 70 deg", incident(70.0), UP, 1 / 2.42),
    ("diamond 2.42 to air, 20 deg (below critical 24.4)", incident(20.0), UP, 2.42),
    ("diamond 2.42 to air, 30 deg (TIR)", incident(30.0), UP, 2.42),
    ("air to index 4.0, 80 deg", incident(80.0), UP, 1 / 4.0),
    ("index 4.0 to air, 12 deg (below critical 14.5)", incident(12.0), UP, 4.0),
    ("index 4.0 to air, 20 deg (TIR)", incident(20.0), UP, 4.0),
    ("denormal components in I and N", (TINY, -1.0, TINY), (TINY, 1.0, 0.0), 1 / 1.5),
    ("denormal-length I", tuple(TINY * x for x in incident(30.0)), UP, 1 / 1.5),
    ("oblique 3-D normal, water to air", (0.6, -0.8, 0.0), (0.0, 0.6, 0.8), 1.333),
]
_REFRACT_LABELS, _refract_hard = table(_REFRACT_ROWS, ("I", "N", "eta"))


def _bec97_hard():
    h = _refract_hard()
    return {"L": -h["I"], "N": h["N"], "n": h["eta"]}


def _refract_sample(rng, n):
    I = unit(rng, n)
    N = unit(rng, n)
    # mostly the conventional orientation (N on the incident side), some facing away
    flip = (dot(N, I) > 0.0) & (rng.random(n) < 0.8)
    N[flip] = -N[flip]
    d = dot(N, I)
    eta = np.exp(rng.uniform(math.log(0.25), math.log(4.0), n))
    while True:
        bad = near_critical_band(1.0 - eta * eta * (1.0 - d * d), eta)
        if not bad.any():
            break
        eta[bad] = np.exp(rng.uniform(math.log(0.25), math.log(4.0), int(bad.sum())))
    return f32_grid({"I": I, "N": N, "eta": eta})


def _bec97_sample(rng, n):
    s = _refract_sample(rng, n)
    return {"L": -s["I"], "N": s["N"], "n": s["eta"]}


_REFLECT_ROWS = [
    ("normal incidence", incident(0.0), UP),
    ("45 deg", incident(45.0), UP),
    ("exactly grazing", incident(90.0), UP),
    ("N facing away", incident(30.0), DOWN),
    ("non-normalised I and N", incident(30.0, 2.0), (0.0, 0.5, 0.0)),
    ("zero I", (0.0, 0.0, 0.0), UP),
    ("denormal components", (TINY, -1.0, TINY), (TINY, 1.0, 0.0)),
    ("oblique 3-D normal", (0.6, -0.8, 0.0), (0.0, 0.6, 0.8)),
]
_REFLECT_LABELS, _reflect_hard = table(_REFLECT_ROWS, ("I", "N"))


def _reflect_sample(rng, n):
    I = unit(rng, n)
    N = unit(rng, n)
    return f32_grid({"I": I, "N": N})


_FACEFORWARD_ROWS = [
    ("Nref faces I (keeps N)", (0.0, 0.0, 1.0), incident(30.0), UP),
    ("Nref faces away (flips N)", (0.0, 0.0, 1.0), incident(30.0), DOWN),
    ("dot(Nref, I) exactly 0 (flips N, as GLSL)", UP, (1.0, 0.0, 0.0), UP),
    ("N differs from Nref", (0.6, 0.8, 0.0), incident(10.0), UP),
    ("non-normalised N", (0.0, 3.0, 0.0), incident(10.0), DOWN),
    ("denormal components", (TINY, 1.0, TINY), (TINY, -1.0, 0.0), UP),
]
_FACEFORWARD_LABELS, _faceforward_hard = table(_FACEFORWARD_ROWS, ("N", "I", "Nref"))


def _faceforward_sample(rng, n):
    N = unit(rng, n)
    I = unit(rng, n)
    Nref = unit(rng, n)
    while True:
        bad = np.abs(dot(Nref, I)) < 1e-3
        if not bad.any():
            break
        Nref[bad] = unit(rng, int(bad.sum()))
    return f32_grid({"N": N, "I": I, "Nref": Nref})


TWIN_SPECS = {
    "reflect": spec(_reflect_sample, _reflect_hard, _REFLECT_LABELS, 1e-5, None),
    "refract": spec(_refract_sample, _refract_hard, _REFRACT_LABELS, 2e-5, None),
    "faceforward": spec(_faceforward_sample, _faceforward_hard, _FACEFORWARD_LABELS, 1e-6, None),
    "refract_bec97": spec(_bec97_sample, _bec97_hard, _REFRACT_LABELS, 2e-5,
                           "optics/refract_bec97.glsl"),
    "refract_bec97_slide": spec(_bec97_sample, _bec97_hard, _REFRACT_LABELS, 5e-5,
                                 "optics/refract_bec97.glsl"),
}
