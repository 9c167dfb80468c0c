"""Float64 twins of Fresnel reflectance (slide "Fresnel"; PHYSICS.md section 3).

Exact unpolarised (``fresnel_exact``, the cosine form), its s and p parts, Schlick corrected
(``fresnel_schlick``), the slide's sin/tan and Schlick forms as printed (``*_slide``), the radiance
scale across an interface, and the critical and Brewster angles. Chunks: ``shaders/optics/fresnel*.glsl``,
``shaders/optics/transmitted_radiance.glsl``.

Conventions (CONVENTIONS.md, PHYSICS.md section 0): ``I`` points toward the surface, ``N`` is the unit
normal on the incident side, ``eta = n1 / n2`` as in GLSL ``refract``, ``cos_i = -dot(N, I)``. Material
parameters are validated (``ValueError`` says what and why); per-element inputs are not (NaN in, NaN out).
The cross-language test's inputs and tolerances are in :mod:`glfx.twin_specs`.
"""
from __future__ import annotations

import numpy as np

from .refraction import snell_k as _snell_k
from .numerics import IOR_WHY as _IOR_WHY, f64 as _f64, in_range as _in_range, positive as _positive, safe_div as _safe_div


def _fresnel_amplitudes(cos_i, n1, n2, transmittance=False):
    """rs, rp and the named hard conditions, shared by the exact, s and p forms.

    The twin of ``optics/fresnel_amplitudes.glsl``: indices scaled by the larger (``a = n1/m``,
    ``b = n2/m``), TIR when ``a sin(theta_i) >= b``, ``ct = sqrt((1 - st)(1 + st))``, so no
    ``eta^2`` overflows (ior 1e20 gives R = 1). With ``transmittance`` also ``1 - rs^2`` and
    ``1 - rp^2`` as products (``4 a b ci ct / (a ci + b ct)^2``), which never cancel."""
    ci = np.clip(_f64(cos_i), 0.0, 1.0)
    n1 = _positive("n1", n1, _IOR_WHY)
    n2 = _positive("n2", n2, _IOR_WHY)
    m = np.maximum(n1, n2)
    index_matched = np.abs(n1 - n2) <= 1e-6 * m
    a, b = n1 / m, n2 / m
    si = np.sqrt(np.maximum(1.0 - ci * ci, 0.0))
    total_internal_reflection = ~index_matched & (a * si >= b)
    st = np.where(total_internal_reflection | (b == 0.0), 0.0, a * si / np.where(b == 0.0, 1.0, b))
    ct = np.sqrt(np.maximum((1.0 - st) * (1.0 + st), 0.0))
    ds, dp = a * ci + b * ct, b * ci + a * ct
    rs = np.where(ds > 0.0, (a * ci - b * ct) / np.where(ds > 0.0, ds, 1.0), -1.0)
    rp = np.where(dp > 0.0, (b * ci - a * ct) / np.where(dp > 0.0, dp, 1.0), -1.0)
    if not transmittance:
        return rs, rp, index_matched, total_internal_reflection
    q = 4.0 * a * ci * b * ct
    ts2 = np.where(ds > 0.0, q / np.where(ds > 0.0, ds, 1.0) ** 2, 0.0)
    tp2 = np.where(dp > 0.0, q / np.where(dp > 0.0, dp, 1.0) ** 2, 0.0)
    ts2 = np.where(index_matched, 1.0, np.where(total_internal_reflection, 0.0, ts2))
    tp2 = np.where(index_matched, 1.0, np.where(total_internal_reflection, 0.0, tp2))
    return ts2, tp2, index_matched, total_internal_reflection


def _fresnel_select(r2, index_matched, total_internal_reflection):
    return np.where(index_matched, 0.0, np.where(total_internal_reflection, 1.0, r2))


def fresnel_exact(cos_i, n1, n2):
    """Exact unpolarised Fresnel reflectance of a dielectric interface (cosine form).

    ``rs = (n1 ci - n2 ct)/(n1 ci + n2 ct)``, ``rp = (n2 ci - n1 ct)/(n2 ci + n1 ct)``,
    ``R = (rs^2 + rp^2)/2``.  ``|n1 - n2| <= 1e-6 max(n1, n2)`` returns 0 (index matched;
    also avoids 0/0 at grazing); total internal reflection returns 1.  ``cos_i`` is clamped
    to [0, 1] first; the GLSL chunk clamps the same way. Computed with the indices scaled by
    the larger one (no ``eta^2`` to overflow): any positive finite index works, ior 1e20 gives
    R = 1 here and in GLSL.

    Source: pbrt-v3 section 8.2 ``FrDielectric``; PHYSICS.md section 3.

    Parameters
    ----------
    cos_i : array_like (...), float64, unitless, cos(theta_i) = -dot(N, I), [0, 1] (clamped).
    n1 : array_like (...), float64, unitless, index on the incident side, > 0.
    n2 : array_like (...), float64, unitless, index on the far side, > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    rs, rp, matched, tir = _fresnel_amplitudes(cos_i, n1, n2)
    return _fresnel_select(np.minimum(0.5 * (rs * rs + rp * rp), 1.0), matched, tir)


def fresnel_s(cos_i, n1, n2):
    """Reflectance for s (TE, perpendicular) polarisation, ``rs^2``.

    Same hard cases as :func:`fresnel_exact` (index matched -> 0, TIR -> 1, cos_i clamped).

    Source: Fresnel equations, pveducation.org/node/656; PHYSICS.md section 3.

    Parameters
    ----------
    cos_i : array_like (...), float64, unitless, [0, 1] (clamped).
    n1 : array_like (...), float64, unitless, incident-side index, > 0.
    n2 : array_like (...), float64, unitless, far-side index, > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    rs, _, matched, tir = _fresnel_amplitudes(cos_i, n1, n2)
    return _fresnel_select(rs * rs, matched, tir)


def fresnel_p(cos_i, n1, n2):
    """Reflectance for p (TM, parallel) polarisation, ``rp^2``; zero at Brewster's angle.

    Same hard cases as :func:`fresnel_exact` (index matched -> 0, TIR -> 1, cos_i clamped).

    Source: Fresnel equations, pveducation.org/node/656; PHYSICS.md section 3.

    Parameters
    ----------
    cos_i : array_like (...), float64, unitless, [0, 1] (clamped).
    n1 : array_like (...), float64, unitless, incident-side index, > 0.
    n2 : array_like (...), float64, unitless, far-side index, > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    _, rp, matched, tir = _fresnel_amplitudes(cos_i, n1, n2)
    return _fresnel_select(rp * rp, matched, tir)


def fresnel_r0(n1, n2):
    """Normal-incidence reflectance ``R0 = ((n1 - n2)/(n1 + n2))^2`` (symmetric).

    Source: PHYSICS.md statement 10 (0.040 for glass 1.5, 0.020 water, 0.172 diamond).

    Parameters
    ----------
    n1 : array_like (...), float64, unitless, > 0.
    n2 : array_like (...), float64, unitless, > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1).
    """
    n1 = _positive("n1", n1, _IOR_WHY)
    n2 = _positive("n2", n2, _IOR_WHY)
    r = (n1 - n2) / (n1 + n2)
    return r * r


def fresnel_schlick(cos_i, n1, n2):
    """Schlick's approximation, corrected: ``R0 + (1 - R0)(1 - c)^5``.

    ``c = cos_i`` when ``n1 <= n2``; when ``n1 > n2`` (leaving the denser medium)
    ``c = cos(theta_t)``, and beyond the critical angle (``k <= 0``) the result is 1.
    ``|n1 - n2| <= 1e-6 max(n1, n2)`` returns 0, the same early-out as :func:`fresnel_exact` (PHYSICS.md's
    GLSL lacks it; without it R0 = 0 still gives (1 - c)^5, a rim on an invisible object).
    ``(1 - c)`` is clamped to [0, 1] and the fifth power is multiplied out (GLSL
    ``pow`` is undefined for negative bases).  Maximum error against
    :func:`fresnel_exact` is about 0.036 for n = 1.5, inside and outside.

    Source: Schlick 1994, CGF 13(3); PHYSICS.md statement 5 and section 3.

    Parameters
    ----------
    cos_i : array_like (...), float64, unitless, [0, 1] (clamped).
    n1 : array_like (...), float64, unitless, incident-side index, > 0.
    n2 : array_like (...), float64, unitless, far-side index, > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    ci = np.clip(_f64(cos_i), 0.0, 1.0)
    n1 = _positive("n1", n1, _IOR_WHY)
    n2 = _positive("n2", n2, _IOR_WHY)
    m = np.maximum(n1, n2)
    a, b = n1 / m, n2 / m                       # scaled, as the GLSL: no overflow for any finite index
    r0 = ((a - b) / (a + b)) ** 2
    index_matched = np.abs(n1 - n2) <= 1e-6 * m
    leaving_denser = n1 > n2
    si = np.sqrt(np.maximum(1.0 - ci * ci, 0.0))
    total_internal_reflection = leaving_denser & (si >= b)
    st = np.where(leaving_denser & ~total_internal_reflection, si / np.where(b > 0.0, b, 1.0), 0.0)
    c = np.where(leaving_denser, np.sqrt(np.maximum((1.0 - st) * (1.0 + st), 0.0)), ci)
    x = np.clip(1.0 - c, 0.0, 1.0)
    x2 = x * x
    return _fresnel_select(r0 + (1.0 - r0) * x2 * x2 * x, index_matched, total_internal_reflection)


def fresnel_sin_tan(theta, n):
    """The slide's sin/tan Fresnel form, CORRECTED (teaching only).

    ``R = 1/2 [sin^2(theta - phi)/sin^2(theta + phi) + tan^2(theta - phi)/tan^2(theta + phi)]``
    with ``phi = arcsin(sin(theta)/n)`` and ``n = n2/n1``.

    Deliberately NaN at ``theta = 0`` (the form is 0/0 there) and beyond the critical
    angle (``sin(theta) > n``: arcsin of a number > 1).  It equals :func:`fresnel_exact`
    elsewhere; render with :func:`fresnel_exact`, never with this.

    Source: Fresnel (sin/tan form), Smith, Modern Optical Engineering ch. 11; PHYSICS.md statement 4.

    Parameters
    ----------
    theta : array_like (...), float64, radians, angle of incidence in (0, pi/2].
    n : array_like (...), float64, unitless, relative index n2/n1 > 0.

    Returns
    -------
    ndarray (...) float64; NaN at theta = 0 and under total internal reflection.
    """
    theta = _f64(theta)
    n = _positive("n", n, "relative index n2/n1")
    with np.errstate(invalid="ignore", divide="ignore"):
        phi = np.arcsin(np.sin(theta) / n)
        s = np.sin(theta - phi) / np.sin(theta + phi)
        t = np.tan(theta - phi) / np.tan(theta + phi)
        return 0.5 * (s * s + t * t)


def fresnel_sin_tan_slide(theta, n):
    """The slide's sin/tan Fresnel form AS PRINTED (three errors; teaching only).

    ``R = 1/2 sin^2(phi - theta)/sin^2(phi + theta) - tan^2(phi - theta)/tan^2(phi + theta)``
    with ``phi = arcsin(theta / n)``: the 1/2 covers one term only, the sign is minus,
    and arcsin takes the angle instead of its sine.  The result can be negative; it is
    NaN at ``theta = 0`` and wherever ``theta / n > 1``.

    Source: lecture slide (statement 4 of PHYSICS.md section 1), errata included.

    Parameters
    ----------
    theta : array_like (...), float64, radians, angle of incidence.
    n : array_like (...), float64, unitless, relative index n2/n1 > 0.

    Returns
    -------
    ndarray (...) float64 (wrong by design; NaN as described).
    """
    theta = _f64(theta)
    n = _positive("n", n, "relative index n2/n1")
    with np.errstate(invalid="ignore", divide="ignore"):
        phi = np.arcsin(theta / n)
        s = np.sin(phi - theta) / np.sin(phi + theta)
        t = np.tan(phi - theta) / np.tan(phi + theta)
        return 0.5 * s * s - t * t


def fresnel_schlick_slide(cos_i, r0):
    """Schlick's approximation AS PRINTED on the slide: ``R0 + (1 - R0)^5 cos^5`` (wrong).

    The exponent belongs on ``(1 - cos)``; as printed the value at normal incidence
    is ``R0 + (1 - R0)^5`` (0.86 for glass instead of 0.04).  ``cos_i`` is clamped to [0, 1].

    Source: lecture slide (statement 5 of PHYSICS.md section 1), erratum included.

    Parameters
    ----------
    cos_i : array_like (...), float64, unitless, [0, 1] (clamped).
    r0 : array_like (...), float64, unitless, normal-incidence reflectance in [0, 1].

    Returns
    -------
    ndarray (...) float64.
    """
    c = np.clip(_f64(cos_i), 0.0, 1.0)
    r0 = _in_range("r0", r0, 0.0, 1.0, "a reflectance")
    a = 1.0 - r0
    return r0 + a ** 5 * c ** 5


def transmitted_radiance_scale(cos_i, n1, n2):
    """Radiance scale across one interface: ``(1 - R(theta_i)) (n2/n1)^2``.

    Radiance, not flux: L/n^2 is invariant, so radiance entering a denser medium is
    compressed into a smaller solid angle.  Zero under total internal reflection.
    Through a closed object the n^2 factors of the two interfaces cancel.

    Source: PHYSICS.md statement 6 (pbrt-v3 section 8.2, radiance transport).

    Parameters
    ----------
    cos_i : array_like (...), float64, unitless, [0, 1] (clamped).
    n1 : array_like (...), float64, unitless, incident-side index, > 0.
    n2 : array_like (...), float64, unitless, far-side index, > 0.

    Returns
    -------
    ndarray (...) float64 >= 0.
    """
    ts2, tp2, _, _ = _fresnel_amplitudes(cos_i, n1, n2, transmittance=True)
    ratio = _f64(n2) / _f64(n1)
    return (0.5 * (ts2 + tp2) * ratio) * ratio


def critical_angle(n1, n2):
    """Critical angle ``arcsin(n2/n1)`` in radians, for light going from n1 into n2.

    There is no critical angle when ``n1 <= n2`` (no total internal reflection);
    the result is NaN there, by design (41.8 degrees for glass 1.5 to air).

    Source: Snell's law, PHYSICS.md section 2.

    Parameters
    ----------
    n1 : array_like (...), float64, unitless, incident-side index, > 0.
    n2 : array_like (...), float64, unitless, far-side index, > 0.

    Returns
    -------
    ndarray (...) float64, radians in (0, pi/2), NaN where n1 <= n2.
    """
    n1 = _positive("n1", n1, _IOR_WHY)
    n2 = _positive("n2", n2, _IOR_WHY)
    no_total_internal_reflection = n1 <= n2
    ratio = np.where(no_total_internal_reflection, 0.0, n2 / n1)
    return np.where(no_total_internal_reflection, np.nan, np.arcsin(ratio))


def brewster_angle(n1, n2):
    """Brewster's angle ``arctan(n2/n1)`` in radians, where ``fresnel_p`` is 0.

    Source: PHYSICS.md section 3 (56.3 degrees for air to glass 1.5).

    Parameters
    ----------
    n1 : array_like (...), float64, unitless, incident-side index, > 0.
    n2 : array_like (...), float64, unitless, far-side index, > 0.

    Returns
    -------
    ndarray (...) float64, radians in (0, pi/2).
    """
    n1 = _positive("n1", n1, _IOR_WHY)
    n2 = _positive("n2", n2, _IOR_WHY)
    return np.arctan(n2 / n1)
