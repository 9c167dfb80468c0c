"""Float64 twins of refraction and reflection directions (slide "Refraction"; PHYSICS.md section 2).

``reflect``, ``refract``, ``faceforward`` mirror the GLSL built-ins; ``refract_bec97`` is the slide's
[Bec97] form in ``shaders/optics/refract_bec97.glsl`` (corrected), ``refract_bec97_slide`` the slide as
printed (statement 2's extra factor n), for the lesson to show beside it.

Conventions (CONVENTIONS.md, PHYSICS.md section 0): ``I`` points toward the surface, ``N`` is the unit
normal on the incident side, ``eta = n1 / n2`` as in GLSL ``refract``, ``cos_i = -dot(N, I)``. Material
parameters are validated (``ValueError`` says what and why); per-element inputs are not (NaN in, NaN out).
The cross-language test's inputs and tolerances are in :mod:`glfx.twin_specs`.
"""
from __future__ import annotations

import numpy as np

from .numerics import ETA_WHY as _ETA_WHY, dot as _dot, positive as _positive, vec3 as _vec3



def snell_k(cos_i, eta):
    """k = 1 - eta^2 (1 - cos_i^2) = cos^2(theta_t); k < 0 means total internal reflection."""
    return 1.0 - eta * eta * (1.0 - cos_i * cos_i)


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
    return _bec97(L, N, n, k_scale=False)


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
    return _bec97(L, N, n, k_scale=True)


def _bec97(L, N, n, k_scale):
    """Both versions of the slide's formula: ``k_scale`` multiplies k by n, as the slide prints it."""
    L = _vec3("L", L)
    N = _vec3("N", N)
    n = _positive("n", n, _ETA_WHY)
    w = n * _dot(L, N)
    radicand = 1.0 + (w - n) * (w + n)
    total_internal_reflection = radicand < 0.0
    k = np.sqrt(np.maximum(radicand, 0.0)) * (n if k_scale else 1.0)
    t = (w - k)[..., None] * N - n[..., None] * L
    return np.where(total_internal_reflection[..., None], 0.0, t)
