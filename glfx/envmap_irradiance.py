"""Opaque diffuse surfaces lit by the environment and the scene's lights: float64 twins.

Ramamoorthi & Hanrahan 2001, "An efficient representation for irradiance environment maps"
(SIGGRAPH): the irradiance of a Lambertian surface with normal N is

    E(N) = sum_{l <= 2, m} A_l L_lm Y_lm(N),   A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4,

with L_lm the environment's real spherical-harmonic coefficients (nine of them: the irradiance
is smooth, and the bands l > 2 add under 1 % for any environment). A directional light of
irradiance ``color`` arriving along ``direction`` adds ``color * max(0, N . -direction)``
(no shadows). Nine coefficients can ring below zero behind a bright small source, so the
environment's part is clamped at 0. The outgoing radiance is ``albedo / pi * E``: a white environment of radiance 1
gives E = pi and the surface shows its albedo exactly (the furnace).

``Diffuse(checker=...)`` alternates the albedo in a world-space checkerboard of cells of
``checker_size`` (a solid texture: parity of floor(x/s) + floor(y/s) + floor(z/s)).

The GLSL chunk is shaders/surface/diffuse_lit.glsl; :func:`sh9_basis` and :func:`checker` are its
twins (tests/test_twins.py), :func:`diffuse_radiance` is the float64 reference of the whole
shading (tests/test_scenes_opaque.py holds the render to it).
"""
from __future__ import annotations

import math

import numpy as np

SH9_CONSTANTS = (0.5 * math.sqrt(1.0 / math.pi), math.sqrt(3.0 / (4.0 * math.pi)), 0.5 * math.sqrt(15.0 / math.pi),
                 0.25 * math.sqrt(5.0 / math.pi), 0.25 * math.sqrt(15.0 / math.pi))
"""Y_00, the l = 1 factor, the xy/yz/xz factor, the (3z^2 - 1) factor, the (x^2 - y^2) factor."""
SH9_BAND = (0, 1, 1, 1, 2, 2, 2, 2, 2)
"""The band l of each of the nine coefficients (order: 00, 1-1, 10, 11, 2-2, 2-1, 20, 21, 22)."""
A_HAT = (math.pi, 2.0 * math.pi / 3.0, math.pi / 4.0)
"""The clamped-cosine convolution's factor per band (Ramamoorthi & Hanrahan 2001, eq. 8)."""
QUADRATURE = 128
"""Gauss-Legendre nodes in z of the quadrature that projects an environment (2x as many in phi)."""


def sh9_basis(normal, index):
    """Real spherical harmonic ``index`` (0..8) at unit ``normal``: twin of GLSL ``sh9_basis``.

    Parameters
    ----------
    normal : (..., 3) float
        Unit direction (x, y, z), world axes.
    index : (...) int
        0: Y_00; 1, 2, 3: Y_1-1 (y), Y_10 (z), Y_11 (x); 4..8: Y_2-2 (xy), Y_2-1 (yz),
        Y_20 (3z^2 - 1), Y_21 (xz), Y_22 (x^2 - y^2).

    Returns
    -------
    (...) float64
    """
    n = np.asarray(normal, np.float64)
    x, y, z = n[..., 0], n[..., 1], n[..., 2]
    c0, c1, c2, c3, c4 = SH9_CONSTANTS
    table = np.stack([np.full_like(x, c0), c1 * y, c1 * z, c1 * x, c2 * x * y, c2 * y * z,
                      c3 * (3.0 * z * z - 1.0), c2 * x * z, c4 * (x * x - y * y)], axis=-1)
    i = np.asarray(index).astype(np.int64)
    if np.any((i < 0) | (i > 8)):
        raise ValueError(f"sh9_basis index must be 0..8; got {np.unique(i[(i < 0) | (i > 8)]).tolist()}")
    return np.take_along_axis(table, np.broadcast_to(i, x.shape)[..., None], axis=-1)[..., 0]


def checker(position, size):
    """1 in the odd cells of a world-space checkerboard of cell ``size``, else 0: twin of GLSL
    ``checker``. ``size <= 0`` means no checker (0 everywhere)."""
    p = np.asarray(position, np.float64)
    s = np.asarray(size, np.float64)
    safe = np.where(s > 0, s, 1.0)[..., None]
    k = np.floor(p / safe).sum(-1)
    return np.where(s > 0, np.mod(k, 2.0), 0.0)


def _directions(n):
    """Gauss-Legendre nodes in z (n) times midpoints in phi (2n): directions and solid angles,
    exact for the products of spherical harmonics up to band n - 1."""
    z, wz = np.polynomial.legendre.leggauss(n)
    phi = (np.arange(2 * n) + 0.5) * math.pi / n
    z, phi = np.meshgrid(z, phi, indexing="ij")
    r = np.sqrt(np.maximum(1.0 - z * z, 0.0))
    d = np.stack([r * np.cos(phi), r * np.sin(phi), z], -1).reshape(-1, 3)
    return d, np.repeat(wz * (math.pi / n), 2 * n)


def sh9_coefficients(env, view=None, quadrature: int = QUADRATURE) -> np.ndarray:
    """The nine irradiance coefficients ``A_l L_lm`` of an environment, (9, 3) float64.

    ``L_lm`` is projected by a product quadrature (Gauss-Legendre in z, ``quadrature`` nodes;
    ``2 quadrature`` midpoints in phi) of the environment's float64 twin
    (:meth:`glfx.Environment.evaluate`): exact for an environment of bands below ``quadrature - 2``,
    a constant one included.

    Parameters
    ----------
    env : glfx.Environment
    view : (4, 4) float, optional
        The view a sphere map was made for (see :func:`glfx.envmap.evaluate`).
    quadrature : int, default 128
    """
    from . import envmap
    d, w = _directions(int(quadrature))
    L = envmap.evaluate(env, d, view) if view is not None else env.evaluate(d)
    Y = np.stack([sh9_basis(d, i) for i in range(9)], 0)                     # (9, N)
    coeffs = (Y * w) @ np.asarray(L, np.float64)                             # (9, 3)
    return coeffs * np.asarray([A_HAT[b] for b in SH9_BAND])[:, None]


def sh9_irradiance(normal, coeffs) -> np.ndarray:
    """E(N) = sum_i coeffs[i] Y_i(N), (..., 3) float64, from :func:`sh9_coefficients`."""
    n = np.asarray(normal, np.float64)
    Y = np.stack([sh9_basis(n, i) for i in range(9)], -1)                    # (..., 9)
    return Y @ np.asarray(coeffs, np.float64)


def light_irradiance(normal, lights) -> np.ndarray:
    """Sum of ``color * max(0, N . -direction)`` over ``lights`` (glfx.Light), (..., 3) float64."""
    n = np.asarray(normal, np.float64)
    E = np.zeros(n.shape[:-1] + (3,))
    for li in lights:
        cos = np.maximum(-(n @ np.asarray(li.direction, np.float64)), 0.0)
        E += cos[..., None] * np.asarray(li.color, np.float64)
    return E


def albedo_at(material, position) -> np.ndarray:
    """The albedo of a :class:`glfx.Diffuse` at world ``position`` (its checker applied), (..., 3)."""
    p = np.asarray(position, np.float64)
    a = np.broadcast_to(np.asarray(material.color, np.float64), p.shape).copy()
    if material.checker is None:
        return a
    odd = checker(p, material.checker_size)[..., None] > 0.5
    return np.where(odd, np.asarray(material.checker, np.float64), a)


def diffuse_radiance(material, position, normal, coeffs, lights=()) -> np.ndarray:
    """Float64 reference of the diffuse shading: ``albedo(P) / pi * (E_env(N) + E_lights(N))``.

    Parameters
    ----------
    material : glfx.Diffuse
    position, normal : (..., 3) float
        World position and unit normal on the lit side.
    coeffs : (9, 3) float
        :func:`sh9_coefficients` of the scene's environment.
    lights : sequence of glfx.Light
    """
    E = np.maximum(sh9_irradiance(normal, coeffs), 0.0) + light_irradiance(normal, lights)
    return albedo_at(material, position) / math.pi * E
