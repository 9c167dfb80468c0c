"""``Translucent``: a material in which light scatters below the surface (slides "Sub-surface
Scattering", "BRDF", "Real-time BSSRDF Approximation", "Approximated Sub Surface Scattering in GLSL").

The material declares physics only: absorption and scattering coefficients, the phase function's
mean cosine ``g`` and the index of refraction, plus the artistic constants of the cheap rungs.
The render option ``sss`` chooses how the transport is approximated (PHYSICS.md section 8):

=============  =========================================================================
``sss=``       what is computed
=============  =========================================================================
``wrap``       Green's wrap lighting and the scatter band near the terminator (no thickness)
``frostbite``  Barre-Brisebois & Bouchard's back light times a precomputed local thickness
``depth-map``  Green's light-space depth map: the path inside is s = depth - d_in
``dipole``     Jensen et al. 2001's dipole summed over a light-space irradiance map
=============  =========================================================================

A translucent object is lit by the scene's directional lights (``Scene(lights=[...])``); the
environment is seen around it but does not light it.

Slide erratum (statement 9): the scattering albedo is NOT "the ratio of absorption to
scattering"; it is scattering over extinction, ``alpha = sigma_s / (sigma_s + sigma_a)``
(:attr:`Translucent.single_scattering_albedo`).
"""
from __future__ import annotations

import math

import numpy as np

from . import optics
from .materials import Material
from .planner import Option, register_option

SSS_MODES = ("wrap", "frostbite", "depth-map", "dipole")

register_option(Option("sss", "depth-map", SSS_MODES,
                       doc="how light scattered below a Translucent surface is approximated"))
register_option(Option("sss_attenuation", "extinction", ("extinction", "dipole"),
                       doc="sss='depth-map': Green's exp(-sigma_t s), or the dipole's reflectance beyond s"))
register_option(Option("sss_map_size", 32, low=8, high=1024, kind=int,
                       doc="texels per side of the light-space map of sss='depth-map' and 'dipole'"))


def _number(name, v, lo=None, hi=None, lo_open=False, hi_open=False, why=""):
    if isinstance(v, bool):
        raise ValueError(f"Translucent {name} must be a number; got {v!r}")
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"Translucent {name} must be a number; got {v!r}") from None
    bad = not math.isfinite(f) or (lo is not None and (f <= lo if lo_open else f < lo)) or \
        (hi is not None and (f >= hi if hi_open else f > hi))
    if bad:
        lo_s = "" if lo is None else ("(" if lo_open else "[") + f"{lo}"
        hi_s = "" if hi is None else f"{hi}" + (")" if hi_open else "]")
        raise ValueError(f"Translucent {name} must be finite and in {lo_s or '(-inf'}, {hi_s or 'inf)'}"
                         f"{' (' + why + ')' if why else ''}; got {v!r}")
    return f


SIGMA_MAX = 1e6
"""Largest sigma_a or sigma_s accepted (1 / world unit): the dipole squares sigma_t' in float32."""


def _rgb(name, v, lo=0.0, hi=None, why=""):
    try:
        a = np.asarray(v, np.float64)
    except (TypeError, ValueError):
        a = None
    if a is not None and a.ndim == 0:
        a = np.full(3, float(a))
    if a is None or a.shape != (3,):
        raise ValueError(f"Translucent {name} must be a number or 3 numbers (r, g, b); got {v!r}")
    if not np.all(np.isfinite(a)) or np.any(a < lo) or (hi is not None and np.any(a > hi)):
        rng = f"in [{lo}, {hi}]" if hi is not None else f">= {lo}"
        raise ValueError(f"Translucent {name} components must be finite and {rng}"
                         f"{' (' + why + ')' if why else ''}; got {tuple(float(x) for x in a)}")
    return tuple(float(x) for x in a)


class Translucent(Material):
    """A homogeneous scattering medium behind a smooth dielectric boundary (wax, jade, skin, milk).

    Parameters
    ----------
    albedo : (r, g, b), optional
        Diffuse colour of the cheap rungs (wrap, frostbite, depth-map), linear, each in [0, 1].
        ``None``: the colour the dipole gives a flat, front-lit slab seen head on,
        ``(1 - R0)^2 R_total(alpha', eta)`` (so every rung agrees on a flat lit surface).
    sigma_a : float or (r, g, b), default (0.05, 0.2, 0.6)
        Absorption coefficient, 1 / world unit, >= 0.
    sigma_s : float or (r, g, b), default 8.0
        Scattering coefficient, 1 / world unit, > 0 (a medium that does not scatter is a
        ``Glass`` with absorption).
    g : float, default 0.0
        Mean cosine of the phase function, in (-1, 1); the dipole uses sigma_s' = (1 - g) sigma_s.
    ior : float, default 1.3
        Index of refraction relative to the air around the object, in [1, 3] (the range of
        Jensen's F_dr fit).
    wrap : float, default 0.5
        Green's wrap amount w, in [0, 1] (0 is Lambert).
    scatter_color : (r, g, b), optional
        Colour of Green's scatter band near the terminator, linear, >= 0. ``None``: half the
        albedo squared (light that went deeper is filtered twice).
    scatter_width : float, default 0.3
        Half-width W of the band, in units of the wrapped diffuse term, in (0, 0.5].
    distortion : float, default 0.2
        Frostbite's normal distortion delta, >= 0.
    power : float, default 4.0
        Frostbite's back-light exponent p, > 0.
    scale : float, default 1.0
        Frostbite's back-light scale, >= 0.
    ambient : float, default 0.0
        Frostbite's ambient translucency term, >= 0.
    name : str, optional
    """

    def __init__(self, albedo=None, sigma_a=(0.05, 0.2, 0.6), sigma_s=8.0, g=0.0, ior=1.3, wrap=0.5,
                 scatter_color=None, scatter_width=0.3, distortion=0.2, power=4.0, scale=1.0, ambient=0.0,
                 name=None):
        self.sigma_a = _rgb("sigma_a", sigma_a, 0.0, SIGMA_MAX, why="an absorption coefficient, 1 / world unit; "
                            "beyond 1e6 float32 shading overflows (sigma_t'^2 in the dipole)")
        self.sigma_s = _rgb("sigma_s", sigma_s, 0.0, SIGMA_MAX, why="a scattering coefficient, 1 / world unit; "
                            "beyond 1e6 float32 shading overflows (sigma_t'^2 in the dipole)")
        if min(self.sigma_s) <= 0.0:
            raise ValueError(f"Translucent sigma_s must be > 0 in every channel; got {self.sigma_s}: a medium that "
                             "does not scatter has no subsurface light (use glfx.Glass with absorption_color)")
        self.g = _number("g", g, -1.0, 1.0, lo_open=True, hi_open=True,
                         why="the phase function's mean cosine; g = 1 would never deflect light")
        self.ior = _number("ior", ior, 1.0, 3.0, why="relative to the air around it; Jensen's F_dr is fitted on [1, 3]")
        self.wrap = _number("wrap", wrap, 0.0, 1.0, why="0 is Lambert, 1 wraps light all the way round")
        self.scatter_width = _number("scatter_width", scatter_width, 0.0, 0.5, lo_open=True,
                                     why="the band spans D in [0, 2W] of the diffuse term in [0, 1]")
        self.distortion = _number("distortion", distortion, 0.0)
        self.power = _number("power", power, 0.0, lo_open=True, why="pow(x, p <= 0) is undefined at x = 0")
        self.scale = _number("scale", scale, 0.0)
        self.ambient = _number("ambient", ambient, 0.0)
        self.albedo = self.dipole_albedo() if albedo is None else _rgb("albedo", albedo, 0.0, 1.0)
        self.scatter_color = tuple(0.5 * a * a for a in self.albedo) if scatter_color is None else \
            _rgb("scatter_color", scatter_color)
        self.name = name or "translucent"

    # ---- derived coefficients (float64, per channel)
    @property
    def sigma_s_prime(self) -> np.ndarray:
        """Reduced scattering coefficient ``(1 - g) sigma_s``, 1 / world unit."""
        return (1.0 - self.g) * np.asarray(self.sigma_s)

    @property
    def sigma_t(self) -> np.ndarray:
        """Extinction coefficient ``sigma_a + sigma_s``, 1 / world unit."""
        return np.asarray(self.sigma_a) + np.asarray(self.sigma_s)

    @property
    def sigma_tr(self) -> np.ndarray:
        """The diffusion's effective transport coefficient ``sqrt(3 sigma_a sigma_t')``, 1 / world unit:
        multiply scattered light decays like ``exp(-sigma_tr r)``."""
        return np.sqrt(3.0 * np.asarray(self.sigma_a) * (np.asarray(self.sigma_a) + self.sigma_s_prime))

    @property
    def single_scattering_albedo(self) -> np.ndarray:
        """``sigma_s / sigma_t`` (scattering over extinction; the slide's definition is wrong)."""
        return optics.scattering_albedo(self.sigma_a, self.sigma_s)

    @property
    def reduced_albedo(self) -> np.ndarray:
        """Jensen's ``alpha' = sigma_s' / (sigma_s' + sigma_a)``."""
        return optics.reduced_albedo(self.sigma_a, self.sigma_s_prime)

    def dipole_albedo(self) -> tuple:
        """``(1 - R0)^2 R_total(alpha', eta)``: the dipole's flat-slab colour at normal incidence."""
        r0 = optics.fresnel_r0(1.0, self.ior)
        total = optics.dipole_total_reflectance(self.reduced_albedo, self.ior)
        return tuple(float(x) for x in (1.0 - r0) ** 2 * total)

    def dipole_coefficients(self) -> dict:
        """Per-channel ``sigma_tr, z_r, z_v, alpha_prime`` of :func:`glfx.sss.dipole_coefficients`."""
        from .sss import dipole_coefficients
        return dipole_coefficients(self.sigma_a, self.sigma_s_prime, self.ior)

    def __repr__(self):
        return (f"Translucent(sigma_a={self.sigma_a}, sigma_s={self.sigma_s}, g={self.g}, ior={self.ior}, "
                f"albedo={tuple(round(a, 4) for a in self.albedo)})")
