"""Float64 numpy twins of the glfx GLSL optics functions.

Every function here has the same name and argument order as the GLSL function it
mirrors, so a chunk can be checked against its twin with
``glfx.glsl.evaluate(name, **arrays)``.  The twins are the oracles: float64,
vectorised over leading axes (vectors are arrays whose last axis has length 3),
and branch-free per element (``np.where``), so hard inputs give finite answers
except where a docstring says otherwise.

Conventions (CONVENTIONS.md, PHYSICS.md section 0): ``I`` points toward the
surface, ``N`` is the unit normal on the incident side, ``eta = n1 / n2`` as in
GLSL ``refract``, ``cos_i = -dot(N, I)``.  The lecture slides use ``L = -I``
(pointing away from the surface) and ``n`` for the relative index; the
``*_slide`` functions reproduce the slides as printed, errors included, so a
lesson can show them next to the corrected form.

Material parameters (indices, depths, coefficients) are validated and raise
``ValueError`` saying what is wrong and why.  Per-element inputs (directions,
cosines, distances) are not validated: NaN in gives NaN out.

``TWIN_SPECS`` at the bottom registers the twins that have GLSL chunks for the
cross-language test.
"""

import math
import numbers
import re
import warnings

import numpy as np

__all__ = [
    # refraction directions
    "reflect", "refract", "faceforward", "refract_bec97", "refract_bec97_slide",
    # Fresnel
    "fresnel_exact", "fresnel_schlick", "fresnel_s", "fresnel_p", "fresnel_r0",
    "fresnel_sin_tan", "fresnel_sin_tan_slide", "fresnel_schlick_slide",
    "transmitted_radiance_scale", "critical_angle", "brewster_angle",
    # dispersion
    "LAMBDA_D_NM", "LAMBDA_F_NM", "LAMBDA_C_NM",
    "sellmeier_ior", "cauchy_ior", "abbe_number", "ior_from_abbe",
    "abbe_from_gltf_dispersion", "cie_xyz_wyman", "XYZ_TO_SRGB",
    "spectral_weights", "spectral_wavelengths", "rgb_wavelengths",
    # colour and absorption
    "srgb_to_linear", "linear_to_srgb", "hex_to_linear",
    "ABSORPTION_COLOR_MIN", "BEER_LAMBERT_MAX_EXPONENT",
    "absorption_sigma", "beer_lambert",
    # subsurface
    "scattering_albedo", "reduced_albedo", "wrap_diffuse", "jensen_fdr",
    "dipole_rd", "dipole_total_reflectance",
    # cross-language registry
    "TWIN_SPECS",
]

# Fraunhofer lines (nm): d (He), F and C (H).  Schott catalogue values.
LAMBDA_D_NM = 587.5618
LAMBDA_F_NM = 486.1327
LAMBDA_C_NM = 656.2725

ABSORPTION_COLOR_MIN = 1e-4
"""Lower clamp for absorption colours: ln(0) is -inf (PHYSICS.md statement 7)."""

BEER_LAMBERT_MAX_EXPONENT = 80.0
"""Cap on sigma*d: exp(-80) ~ 1.8e-35 is still a normal float32 (PHYSICS.md section 5)."""


# ----------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------

def _f64(x):
    return np.asarray(x, dtype=np.float64)


def _vec3(name, x):
    a = _f64(x)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"{name} must be a 3-vector (last axis of length 3), got shape {a.shape}")
    return a


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _finite(name, x, why):
    a = _f64(x)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got NaN or inf ({why})")
    return a


def _positive(name, x, why):
    a = _finite(name, x, why)
    if np.any(a <= 0.0):
        raise ValueError(f"{name} must be > 0, got {np.min(a)!r} ({why})")
    return a


def _non_negative(name, x, why):
    a = _finite(name, x, why)
    if np.any(a < 0.0):
        raise ValueError(f"{name} must be >= 0, got {np.min(a)!r} ({why})")
    return a


def _in_range(name, x, lo, hi, why):
    a = _finite(name, x, why)
    if np.any((a < lo) | (a > hi)):
        bad = a[(a < lo) | (a > hi)].flat[0]
        raise ValueError(f"{name} must lie in [{lo}, {hi}], got {bad!r} ({why})")
    return a


_IOR_WHY = "a refractive index; air is 1.0"
_ETA_WHY = "eta = n1/n2 is a ratio of refractive indices"


def _per_channel(name, v, s):
    """Broadcast a per-element scalar ``s`` against ``v`` (scalar or RGB, as GLSL ``vec3 * float``)."""
    if v.ndim == 0:
        return s
    if v.shape[-1] != 3:
        raise ValueError(f"{name} must be a scalar or an RGB vector (last axis 3), got shape {v.shape}")
    return s[..., None] if s.ndim > 0 else s


def _snell_k(cos_i, eta):
    """k = 1 - eta^2 (1 - cos_i^2) = cos^2(theta_t); k < 0 means total internal reflection."""
    return 1.0 - eta * eta * (1.0 - cos_i * cos_i)


def _safe_div(num, den):
    return num / np.where(den == 0.0, 1.0, den)


# ----------------------------------------------------------------------------
# refraction and reflection directions
# ----------------------------------------------------------------------------

def reflect(I, N):
    """Mirror reflection of ``I`` about ``N``: ``I - 2 dot(N, I) N`` (GLSL builtin).

    Source: GLSL 4.60 specification, section 8.5, ``reflect``.

    Parameters
    ----------
    I : array_like (..., 3), float64, unitless, points toward the surface.
    N : array_like (..., 3), float64, unitless, should be unit length for a unit result.

    Returns
    -------
    ndarray (..., 3) float64, the reflected direction (points away from the surface).
    """
    I = _vec3("I", I)
    N = _vec3("N", N)
    return I - 2.0 * _dot(N, I)[..., None] * N


def refract(I, N, eta):
    """Refracted direction with exact GLSL ``refract`` semantics.

    ``k = 1 - eta^2 (1 - dot(N, I)^2)``; if ``k < 0`` (total internal reflection)
    the result is the zero vector, otherwise ``eta I - (eta dot(N, I) + sqrt(k)) N``.
    No normalisation and no facing test happen, as in GLSL: with ``eta = 1`` and ``N``
    facing away from ``I`` the result is ``reflect(I, N)``.

    Source: GLSL 4.60 specification, section 8.5, ``refract``; PHYSICS.md section 2.

    Parameters
    ----------
    I : array_like (..., 3), float64, unitless, unit, points toward the surface.
    N : array_like (..., 3), float64, unitless, unit normal on the incident side.
    eta : array_like (...), float64, unitless, n1/n2 > 0 and finite.

    Returns
    -------
    ndarray (..., 3) float64; exactly (0, 0, 0) on total internal reflection.
    """
    I = _vec3("I", I)
    N = _vec3("N", N)
    eta = _positive("eta", eta, _ETA_WHY)
    d = _dot(N, I)
    k = 1.0 - eta * eta * (1.0 - d * d)
    total_internal_reflection = k < 0.0
    t = eta[..., None] * I - (eta * d + np.sqrt(np.maximum(k, 0.0)))[..., None] * N
    return np.where(total_internal_reflection[..., None], 0.0, t)


def faceforward(N, I, Nref):
    """``N`` if ``dot(Nref, I) < 0`` else ``-N`` (GLSL builtin).

    Source: GLSL 4.60 specification, section 8.5, ``faceforward``.

    Parameters
    ----------
    N : array_like (..., 3), float64, the vector to orient.
    I : array_like (..., 3), float64, incident direction (toward the surface).
    Nref : array_like (..., 3), float64, reference normal (e.g. the geometric normal).

    Returns
    -------
    ndarray (..., 3) float64.  ``dot(Nref, I) == 0`` gives ``-N``, as in GLSL.
    """
    N = _vec3("N", N)
    I = _vec3("I", I)
    Nref = _vec3("Nref", Nref)
    facing = _dot(Nref, I) < 0.0
    return np.where(facing[..., None], N, -N)


def refract_bec97(L, N, n):
    """Bec's (1997) refraction in the slide's L-form, corrected.

    ``w = n (L.N)``, ``k = sqrt(1 + (w - n)(w + n))`` (this is cos(theta_t)),
    ``t = (w - k) N - n L``.  Identical to ``refract(-L, N, n)``.  A negative
    radicand is total internal reflection and gives the zero vector.

    Source: Bec 1997, Ray Tracing News 10(1), as corrected in PHYSICS.md statement 2.

    Parameters
    ----------
    L : array_like (..., 3), float64, unit, points AWAY from the surface (L = -I).
    N : array_like (..., 3), float64, unit normal on the side of L.
    n : array_like (...), float64, unitless, n1/n2 > 0 (GLSL's eta).

    Returns
    -------
    ndarray (..., 3) float64; zero vector on total internal reflection.
    """
    L = _vec3("L", L)
    N = _vec3("N", N)
    n = _positive("n", n, _ETA_WHY)
    w = n * _dot(L, N)
    radicand = 1.0 + (w - n) * (w + n)
    total_internal_reflection = radicand < 0.0
    k = np.sqrt(np.maximum(radicand, 0.0))
    t = (w - k)[..., None] * N - n[..., None] * L
    return np.where(total_internal_reflection[..., None], 0.0, t)


def refract_bec97_slide(L, N, n):
    """The slide's refraction formula AS PRINTED (wrong: extra factor n in k).

    ``w = n (L.N)``, ``k = n sqrt(1 + (w - n)(w + n))``, ``t = (w - k) N - n L``.
    The result is not unit length, ``|t| = n sqrt(1 + (1 - n^2) sin^2(theta_i))``
    (0.67 to 0.83 for n = 1/1.5), and its direction is wrong whenever n != 1.
    Kept for teaching; use :func:`refract_bec97` or :func:`refract`.

    Source: lecture slide (statement 2 of PHYSICS.md section 1), erratum included.

    Parameters
    ----------
    L : array_like (..., 3), float64, unit, points away from the surface.
    N : array_like (..., 3), float64, unit normal on the side of L.
    n : array_like (...), float64, unitless, n1/n2 > 0.

    Returns
    -------
    ndarray (..., 3) float64; zero vector where the radicand is negative.
    """
    L = _vec3("L", L)
    N = _vec3("N", N)
    n = _positive("n", n, _ETA_WHY)
    w = n * _dot(L, N)
    radicand = 1.0 + (w - n) * (w + n)
    total_internal_reflection = radicand < 0.0
    k = n * np.sqrt(np.maximum(radicand, 0.0))
    t = (w - k)[..., None] * N - n[..., None] * L
    return np.where(total_internal_reflection[..., None], 0.0, t)


# ----------------------------------------------------------------------------
# Fresnel reflectance
# ----------------------------------------------------------------------------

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


# ----------------------------------------------------------------------------
# dispersion
# ----------------------------------------------------------------------------

def sellmeier_ior(lambda_um, B1, B2, B3, C1, C2, C3):
    """Three-term Sellmeier index ``n^2 = 1 + sum_i B_i l^2 / (l^2 - C_i)``.

    Source: PHYSICS.md section 4 (refractiveindex.info, SCHOTT data sheets).

    Parameters
    ----------
    lambda_um : array_like (...), float64, micrometres (NOT nm), > 0, away from the poles.
    B1, B2, B3 : float, unitless oscillator strengths.
    C1, C2, C3 : float, square micrometres (resonance wavelengths squared), >= 0.

    Returns
    -------
    ndarray (...) float64.

    Raises
    ------
    ValueError
        If a wavelength is not positive, or lies so close to a pole that n^2 <= 0
        or is not finite (usually nm passed instead of um).
    """
    lam = _positive("lambda_um", lambda_um, "a wavelength in micrometres")
    for name, c in (("C1", C1), ("C2", C2), ("C3", C3)):
        _non_negative(name, c, "a squared resonance wavelength in um^2")
    l2 = lam * lam
    with np.errstate(divide="ignore", invalid="ignore"):
        n2 = 1.0 + B1 * l2 / (l2 - C1) + B2 * l2 / (l2 - C2) + B3 * l2 / (l2 - C3)
    if not np.all(np.isfinite(n2)) or np.any(n2 <= 0.0):
        raise ValueError(
            "Sellmeier n^2 is not positive at some wavelength: it lies at or near a pole "
            "(lambda^2 = C_i); is lambda in micrometres?")
    return np.sqrt(n2)


def cauchy_ior(lambda_um, A, B):
    """Two-term Cauchy index ``n = A + B / lambda^2``.

    Source: Cauchy's equation; PHYSICS.md section 4.

    Parameters
    ----------
    lambda_um : array_like (...), float64, micrometres, > 0.
    A : float, unitless, > 0.
    B : float, square micrometres.

    Returns
    -------
    ndarray (...) float64.
    """
    lam = _positive("lambda_um", lambda_um, "a wavelength in micrometres")
    _positive("A", A, "the long-wavelength index")
    B = _finite("B", B, "a dispersion coefficient in um^2")
    return A + B / (lam * lam)


def abbe_number(n_d, n_F, n_C):
    """Abbe number ``V_d = (n_d - 1) / (n_F - n_C)``.

    A dispersionless material (``n_F == n_C``) has ``V_d = inf``, returned as such.

    Source: optowiki.info, Abbe number; PHYSICS.md section 4.

    Parameters
    ----------
    n_d : array_like (...), float64, unitless, index at 587.56 nm, > 0.
    n_F : array_like (...), float64, unitless, index at 486.13 nm, > 0.
    n_C : array_like (...), float64, unitless, index at 656.27 nm, > 0.

    Returns
    -------
    ndarray (...) float64 (positive for normal dispersion, inf if none).
    """
    n_d = _positive("n_d", n_d, _IOR_WHY)
    n_F = _positive("n_F", n_F, _IOR_WHY)
    n_C = _positive("n_C", n_C, _IOR_WHY)
    spread = n_F - n_C
    no_dispersion = spread == 0.0
    return np.where(no_dispersion, np.inf, (n_d - 1.0) / np.where(no_dispersion, 1.0, spread))


def ior_from_abbe(lambda_nm, n_d, abbe):
    """Index at a wavelength from ``n_d`` and the Abbe number (glTF KHR_materials_dispersion).

    ``n(lambda) = max(n_d + (n_d - 1)/V_d (523655 / lambda^2 - 1.5168), 1)``, lambda in nm:
    a two-term Cauchy law through n_d with ``n_F - n_C = (n_d - 1)/V_d``.  The constants
    523655 = 1/(486.13^-2 - 656.27^-2) and 1.5168 ~ 523655/587.56^2 are rounded: at the
    Fraunhofer lines 587.5618, 486.1327, 656.2725 nm the model gives
    ``n(d) - n_d = 3.4e-5 (n_d - 1)/V_d`` (under 1e-6 for real glasses) and recovers V_d
    to a relative 1.6e-5.  ``abbe = inf`` means no dispersion.
    glTF stores ``dispersion = 20 / V_d``; see :func:`abbe_from_gltf_dispersion`.

    Source: Khronos glTF KHR_materials_dispersion, README (2024).

    Parameters
    ----------
    lambda_nm : array_like (...), float64, nanometres, > 0.
    n_d : array_like (...), float64, unitless, index at 587.56 nm, >= 1.
    abbe : array_like (...), float64, unitless, V_d > 0 (inf allowed).

    Returns
    -------
    ndarray (...) float64 >= 1.
    """
    lam = _positive("lambda_nm", lambda_nm, "a wavelength in nanometres")
    n_d = _finite("n_d", n_d, _IOR_WHY)
    if np.any(n_d < 1.0):
        raise ValueError(f"n_d must be >= 1 for this model, got {np.min(n_d)!r}")
    abbe = _f64(abbe)
    if np.any(np.isnan(abbe)) or np.any(abbe <= 0.0):
        raise ValueError("abbe must be > 0 (inf for no dispersion), got a NaN or non-positive value")
    return np.maximum(n_d + (n_d - 1.0) / abbe * (523655.0 / (lam * lam) - 1.5168), 1.0)


def abbe_from_gltf_dispersion(dispersion):
    """Abbe number from glTF's ``dispersion = 20 / V_d`` (0 means no dispersion: inf).

    Source: Khronos glTF KHR_materials_dispersion, README (2024).

    Parameters
    ----------
    dispersion : array_like (...), float64, unitless, >= 0 (realistic range [0, 1]).

    Returns
    -------
    ndarray (...) float64, V_d in (0, inf].
    """
    disp = _non_negative("dispersion", dispersion, "glTF stores 20/V_d")
    none = disp == 0.0
    return np.where(none, np.inf, 20.0 / np.where(none, 1.0, disp))


def _lobe(lam, mu, s1, s2):
    s = np.where(lam < mu, s1, s2)
    x = (lam - mu) / s
    return np.exp(-0.5 * x * x)


def cie_xyz_wyman(lambda_nm):
    """CIE 1931 2-degree colour matching functions, multi-lobe analytic fit.

    Source: Wyman, Sloan & Shirley 2013, JCGT 2(2), multi-lobe fit; PHYSICS.md section 4.

    Parameters
    ----------
    lambda_nm : array_like (...), float64, nanometres (visible: 380-780).

    Returns
    -------
    ndarray (..., 3) float64, (xbar, ybar, zbar).
    """
    lam = _f64(lambda_nm)
    x = (1.056 * _lobe(lam, 599.8, 37.9, 31.0) + 0.362 * _lobe(lam, 442.0, 16.0, 26.7)
         - 0.065 * _lobe(lam, 501.1, 20.4, 26.2))
    y = 0.821 * _lobe(lam, 568.8, 46.9, 40.5) + 0.286 * _lobe(lam, 530.9, 16.3, 31.1)
    z = 1.217 * _lobe(lam, 437.0, 11.8, 36.0) + 0.681 * _lobe(lam, 459.0, 26.0, 13.8)
    return np.stack([x, y, z], axis=-1)


XYZ_TO_SRGB = np.array([[3.2406, -1.5372, -0.4986],
                        [-0.9689, 1.8758, 0.0415],
                        [0.0557, -0.2040, 1.0570]])
"""CIE XYZ to linear sRGB (D65), rows are R, G, B (PHYSICS.md section 4)."""
XYZ_TO_SRGB.setflags(write=False)


def spectral_weights(lambdas_nm):
    """Per-wavelength RGB weights c_i for the spectral dispersion rung, shape (N, 3).

    ``c_i = max(XYZ_TO_SRGB @ cie_xyz_wyman(lambda_i), 0)``, then each channel is
    normalised so that ``sum_i c_i = (1, 1, 1)``: a white environment stays white
    (the neutrality test).  Negative weights are clamped BEFORE normalising: with few
    samples a channel's signed sum can be near zero or negative (N = 2 gives -0.20 in
    red), which would blow the weights up.  A channel with no positive weight at all
    (e.g. red and blue for N = 1) gets the uniform weight 1/N.  The shader accumulates
    ``out += c_i * env(t_i)``.

    Source: design choice of PHYSICS.md section 4 (not a published method).

    Parameters
    ----------
    lambdas_nm : array_like (N,), float64, nanometres, finite and > 0, N >= 1.

    Returns
    -------
    ndarray (N, 3) float64, non-negative, each column sums to 1.
    """
    lam = _positive("lambdas_nm", lambdas_nm, "wavelengths in nanometres")
    if lam.ndim != 1 or lam.size == 0:
        raise ValueError(f"lambdas_nm must be a non-empty 1-D array, got shape {lam.shape}")
    c = np.maximum(cie_xyz_wyman(lam) @ XYZ_TO_SRGB.T, 0.0)
    total = c.sum(axis=0)
    empty = total <= 0.0
    return np.where(empty, 1.0 / lam.size, c / np.where(empty, 1.0, total))


def spectral_wavelengths(N):
    """``N`` wavelengths (nm) at the bin centres of 380-780 nm; ``N = 1`` gives 550 nm.

    ``lambda_i = 380 + (i + 0.5) * 400 / N``.  The single sample sits at 550 nm (the
    RGB rung's green) rather than the bin centre 580 nm, so one wavelength reproduces
    the single-eta rung.

    Source: PHYSICS.md section 4, spectral rung.

    Parameters
    ----------
    N : int, number of wavelengths, 1 <= N <= 256.

    Returns
    -------
    ndarray (N,) float64, nanometres, increasing.
    """
    if isinstance(N, bool) or not isinstance(N, numbers.Integral):
        raise ValueError(f"N (number of wavelengths) must be an integer, got {N!r}")
    if not 1 <= N <= 256:
        raise ValueError(f"N (number of wavelengths) must be in [1, 256], got {N}")
    if N == 1:
        return np.array([550.0])
    return 380.0 + (np.arange(N, dtype=np.float64) + 0.5) * (400.0 / N)


def rgb_wavelengths():
    """The RGB rung's three wavelengths, (650, 550, 450) nm for (R, G, B).

    Source: PHYSICS.md section 4, RGB rung.

    Returns
    -------
    ndarray (3,) float64, nanometres.
    """
    return np.array([650.0, 550.0, 450.0])


# ----------------------------------------------------------------------------
# colour and absorption
# ----------------------------------------------------------------------------

def srgb_to_linear(c):
    """Decode sRGB-encoded values to linear: ``c/12.92`` below 0.04045, else ``((c+0.055)/1.055)^2.4``.

    Source: IEC 61966-2-1 (colour-science srgb transfer functions); PHYSICS.md section 10.

    Parameters
    ----------
    c : array_like (...), float64, unitless, encoded value, usually [0, 1].

    Returns
    -------
    ndarray (...) float64.
    """
    c = _f64(c)
    hi = ((np.maximum(c, 0.04045) + 0.055) / 1.055) ** 2.4
    return np.where(c <= 0.04045, c / 12.92, hi)


def linear_to_srgb(c):
    """Encode linear values to sRGB: ``12.92 c`` below 0.0031308, else ``1.055 c^(1/2.4) - 0.055``.

    Source: IEC 61966-2-1 (colour-science srgb transfer functions); PHYSICS.md section 10.

    Parameters
    ----------
    c : array_like (...), float64, unitless, linear value, usually [0, 1].

    Returns
    -------
    ndarray (...) float64.
    """
    c = _f64(c)
    hi = 1.055 * np.maximum(c, 0.0031308) ** (1.0 / 2.4) - 0.055
    return np.where(c <= 0.0031308, 12.92 * c, hi)


_HEX = re.compile(r"#?([0-9a-fA-F]{6}|[0-9a-fA-F]{3})")


def hex_to_linear(s):
    """Linear RGB from an sRGB hex colour such as ``"#ffb070"`` (also ``"ffb070"``, ``"#fb7"``).

    Source: CSS colour hex notation, decoded with :func:`srgb_to_linear` (PHYSICS.md section 10).

    Parameters
    ----------
    s : str, ``#rrggbb`` or ``#rgb``, the ``#`` optional, case-insensitive.

    Returns
    -------
    ndarray (3,) float64, linear RGB in [0, 1].
    """
    if not isinstance(s, str):
        raise TypeError(f"hex colour must be a string like '#ffb070', got {type(s).__name__}")
    m = _HEX.fullmatch(s.strip())
    if m is None:
        raise ValueError(f"bad hex colour {s!r}: expected '#rrggbb' or '#rgb' with hex digits")
    digits = m.group(1)
    if len(digits) == 3:
        digits = "".join(ch * 2 for ch in digits)
    rgb = np.array([int(digits[i:i + 2], 16) for i in (0, 2, 4)], dtype=np.float64) / 255.0
    return srgb_to_linear(rgb)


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


# ----------------------------------------------------------------------------
# subsurface scattering
# ----------------------------------------------------------------------------

def scattering_albedo(sigma_a, sigma_s):
    """Single-scattering albedo ``sigma_s / (sigma_s + sigma_a)`` (scattering over extinction).

    The slide's "absorption over scattering" is wrong (PHYSICS.md statement 9).

    Source: PHYSICS.md statement 9.

    Parameters
    ----------
    sigma_a : array_like (...), float64, 1/length, >= 0.
    sigma_s : array_like (...), float64, 1/length, >= 0, sigma_a + sigma_s > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    return _albedo(sigma_a, sigma_s, "sigma_s")


def _albedo(sigma_a, sigma_s, s_name):
    sigma_a = _non_negative("sigma_a", sigma_a, "an absorption coefficient")
    sigma_s = _non_negative(s_name, sigma_s, "a scattering coefficient")
    sigma_t = sigma_a + sigma_s
    if np.any(sigma_t <= 0.0):
        raise ValueError(f"sigma_a + {s_name} must be > 0: the albedo of a vacuum is undefined")
    return sigma_s / sigma_t


def reduced_albedo(sigma_a, sigma_s_prime):
    """Reduced albedo ``alpha' = sigma_s' / (sigma_s' + sigma_a)``, sigma_s' = (1 - g) sigma_s.

    Source: Jensen et al. 2001, SIGGRAPH; PHYSICS.md statement 9.

    Parameters
    ----------
    sigma_a : array_like (...), float64, 1/length, >= 0.
    sigma_s_prime : array_like (...), float64, 1/length, >= 0, with a positive sum.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    return _albedo(sigma_a, sigma_s_prime, "sigma_s_prime")


def wrap_diffuse(n_dot_l, w):
    """Wrap lighting ``max(0, (N.L + w) / (1 + w))`` (not energy conserving).

    Source: Green, GPU Gems 1 ch. 16; PHYSICS.md section 8.

    Parameters
    ----------
    n_dot_l : array_like (...), float64, unitless, dot(N, L) in [-1, 1].
    w : array_like (...), float64, unitless, wrap amount in [0, 1] (0 is Lambert).

    Returns
    -------
    ndarray (...) float64 in [0, 1] for n_dot_l in [-1, 1].
    """
    n_dot_l = _f64(n_dot_l)
    w = _in_range("w", w, 0.0, 1.0, "the wrap amount")
    return np.maximum((n_dot_l + w) / (1.0 + w), 0.0)


_JENSEN_ETA_RANGE = (1.0, 3.0)
_JENSEN_ETA_WHY = "relative index n_medium/n_outside; the F_dr polynomial is fitted for 1 <= eta <= 3"


def jensen_fdr(eta):
    """Diffuse Fresnel reflectance, ``F_dr = -1.440/eta^2 + 0.710/eta + 0.668 + 0.0636 eta``.

    The average internal reflectance seen by diffuse light inside a medium of relative
    index eta (about 0 at eta = 1, 0.44 at eta = 1.3).

    Source: Jensen et al. 2001, SIGGRAPH (polynomial as commonly reproduced); PHYSICS.md section 8.

    Parameters
    ----------
    eta : array_like (...), float64, unitless, n_medium/n_outside in [1, 3].

    Returns
    -------
    ndarray (...) float64 in [0, 1).
    """
    eta = _in_range("eta", eta, *_JENSEN_ETA_RANGE, _JENSEN_ETA_WHY)
    return -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta


def _dipole_a(eta):
    f = jensen_fdr(eta)
    return (1.0 + f) / (1.0 - f)


def dipole_rd(r, sigma_a, sigma_s_prime, eta):
    """Jensen's dipole diffuse reflectance profile R_d(r).

    ``sigma_t' = sigma_a + sigma_s'``, ``alpha' = sigma_s'/sigma_t'``,
    ``sigma_tr = sqrt(3 sigma_a sigma_t')``, ``z_r = 1/sigma_t'``, ``z_v = z_r (1 + 4A/3)``,
    ``A = (1 + F_dr)/(1 - F_dr)``, ``d_{r,v} = sqrt(r^2 + z_{r,v}^2)``,
    ``R_d = alpha'/(4 pi) [z_r (1 + sigma_tr d_r) e^(-sigma_tr d_r)/d_r^3
    + z_v (1 + sigma_tr d_v) e^(-sigma_tr d_v)/d_v^3]``.
    Finite at r = 0 (z_r > 0); sigma_a = 0 is fine. Evaluated in units of z_r, as the GLSL
    (no z_r^3 to overflow for a thin medium); no medium (sigma_a + sigma_s' = 0) and
    ``r sigma_t' > 1e18`` give 0.

    Source: Jensen, Marschner, Levoy & Hanrahan 2001, SIGGRAPH; PHYSICS.md section 8.

    Parameters
    ----------
    r : array_like (...), float64, length (same unit as 1/sigma), distance on the surface.
    sigma_a : array_like (...), float64, 1/length, >= 0.
    sigma_s_prime : array_like (...), float64, 1/length, >= 0 (both 0: no medium, R_d = 0).
    eta : array_like (...), float64, unitless, relative index in [1, 3].

    Returns
    -------
    ndarray (...) float64 >= 0, 1/length^2.
    """
    r = _f64(r)
    sigma_a = _non_negative("sigma_a", sigma_a, "an absorption coefficient")
    sigma_s_prime = _non_negative("sigma_s_prime", sigma_s_prime, "a scattering coefficient")
    sigma_t = sigma_a + sigma_s_prime
    medium = sigma_t > 0.0
    st = np.where(medium, sigma_t, 1.0)
    alpha = np.where(medium, sigma_s_prime / st, 0.0)
    A = _dipole_a(eta)
    tau = np.sqrt(3.0 * np.where(medium, sigma_a / st, 0.0))   # sigma_tr / sigma_t' = sqrt(3 (1 - alpha'))
    zv = 1.0 + 4.0 / 3.0 * A                               # z_v / z_r
    rho = np.abs(r) * st                                   # r / z_r
    far = rho > 1e18
    rho = np.where(far, 0.0, rho)
    d_r = np.sqrt(rho * rho + 1.0)
    d_v = np.sqrt(rho * rho + zv * zv)
    real = (1.0 + tau * d_r) * np.exp(-tau * d_r) / (d_r * d_r * d_r)
    virtual = zv * (1.0 + tau * d_v) * np.exp(-tau * d_v) / (d_v * d_v * d_v)
    rd = alpha * st / (4.0 * math.pi) * st * (real + virtual)
    return np.where(medium & ~far, rd, 0.0)


def dipole_total_reflectance(alpha_prime, eta):
    """Total diffuse reflectance of the dipole, the closed form of the integral of R_d 2 pi r dr.

    ``R = alpha'/2 (1 + e^(-4/3 A sqrt(3(1 - alpha')))) e^(-sqrt(3(1 - alpha')))``.

    Source: Jensen et al. 2001 dipole integrated analytically; PHYSICS.md section 8.

    Parameters
    ----------
    alpha_prime : array_like (...), float64, unitless, reduced albedo in [0, 1].
    eta : array_like (...), float64, unitless, relative index in [1, 3].

    Returns
    -------
    ndarray (...) float64 in [0, 1]; exactly 1 for alpha' = 1 (nothing absorbed).
    """
    a = _in_range("alpha_prime", alpha_prime, 0.0, 1.0, "a reduced albedo")
    A = _dipole_a(eta)
    s = np.sqrt(3.0 * (1.0 - a))
    return 0.5 * a * (1.0 + np.exp(-4.0 / 3.0 * A * s)) * np.exp(-s)


# ----------------------------------------------------------------------------
# cross-language registry
# ----------------------------------------------------------------------------
#
# TWIN_SPECS[name] describes how to compare the GLSL function `name` with its twin:
#   sample(rng, n) -> {argument name: float64 array}, n random rows ((n,) or (n, 3));
#   hard()         -> {argument name: float64 array}, one row per named hard case;
#   hard_labels    -> tuple of the hard cases' names, in row order;
#   atol, rtol     -> |glsl - twin| <= atol + rtol * |twin| is required (float32 GLSL);
#   chunk          -> the GLSL chunk that defines it (None for GLSL builtins).
# Every input lies on the float32 grid, so the GPU sees exactly the twin's inputs and the
# comparison measures only float32 arithmetic.  Random samples stay out of the places where
# the answer is discontinuous or ill-conditioned in float32:
#   - the critical angle, |k| < _K_MARGIN max(eta^2, 1) (see _near_critical_band): refract
#     jumps from a unit tangent to the zero vector there and sqrt(k) has infinite slope;
#   - nearly equal indices, 0 < |n1 - n2| < _MATCH_MARGIN: the grazing reflectance climbs
#     from 0 to 1 within about |1 - eta| of cos_i = 0, next to the early-out |n1 - n2| < 1e-6;
#   - dot(Nref, I) within 1e-3 of 0 for faceforward.
# Exactly-critical inputs are therefore not hard cases; the near-critical ones sit at a
# stated distance (k = +-4e-3 for n = 1.5), checked against a float32 emulation of the twins
# (worst error a third of atol or less).  refract_bec97_slide's result grows like n, hence
# its larger atol.

_K_MARGIN = 5e-3
_MATCH_MARGIN = 2e-2


def _near_critical_band(k, eta):
    """Rows too close to the critical angle to compare in float32.

    The float32 error of k grows like eta^2 (k = 1 - eta^2 sin^2), and sqrt(k) turns
    an error dk into dk / (2 sqrt(k)), so the band is |k| < _K_MARGIN * max(eta^2, 1).
    """
    return np.abs(k) < _K_MARGIN * np.maximum(eta * eta, 1.0)


def _f32_grid(arrays):
    return {k: np.asarray(v, dtype=np.float64).astype(np.float32).astype(np.float64)
            for k, v in arrays.items()}


def _unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _incident(theta_deg, length=1.0):
    """Incident direction at theta from the normal (0, 1, 0), in the x-y plane."""
    t = math.radians(theta_deg)
    return (length * math.sin(t), -length * math.cos(t), 0.0)


def _near_critical(eta, k):
    """Incidence angle (degrees) where 1 - eta^2 sin^2 = k, for eta > 1."""
    return math.degrees(math.asin(math.sqrt((1.0 - k) / (eta * eta))))


def _table(rows, names):
    """Hard-case table -> (labels, builder of {name: float64 array on the float32 grid})."""
    labels = tuple(r[0] for r in rows)

    def build():
        return _f32_grid({name: np.array([r[1 + i] for r in rows], dtype=np.float64)
                          for i, name in enumerate(names)})
    return labels, build


_UP = (0.0, 1.0, 0.0)
_DOWN = (0.0, -1.0, 0.0)
_TINY = 1e-40  # a float32 denormal (FLT_MIN is 1.2e-38); the GPU may flush it to zero

_REFRACT_ROWS = [
    ("normal incidence, air to glass", _incident(0.0), _UP, 1 / 1.5),
    ("normal incidence, glass to air", _incident(0.0), _UP, 1.5),
    ("45 deg, air to glass", _incident(45.0), _UP, 1 / 1.5),
    ("grazing 89.9 deg, air to glass", _incident(89.9), _UP, 1 / 1.5),
    ("exactly grazing, air to glass", _incident(90.0), _UP, 1 / 1.5),
    ("exactly grazing, glass to air (TIR)", (1.0, 0.0, 0.0), _UP, 1.5),
    ("just below critical, glass to air (k=+4e-3)", _incident(_near_critical(1.5, 4e-3)), _UP, 1.5),
    ("just above critical, glass to air (k=-4e-3, TIR)", _incident(_near_critical(1.5, -4e-3)), _UP, 1.5),
    ("TIR 60 deg, glass to air", _incident(60.0), _UP, 1.5),
    ("eta = 1, N facing I (returns I)", _incident(30.0), _UP, 1.0),
    ("eta = 1, N facing away (returns reflect(I, N))", _incident(30.0), _DOWN, 1.0),
    ("N facing away, air to glass", _incident(30.0), _DOWN, 1 / 1.5),
    ("non-normalised I (|I| = 2) and N (|N| = 0.5)", _incident(30.0, 2.0), (0.0, 0.5, 0.0), 1 / 1.5),
    ("air to diamond 2.42, 70 deg", _incident(70.0), _UP, 1 / 2.42),
    ("diamond 2.42 to air, 20 deg (below critical 24.4)", _incident(20.0), _UP, 2.42),
    ("diamond 2.42 to air, 30 deg (TIR)", _incident(30.0), _UP, 2.42),
    ("air to index 4.0, 80 deg", _incident(80.0), _UP, 1 / 4.0),
    ("index 4.0 to air, 12 deg (below critical 14.5)", _incident(12.0), _UP, 4.0),
    ("index 4.0 to air, 20 deg (TIR)", _incident(20.0), _UP, 4.0),
    ("denormal components in I and N", (_TINY, -1.0, _TINY), (_TINY, 1.0, 0.0), 1 / 1.5),
    ("denormal-length I", tuple(_TINY * x for x in _incident(30.0)), _UP, 1 / 1.5),
    ("oblique 3-D normal, water to air", (0.6, -0.8, 0.0), (0.0, 0.6, 0.8), 1.333),
]
_REFRACT_LABELS, _refract_hard = _table(_REFRACT_ROWS, ("I", "N", "eta"))


def _bec97_hard():
    h = _refract_hard()
    return {"L": -h["I"], "N": h["N"], "n": h["eta"]}


def _refract_sample(rng, n):
    I = _unit(rng, n)
    N = _unit(rng, n)
    # mostly the conventional orientation (N on the incident side), some facing away
    flip = (_dot(N, I) > 0.0) & (rng.random(n) < 0.8)
    N[flip] = -N[flip]
    d = _dot(N, I)
    eta = np.exp(rng.uniform(math.log(0.25), math.log(4.0), n))
    while True:
        bad = _near_critical_band(1.0 - eta * eta * (1.0 - d * d), eta)
        if not bad.any():
            break
        eta[bad] = np.exp(rng.uniform(math.log(0.25), math.log(4.0), int(bad.sum())))
    return _f32_grid({"I": I, "N": N, "eta": eta})


def _bec97_sample(rng, n):
    s = _refract_sample(rng, n)
    return {"L": -s["I"], "N": s["N"], "n": s["eta"]}


_REFLECT_ROWS = [
    ("normal incidence", _incident(0.0), _UP),
    ("45 deg", _incident(45.0), _UP),
    ("exactly grazing", _incident(90.0), _UP),
    ("N facing away", _incident(30.0), _DOWN),
    ("non-normalised I and N", _incident(30.0, 2.0), (0.0, 0.5, 0.0)),
    ("zero I", (0.0, 0.0, 0.0), _UP),
    ("denormal components", (_TINY, -1.0, _TINY), (_TINY, 1.0, 0.0)),
    ("oblique 3-D normal", (0.6, -0.8, 0.0), (0.0, 0.6, 0.8)),
]
_REFLECT_LABELS, _reflect_hard = _table(_REFLECT_ROWS, ("I", "N"))


def _reflect_sample(rng, n):
    I = _unit(rng, n)
    N = _unit(rng, n)
    return _f32_grid({"I": I, "N": N})


_FACEFORWARD_ROWS = [
    ("Nref faces I (keeps N)", (0.0, 0.0, 1.0), _incident(30.0), _UP),
    ("Nref faces away (flips N)", (0.0, 0.0, 1.0), _incident(30.0), _DOWN),
    ("dot(Nref, I) exactly 0 (flips N, as GLSL)", _UP, (1.0, 0.0, 0.0), _UP),
    ("N differs from Nref", (0.6, 0.8, 0.0), _incident(10.0), _UP),
    ("non-normalised N", (0.0, 3.0, 0.0), _incident(10.0), _DOWN),
    ("denormal components", (_TINY, 1.0, _TINY), (_TINY, -1.0, 0.0), _UP),
]
_FACEFORWARD_LABELS, _faceforward_hard = _table(_FACEFORWARD_ROWS, ("N", "I", "Nref"))


def _faceforward_sample(rng, n):
    N = _unit(rng, n)
    I = _unit(rng, n)
    Nref = _unit(rng, n)
    while True:
        bad = np.abs(_dot(Nref, I)) < 1e-3
        if not bad.any():
            break
        Nref[bad] = _unit(rng, int(bad.sum()))
    return _f32_grid({"N": N, "I": I, "Nref": Nref})


def _cos_deg(theta_deg):
    return math.cos(math.radians(theta_deg))


_FRESNEL_ROWS = [
    ("normal incidence, air to glass", 1.0, 1.0, 1.5),
    ("normal incidence, glass to air", 1.0, 1.5, 1.0),
    ("normal incidence, air to water", 1.0, 1.0, 1.333),
    ("normal incidence, air to diamond 2.42", 1.0, 1.0, 2.42),
    ("normal incidence, air to index 4.0", 1.0, 1.0, 4.0),
    ("exactly grazing, air to glass (R = 1)", 0.0, 1.0, 1.5),
    ("exactly grazing, glass to air (TIR)", 0.0, 1.5, 1.0),
    ("denormal cos_i, air to glass", _TINY, 1.0, 1.5),
    ("near grazing cos_i = 1e-3, air to glass", 1e-3, 1.0, 1.5),
    ("Brewster angle, air to glass", _cos_deg(math.degrees(math.atan(1.5))), 1.0, 1.5),
    ("45 deg, air to glass", _cos_deg(45.0), 1.0, 1.5),
    ("just below critical, glass to air (k=+4e-3)", _cos_deg(_near_critical(1.5, 4e-3)), 1.5, 1.0),
    ("just above critical, glass to air (k=-4e-3, TIR)", _cos_deg(_near_critical(1.5, -4e-3)), 1.5, 1.0),
    ("TIR 60 deg, glass to air", _cos_deg(60.0), 1.5, 1.0),
    ("index matched n1 = n2 = 1.5", 0.5, 1.5, 1.5),
    ("index matched at grazing (0/0 guarded)", 0.0, 1.5, 1.5),
    ("glass 1.5 to water 1.333, 30 deg", _cos_deg(30.0), 1.5, 1.333),
    ("glass 1.5 to water 1.333, 72.5 deg (TIR)", 0.3, 1.5, 1.333),
    ("diamond 2.42 to air, 20 deg (below critical 24.4)", _cos_deg(20.0), 2.42, 1.0),
    ("diamond 2.42 to air, 30 deg (TIR)", _cos_deg(30.0), 2.42, 1.0),
    ("air to index 4.0, 80 deg", _cos_deg(80.0), 1.0, 4.0),
    ("index 4.0 to air, 12 deg (below critical 14.5)", _cos_deg(12.0), 4.0, 1.0),
    ("index 4.0 to air, 20 deg (TIR)", _cos_deg(20.0), 4.0, 1.0),
    ("cos_i one float32 ulp above 1 (clamped)", 1.0000001192092896, 1.0, 1.5),
    ("negative cos_i (clamped to grazing)", -0.25, 1.0, 1.5),
]
_FRESNEL_LABELS, _fresnel_hard = _table(_FRESNEL_ROWS, ("cos_i", "n1", "n2"))


def _fresnel_sample(rng, n):
    cos_i = rng.random(n)
    from_air = rng.random(n) < 0.5
    other = rng.uniform(1.0, 4.0, n)
    n1 = np.where(from_air, 1.0, rng.uniform(1.0, 2.5, n))
    n2 = np.where(from_air, other, rng.uniform(1.0, 2.5, n))
    swap = rng.random(n) < 0.5
    n1, n2 = np.where(swap, n2, n1), np.where(swap, n1, n2)
    n2 = np.where(np.abs(n1 - n2) < _MATCH_MARGIN, n1, n2)  # exactly matched, or clearly not
    while True:
        bad = (n1 > n2) & _near_critical_band(_snell_k(cos_i, n1 / n2), n1 / n2)
        if not bad.any():
            break
        cos_i[bad] = rng.random(int(bad.sum()))
    return _f32_grid({"cos_i": cos_i, "n1": n1, "n2": n2})


_BEER_ROWS = [
    ("d = 0 (T = 1 exactly)", (1.0, 2.0, 3.0), 0.0),
    ("sigma = 0 (T = 1 exactly)", (0.0, 0.0, 0.0), 5.0),
    ("negative d (clamped to 0)", (1.0, 2.0, 3.0), -0.5),
    ("one channel clear", (0.0, 0.5, 4.0), 1.0),
    ("sigma*d exactly at the cap 80", (80.0, 40.0, 8.0), 1.0),
    ("huge sigma*d (capped, normal float)", (1e4, 1e5, 1e6), 1e4),
    ("sigma*d overflows float32 (capped)", (1e30, 1e30, 1e30), 1e30),
    ("denormal sigma", (_TINY, _TINY, 1.0), 1.0),
    ("denormal d", (1.0, 2.0, 3.0), _TINY),
    ("black absorption colour clamped at 1e-4", tuple(-math.log(1e-4) for _ in range(3)), 1.0),
]
_BEER_LABELS, _beer_hard = _table(_BEER_ROWS, ("sigma", "d"))


def _beer_sample(rng, n):
    sigma = rng.uniform(0.0, 10.0, (n, 3))
    sigma[rng.random((n, 3)) < 0.1] = 0.0
    d = rng.uniform(-0.5, 10.0, n)
    return _f32_grid({"sigma": sigma, "d": d})


_SIGMA_ROWS = [
    ("clear (colour 1: sigma = 0)", (1.0, 1.0, 1.0), 1.0),
    ("half at unit depth", (0.5, 0.5, 0.5), 1.0),
    ("black clamped at 1e-4", (0.0, 0.25, 1.0), 2.0),
    ("thin depth", (0.9, 0.5, 0.1), 0.01),
    ("deep", (0.9, 0.5, 0.1), 100.0),
]
_SIGMA_LABELS, _sigma_hard = _table(_SIGMA_ROWS, ("color", "depth"))


def _sigma_sample(rng, n):
    color = rng.uniform(1e-3, 1.0, (n, 3))
    depth = rng.uniform(0.05, 10.0, n)
    return _f32_grid({"color": color, "depth": depth})

_WRAP_ROWS = [
    ("Lambert (w = 0), lit", 0.5, 0.0),
    ("Lambert (w = 0), facing away", -0.5, 0.0),
    ("full wrap (w = 1), back side", -1.0, 1.0),
    ("n_dot_l = -w (terminator)", -0.25, 0.25),
    ("n_dot_l = 1, w = 0.5", 1.0, 0.5),
    ("denormal n_dot_l", _TINY, 0.0),
]
_WRAP_LABELS, _wrap_hard = _table(_WRAP_ROWS, ("n_dot_l", "w"))


def _wrap_sample(rng, n):
    return _f32_grid({"n_dot_l": rng.uniform(-1.0, 1.0, n), "w": rng.random(n)})


_DIPOLE_ROWS = [
    ("r = 0", 0.0, 0.1, 1.0, 1.3),
    ("no absorption (sigma_a = 0)", 0.5, 0.0, 1.0, 1.3),
    ("no scattering (alpha' = 0)", 0.5, 0.1, 0.0, 1.3),
    ("far from the source (tiny value)", 50.0, 0.1, 1.0, 1.3),
    ("denormal r", _TINY, 0.1, 1.0, 1.3),
    ("eta = 1 (F_dr ~ 0)", 0.5, 0.1, 1.0, 1.0),
    ("eta = 2.42", 0.5, 0.1, 1.0, 2.42),
    ("eta = 3 (top of the F_dr fit)", 0.5, 0.1, 1.0, 3.0),
    ("low absorption, sigma_a/sigma_s' = 0.002", 1.0, 0.0014, 0.70, 1.3),
]
_DIPOLE_LABELS, _dipole_hard = _table(_DIPOLE_ROWS, ("r", "sigma_a", "sigma_s_prime", "eta"))


def _dipole_sample(rng, n):
    return _f32_grid({
        "r": rng.uniform(0.0, 4.0, n),
        "sigma_a": rng.uniform(0.0, 0.5, n),
        "sigma_s_prime": rng.uniform(0.5, 3.0, n),
        "eta": rng.uniform(1.0, 1.6, n),
    })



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
_SIN_TAN_LABELS, _sin_tan_hard = _table(_SIN_TAN_ROWS, ("theta", "n"))


def _sin_tan_sample(rng, n):
    theta = rng.uniform(0.05, 1.55, n)
    from_air = rng.random(n) < 0.6
    rel = np.where(from_air, rng.uniform(1.05, 4.0, n), rng.uniform(0.3, 0.95, n))
    # glass to air: keep sin(theta)/n below 0.98 (away from the critical angle)
    theta = np.where(from_air, theta, np.arcsin(np.minimum(rng.uniform(0.05, 0.98, n) * rel, 1.0)))
    return _f32_grid({"theta": theta, "n": rel})


_SIN_TAN_SLIDE_ROWS = [
    ("tiny theta 1e-3, n = 1.5", 1e-3, 1.5),
    ("45 deg, n = 1.5", math.radians(45.0), 1.5),
    ("theta / n = 0.95 (near the undefined asin)", 1.425, 1.5),
    ("n = 1, 30 deg", math.radians(30.0), 1.0),
    ("air to index 4.0, 80 deg", math.radians(80.0), 4.0),
]
_SIN_TAN_SLIDE_LABELS, _sin_tan_slide_hard = _table(_SIN_TAN_SLIDE_ROWS, ("theta", "n"))


def _sin_tan_slide_sample(rng, n):
    rel = rng.uniform(1.0, 4.0, n)
    theta = np.minimum(rng.uniform(0.05, 1.55, n), rng.uniform(0.05, 0.98, n) * rel)
    return _f32_grid({"theta": theta, "n": rel})


_SCHLICK_SLIDE_ROWS = [
    ("normal incidence, R0 = 0.04 (0.86 instead of 0.04)", 1.0, 0.04),
    ("grazing, R0 = 0.04 (R0 instead of 1)", 0.0, 0.04),
    ("R0 = 0", 0.5, 0.0),
    ("R0 = 1", 0.5, 1.0),
    ("cos_i one float32 ulp above 1 (clamped)", 1.0000001192092896, 0.04),
    ("negative cos_i (clamped)", -0.25, 0.04),
    ("denormal cos_i", _TINY, 0.04),
]
_SCHLICK_SLIDE_LABELS, _schlick_slide_hard = _table(_SCHLICK_SLIDE_ROWS, ("cos_i", "r0"))


def _schlick_slide_sample(rng, n):
    return _f32_grid({"cos_i": rng.random(n), "r0": rng.random(n)})


def _spec(sample, hard, labels, atol, chunk, rtol=0.0):
    return {"sample": sample, "hard": hard, "hard_labels": labels,
            "atol": atol, "rtol": rtol, "chunk": chunk}


TWIN_SPECS = {
    "reflect": _spec(_reflect_sample, _reflect_hard, _REFLECT_LABELS, 1e-5, None),
    "refract": _spec(_refract_sample, _refract_hard, _REFRACT_LABELS, 2e-5, None),
    "faceforward": _spec(_faceforward_sample, _faceforward_hard, _FACEFORWARD_LABELS, 1e-6, None),
    "refract_bec97": _spec(_bec97_sample, _bec97_hard, _REFRACT_LABELS, 2e-5,
                           "optics/refract_bec97.glsl"),
    "refract_bec97_slide": _spec(_bec97_sample, _bec97_hard, _REFRACT_LABELS, 5e-5,
                                 "optics/refract_bec97.glsl"),
    "fresnel_exact": _spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel.glsl"),
    "fresnel_schlick": _spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel.glsl"),
    "fresnel_s": _spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel_polarised.glsl"),
    "fresnel_p": _spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5, "optics/fresnel_polarised.glsl"),
    "fresnel_sin_tan": _spec(_sin_tan_sample, _sin_tan_hard, _SIN_TAN_LABELS, 2e-5, "optics/fresnel_slide.glsl"),
    "fresnel_sin_tan_slide": _spec(_sin_tan_slide_sample, _sin_tan_slide_hard, _SIN_TAN_SLIDE_LABELS, 2e-5,
                                   "optics/fresnel_slide.glsl", rtol=1e-5),
    "fresnel_schlick_slide": _spec(_schlick_slide_sample, _schlick_slide_hard, _SCHLICK_SLIDE_LABELS, 1e-6,
                                   "optics/fresnel_slide.glsl"),
    "transmitted_radiance_scale": _spec(_fresnel_sample, _fresnel_hard, _FRESNEL_LABELS, 2e-5,
                                        "optics/transmitted_radiance.glsl", rtol=1e-5),
    "beer_lambert": _spec(_beer_sample, _beer_hard, _BEER_LABELS, 1e-6, "optics/beer_lambert.glsl"),
    "absorption_sigma": _spec(_sigma_sample, _sigma_hard, _SIGMA_LABELS, 1e-6, "optics/beer_lambert.glsl",
                              rtol=1e-5),
    "wrap_diffuse": _spec(_wrap_sample, _wrap_hard, _WRAP_LABELS, 1e-6, "optics/wrap_diffuse.glsl"),
    "dipole_rd": _spec(_dipole_sample, _dipole_hard, _DIPOLE_LABELS, 1e-5, "optics/dipole.glsl",
                       rtol=1e-4),
}
"""Cross-language test registry: GLSL function name -> how to compare it with its twin."""
