"""Materials declare physics only; render options choose how it is approximated.

``Glass`` is a smooth dielectric (refraction, Fresnel, dispersion, absorption). ``Mirror`` and
``Diffuse`` are opaque, for the slides' reflection examples and for scenes that need something
for a dynamic cube map to see. ``Translucent`` is a scattering medium (the subsurface slides;
its rungs are the option ``sss``, glfx/passes/sss.py).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from . import optics


class Material:
    """Base class. ``transmissive`` tells the planner whether light passes through."""
    transmissive = False

    @property
    def kind(self) -> str:
        return type(self).__name__.lower()


def _positive(name, v):
    if isinstance(v, bool):
        raise ValueError(f"{name} must be a number; got {v!r}")
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number; got {v!r}") from None
    if not math.isfinite(f) or f <= 0:
        raise ValueError(f"{name} must be finite and > 0; got {v!r}")
    return f


IOR_RANGE = (1e-3, 1e3)
"""Absolute indices a Glass accepts. Real dielectrics lie between 1 and about 4; beyond this range
float32 shading (the radiance scale (n2/n1)^2, products of indices) loses the result."""
ABSORPTION_DEPTH_RANGE = (1e-6, 1e6)
"""World units: outside it the absorption coefficient -ln(colour)/depth leaves float32's range."""


def _ior(name, v):
    f = _positive(name, v)
    lo, hi = IOR_RANGE
    if not lo <= f <= hi:
        raise ValueError(f"{name} must be in [{lo:g}, {hi:g}]; got {v!r}: real dielectrics lie between 1 and about 4, "
                         "and beyond this range float32 shading overflows ((n2/n1)^2, products of indices)")
    return f


class Glass(Material):
    """A clear or coloured dielectric.

    Parameters
    ----------
    ior : float, str or (r, g, b), default 1.5
        Absolute index of refraction (air = 1.0), in [0.001, 1000] (:data:`IOR_RANGE`). A catalogue name (``"bk7"``,
        ``"fused_silica"``, ``"sf11"``, ``"water"``, ``"diamond"``) gives a dispersive glass;
        an ``(r, g, b)`` triple is the slide's per-channel index, used as is.
    absorption_color : (r, g, b) or "#rrggbb", optional
        Linear transmittance reached at ``absorption_depth`` (glTF KHR_materials_volume), each
        in (0, 1]. A hex string is an sRGB picker colour and is linearised first. 0 is clamped
        to 1e-4 with a warning; > 1 is rejected. ``None`` means no absorption.
    absorption_depth : float, default 1.0
        World units, in [1e-6, 1e6].
    abbe : float, optional
        Abbe number V_d > 0: with a numeric ``ior`` >= 1 (taken as n_d) it gives dispersion by the
        glTF KHR_materials_dispersion model.
    """
    transmissive = True

    def __init__(self, ior=1.5, absorption_color=None, absorption_depth=1.0, abbe=None, name=None):
        self.glass = None
        if isinstance(ior, np.ndarray) and ior.ndim == 0:
            ior = ior.item()      # a 0-d array is a scalar (or a catalogue name)
        if isinstance(ior, str):
            from . import glasses
            glasses.lookup(ior)  # raises ValueError listing the known glasses
            self.glass = ior
            self.ior_rgb = None
        elif isinstance(ior, (tuple, list, np.ndarray)):
            v = [_ior("Glass ior component", x) for x in ior]
            if len(v) != 3:
                raise ValueError(f"Glass ior as a colour needs 3 values (r, g, b); got {len(v)}")
            self.ior_rgb = tuple(v)
        else:
            self.ior_rgb = None
            self._nd = _ior("Glass ior", ior)
        self.ior = ior if not isinstance(ior, (list, np.ndarray)) else tuple(ior)
        self.abbe = None if abbe is None else _positive("Glass abbe", abbe)
        if self.abbe is not None and (self.glass is not None or self.ior_rgb is not None):
            raise ValueError("Glass abbe applies to a single numeric ior (taken as n_d); "
                             "catalogue glasses and (r, g, b) indices already define dispersion")
        if self.abbe is not None and self._nd < 1.0:
            raise ValueError(f"Glass ior={ior!r} with abbe needs ior >= 1: the KHR_materials_dispersion model "
                             "n(lambda) = n_d + (n_d - 1)/V_d (...) reverses the dispersion below 1")
        self.absorption_depth = _positive("Glass absorption_depth", absorption_depth)
        lo, hi = ABSORPTION_DEPTH_RANGE
        if not lo <= self.absorption_depth <= hi:
            raise ValueError(f"Glass absorption_depth must be in [{lo:g}, {hi:g}] world units; got {absorption_depth!r}: "
                             "the absorption coefficient -ln(colour)/depth would leave float32's range")
        self.absorption_color = None
        if absorption_color is not None:
            self.absorption_color = _absorption_color(absorption_color)
        self.name = name or (self.glass or "glass")

    @property
    def dispersive(self) -> bool:
        """True when the index varies with wavelength (catalogue glass, abbe, or an RGB index)."""
        return self.glass is not None or self.abbe is not None or (
            self.ior_rgb is not None and len(set(self.ior_rgb)) > 1)

    @property
    def absorbs(self) -> bool:
        return self.absorption_color is not None and any(c < 1.0 for c in self.absorption_color)

    def ior_at(self, wavelength_nm) -> np.ndarray:
        """Absolute index at the given wavelengths (nm), float64."""
        lam = np.asarray(wavelength_nm, np.float64)
        if self.glass is not None:
            from . import glasses
            return np.asarray(glasses.glass_ior(self.glass, lam), np.float64)
        if self.abbe is not None:
            return np.asarray(optics.ior_from_abbe(lam, self._nd, self.abbe), np.float64)
        if self.ior_rgb is not None:
            # the slide's per-channel index: red, green, blue at 650, 550, 450 nm
            return np.interp(lam, [450.0, 550.0, 650.0], self.ior_rgb[::-1])
        return np.full(lam.shape, self._nd)

    @property
    def ior_d(self) -> float:
        """Index at the d line (587.56 nm), or the green channel of an RGB index."""
        if self.ior_rgb is not None:
            return self.ior_rgb[1]
        return float(self.ior_at(587.56))

    def ior_channels(self) -> tuple:
        """Per-channel (r, g, b) index for the three-lookup ``dispersion="rgb"`` rung."""
        if self.ior_rgb is not None:
            return self.ior_rgb
        return tuple(float(x) for x in self.ior_at(np.asarray(optics.rgb_wavelengths(), float)))

    def sigma(self) -> np.ndarray:
        """Absorption coefficient per channel (1 / world unit), float64; zeros when clear."""
        if self.absorption_color is None:
            return np.zeros(3)
        from . import optics
        return np.asarray(optics.absorption_sigma(np.asarray(self.absorption_color), self.absorption_depth))

    def __repr__(self):
        extra = f", absorption_color={self.absorption_color}, absorption_depth={self.absorption_depth}" \
            if self.absorption_color else ""
        return f"Glass(ior={self.ior!r}{', abbe=' + str(self.abbe) if self.abbe else ''}{extra})"


def _absorption_color(c):
    if isinstance(c, str):
        from . import optics
        c = optics.hex_to_linear(c)
    a = np.asarray(c, np.float64)
    if a.shape != (3,):
        raise ValueError(f"Glass absorption_color needs 3 values (r, g, b) in (0, 1]; got {c!r}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"Glass absorption_color must be finite; got {c!r}")
    if np.any(a > 1.0):
        raise ValueError(f"Glass absorption_color components must be <= 1 (a transmittance cannot "
                         f"exceed 1: glass does not add light); got {tuple(float(x) for x in a)}")
    if np.any(a < 0.0):
        raise ValueError(f"Glass absorption_color components must be >= 0; got {tuple(float(x) for x in a)}")
    if np.any(a < 1e-4):
        warnings.warn(f"Glass absorption_color {tuple(float(x) for x in a)} has components below 1e-4; they are clamped to "
                      "1e-4 (pure black would need an infinite absorption coefficient, ln 0)", UserWarning,
                      stacklevel=3)
        a = np.maximum(a, 1e-4)
    return tuple(float(x) for x in a)


@dataclass(eq=False)
class Mirror(Material):
    """A perfect mirror with reflectance ``color`` (linear RGB in [0, 1])."""
    color: tuple = (1.0, 1.0, 1.0)

    def __post_init__(self):
        self.color = _unit_color("Mirror color", self.color)


@dataclass(eq=False)
class Diffuse(Material):
    """An opaque Lambertian surface lit by the environment (its SH9 irradiance) and the scene's
    lights (:mod:`glfx.envmap_irradiance`).

    Parameters
    ----------
    color : (r, g, b), default (0.8, 0.8, 0.8)
        Albedo, linear, in [0, 1].
    checker : (r, g, b), optional
        A second albedo in the odd cells of a world-space checkerboard (a table, a floor);
        stored to 8 bits per channel (the traced mode packs it so), in [0, 1].
    checker_size : float, default 0.25
        The checker's cell, world units, > 0.
    """
    color: tuple = (0.8, 0.8, 0.8)
    checker: tuple | None = None
    checker_size: float = 0.25

    def __post_init__(self):
        self.color = _unit_color("Diffuse color", self.color)
        if self.checker is not None:
            self.checker = tuple(round(255.0 * x) / 255.0 for x in _unit_color("Diffuse checker", self.checker))
        self.checker_size = _positive("Diffuse checker_size", self.checker_size)


def _unit_color(name, c):
    try:
        a = np.asarray(c, np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 finite values in [0, 1]; got {c!r}") from None
    if a.shape != (3,) or not np.all(np.isfinite(a)) or np.any(a < 0) or np.any(a > 1):
        raise ValueError(f"{name} must be 3 finite values in [0, 1]; got {c!r}")
    return tuple(float(x) for x in a)


# ----------------------------------------------------------------------------- translucent media
#
# ``Translucent``: a material in which light scatters below the surface (slides "Sub-surface
# Scattering", "BRDF", "Real-time BSSRDF Approximation", "Approximated Sub Surface Scattering in GLSL").
#
# The material declares physics only: absorption and scattering coefficients, the phase function's
# mean cosine ``g`` and the index of refraction, plus the artistic constants of the cheap rungs.
# The render option ``sss`` chooses how the transport is approximated (PHYSICS.md section 8):
#
# =============  =========================================================================
# ``sss=``       what is computed
# =============  =========================================================================
# ``wrap``       Green's wrap lighting and the scatter band near the terminator (no thickness)
# ``frostbite``  Barre-Brisebois & Bouchard's back light times a precomputed local thickness
# ``depth-map``  Green's light-space depth map: the path inside is s = depth - d_in
# ``dipole``     Jensen et al. 2001's dipole summed over a light-space irradiance map
# =============  =========================================================================
#
# A translucent object is lit by the scene's directional lights (``Scene(lights=[...])``); the
# environment is seen around it but does not light it.
#
# Slide erratum (statement 9): the scattering albedo is NOT "the ratio of absorption to
# scattering"; it is scattering over extinction, ``alpha = sigma_s / (sigma_s + sigma_a)``
# (:attr:`Translucent.single_scattering_albedo`).


def _translucent_number(name, v, lo=None, hi=None, lo_open=False, hi_open=False, why=""):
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
"""Largest Translucent sigma_a or sigma_s accepted (1 / world unit): the dipole squares sigma_t' in float32."""


def _translucent_rgb(name, v, lo=0.0, hi=None, why=""):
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
    transmissive = True

    def __init__(self, albedo=None, sigma_a=(0.05, 0.2, 0.6), sigma_s=8.0, g=0.0, ior=1.3, wrap=0.5,
                 scatter_color=None, scatter_width=0.3, distortion=0.2, power=4.0, scale=1.0, ambient=0.0,
                 name=None):
        self.sigma_a = _translucent_rgb("sigma_a", sigma_a, 0.0, SIGMA_MAX, why="an absorption coefficient, 1 / world "
                                        "unit; beyond 1e6 float32 shading overflows (sigma_t'^2 in the dipole)")
        self.sigma_s = _translucent_rgb("sigma_s", sigma_s, 0.0, SIGMA_MAX, why="a scattering coefficient, 1 / world "
                                        "unit; beyond 1e6 float32 shading overflows (sigma_t'^2 in the dipole)")
        if min(self.sigma_s) <= 0.0:
            raise ValueError(f"Translucent sigma_s must be > 0 in every channel; got {self.sigma_s}: a medium that "
                             "does not scatter has no subsurface light (use glfx.Glass with absorption_color)")
        self.g = _translucent_number("g", g, -1.0, 1.0, lo_open=True, hi_open=True,
                         why="the phase function's mean cosine; g = 1 would never deflect light")
        self.ior = _translucent_number("ior", ior, 1.0, 3.0, why="relative to the air around it; Jensen's F_dr is fitted on [1, 3]")
        self.wrap = _translucent_number("wrap", wrap, 0.0, 1.0, why="0 is Lambert, 1 wraps light all the way round")
        self.scatter_width = _translucent_number("scatter_width", scatter_width, 0.0, 0.5, lo_open=True,
                                     why="the band spans D in [0, 2W] of the diffuse term in [0, 1]")
        self.distortion = _translucent_number("distortion", distortion, 0.0)
        self.power = _translucent_number("power", power, 0.0, lo_open=True, why="pow(x, p <= 0) is undefined at x = 0")
        self.scale = _translucent_number("scale", scale, 0.0)
        self.ambient = _translucent_number("ambient", ambient, 0.0)
        self.albedo = self.dipole_albedo() if albedo is None else _translucent_rgb("albedo", albedo, 0.0, 1.0)
        self.scatter_color = tuple(0.5 * a * a for a in self.albedo) if scatter_color is None else \
            _translucent_rgb("scatter_color", scatter_color)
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
