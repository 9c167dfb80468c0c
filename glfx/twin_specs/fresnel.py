"""Twin specs of Fresnel reflectance (:mod:`glfx.fresnel`; shaders/optics/fresnel*.glsl,
optics/transmitted_radiance.glsl). See :mod:`glfx.twin_specs.refraction` for the float32 margins.
"""
from __future__ import annotations

import math

import numpy as np

from ..refraction import snell_k
from . import MATCH_MARGIN, TINY, cos_deg, f32_grid, near_critical, near_critical_band, spec, table

TWINS = "glfx.fresnel"


_FRESNEL_ROWS = [
    ("normal incidence, air to glass", 1.0, 1.0, 1.5),
    ("normal incidence, glass to air", 1.0, 1.5, 1.0),
    ("normal incidence, air to water", 1.0, 1.0, 1.333),
    ("normal incidence, air to diamond 2.42", 1.0, 1.0, 2.42),
    ("normal incidence, air to index 4.0", 1.0, 1.0, 4.0),
    ("exactly grazing, air to glass (R = 1)", 0.0, 1.0, 1.5),
    ("exactly grazing, glass to air (TIR)", 0.0, 1.5, 1.0),
    ("denormal cos_i, air to glass", TINY, 1.0, 1.5),
    ("near grazing cos_i = 1e-3, air to glass", 1e-3, 1.0, 1.5),
    ("Brewster angle, air to glass", cos_deg(math.degrees(math.atan(1.5))), 1.0, 1.5),
    ("45 deg, air to glass", cos_deg(45.0), 1.0, 1.5),
    ("just below critical, glass to air (k=+4e-3)", cos_deg(near_critical(1.5, 4e-3)), 1.5, 1.0),
    ("just above critical, glass to air (k=-4e-3, TIR)", cos_deg(near_critical(1.5, -4e-3)), 1.5, 1.0),
    ("TIR 60 deg, glass to air", cos_deg(60.0), 1.5, 1.0),
    ("index matched n1 = n2 = 1.5", 0.5, 1.5, 1.5),
    ("index matched at grazing (0/0 guarded)", 0.0, 1.5, 1.5),
    ("glass 1.5 to water 1.333, 30 deg", cos_deg(30.0), 1.5, 1.333),
    ("glass 1.5 to water 1.333, 72.5 deg (TIR)", 0.3, 1.5, 1.333),
    ("diamond 2.42 to air, 20 deg (below critical 24.4)", cos_deg(20.0), 2.42, 1.0),
    ("diamond 2.42 to air, 30 deg (TIR)", cos_deg(30.0), 2.42, 1.0),
    ("air to index 4.0, 80 deg", cos_deg(80.0), 1.0, 4.0),
    ("index 4.0 to air, 12 deg (below critical 14.5)", cos_deg(12.0), 4.0, 1.0),
    ("index 4.0 to air, 20 deg (TIR)", cos_deg(20.0), 4.0, 1.0),
    ("cos_i one float32 ulp above 1 (clamped)", 1.0000001192092896, 1.0, 1.5),
    ("negative cos_i (clamped to grazing)", -0.25, 1.0, 1.5),
]
_FRESNEL_LABELS, _fresnel_hard = table(_FRESNEL_ROWS, ("cos_i", "n1", "n2"))


def _fresnel_sample(rng, n):
    cos_i = rng.random(n)
    from_air = rng.random(n) < 0.5
    other = rng.uniform(1.0, 4.0, n)
    n1 = np.where(from_air, 1.0, rng.uniform(1.0, 2.5, n))
    n2 = np.where(from_air, other, rng.uniform(1.0, 2.5, n))
    swap = rng.random(n) < 0.5
    n1, n2 = np.where(swap, n2, n1), np.where(swap, n1, n2)
    n2 = np.where(np.abs(n1 - n2) < MATCH_MARGIN, n1, n2)  # exactly matched, or clearly not
    while True:
        bad = (n1 > n2) & near_critical_band(snell_k(cos_i, n1 / n2), n1 / n2)
        if not bad.any():
            break
        cos_i[bad] = rng.random(int(bad.sum()))
    return f32_grid({"cos_i": cos_i, "n1": n1, "n2": n2})


# The slide's sin/tan forms (teaching chunks, optics/fresnel_slide.glsl). Both are NaN by design
# at theta = 0 (0/0) and where the arcsin argument exceeds 1 (tests/test_fresnel.py shows it), so
# the hard cases stop short of those points: tiny theta, and just below the critical angle.
# Random samples keep the arcsin argument below 0.98 (asin has infinite slope at 1) and
# theta >= 0.05 rad.
_SIN_TAN_ROWS = [
    ("tiny theta 1e-3, air to glass (close to R0 = 0.04)", 1e-3, 1.5),
    ("45 deg, air to glass", math.radians(45.0), 1.5),
    ("Brewster angle, air to glass (tan ratio -> 0)", math.atan(1.5), 1.5),
    ("near grazing 89 deg, air to glass", math.radians(89.0), 1.5),
    ("glass to air 30 deg (below critical 41.8)", math.radians(30.0), 1 / 1.5),
    ("glass to air 40 deg (just below critical 41.8)", math.radians(40.0), 1 / 1.5),
    ("air to diamond 2.42, 70 deg", math.radians(70.0), 2.42),
    ("air to index 4.0, 80 deg", math.radians(80.0), 4.0),
    ("n = 1, 30 deg (R = 0)", math.radians(30.0), 1.0),
]
_SIN_TAN_LABELS, _sin_tan_hard = table(_SIN_TAN_ROWS, ("theta", "n"))


def _sin_tan_sample(rng, n):
    theta = rng.uniform(0.05, 1.55, n)
    from_air = rng.random(n) < 0.6
    rel = np.where(from_air, rng.uniform(1.05, 4.0, n), rng.uniform(0.3, 0.95, n))
    # glass to air: keep sin(theta)/n below 0.98 (away from the critical angle)
    theta = np.where(from_air, theta, np.arcsin(np.minimum(rng.uniform(0.05, 0.98, n) * rel, 1.0)))
    return f32_grid({"theta": theta, "n": rel})


_SIN_TAN_SLIDE_ROWS = [
    ("tiny theta 1e-3, n = 1.5", 1e-3, 1.5),
    ("45 deg, n = 1.5", math.radians(45.0), 1.5),
    ("theta / n = 0.95 (near the undefined asin)", 1.425, 1.5),
    ("n = 1, 30 deg", math.radians(30.0), 1.0),
    ("air to index 4.0, 80 deg", math.radians(80.0), 4.0),
]
_SIN_TAN_SLIDE_LABELS, _sin_tan_slide_hard = table(_SIN_TAN_SLIDE_ROWS, ("theta", "n"))


def _sin_tan_slide_sample(rng, n):
    rel = rng.uniform(1.0, 4.0, n)
    theta = np.minimum(rng.uniform(0.05, 1.55, n), rng.uniform(0.05, 0.98, n) * rel)
    return f32_grid({"theta": theta, "n": rel})


_SCHLICK_SLIDE_ROWS = [
    ("normal incidence, R0 = 0.04 (0.86 instead of 0.04)", 1.0, 0.04),
    ("grazing, R0 = 0.04 (R0 instead of 1)", 0.0, 0.04),
    ("R0 = 0", 0.5, 0.0),
    ("R0 = 1", 0.5, 1.0),
    ("cos_i one float32 ulp above 1 (clamped)", 1.0000001192092896, 0.04),
    ("negative cos_i (clamped)", -0.25, 0.04),
    ("denormal cos_i", TINY, 0.04),
]
_SCHLICK_SLIDE_LABELS, _schlick_slide_hard = table(_SCHLICK_SLIDE_ROWS, ("cos_i", "r0"))


def _schlick_slide_sample(rng, n):
    return f32_grid({"cos_i": rng.random(n), "r0": rng.random(n)})


TWIN_SPECS = {
    "fresnel_exact": spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel.glsl"),
    "fresnel_schlick": spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel.glsl"),
    "fresnel_s": spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel_polarised.glsl"),
    "fresnel_p": spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel_polarised.glsl"),
    "fresnel_sin_tan": spec(_sin_tan_sample, _sin_tan_hard, _SIN_TAN_LABELS, 2e-5, "optics/fresnel_slide.glsl"),
    "fresnel_sin_tan_slide": spec(_sin_tan_slide_sample, _sin_tan_slide_hard, _SIN_TAN_SLIDE_LABELS, 2e-5,
                                   "optics/fresnel_slide.glsl", rtol=1e-5),
    "fresnel_schlick_slide": spec(_schlick_slide_sample, _schlick_slide_hard, _SCHLICK_SLIDE_LABELS, 1e-6,
                                   "optics/fresnel_slide.glsl"),
    "transmitted_radiance_scale": spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5,
                                        "optics/transmitted_radiance.glsl", rtol=1e-5),
}
