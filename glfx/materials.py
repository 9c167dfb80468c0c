"""Materials declare physics only; render options choose how it is approximated.

``Glass`` is a smooth dielectric (refraction, Fresnel, dispersion, absorption). ``Mirror`` and
``Diffuse`` are opaque, for the slides' reflection examples and for scenes that need something
for a dynamic cube map to see.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np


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
            from . import optics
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
        from . import optics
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
                         f"exceed 1: glass does not add light); got {tuple(a)}")
    if np.any(a < 0.0):
        raise ValueError(f"Glass absorption_color components must be >= 0; got {tuple(a)}")
    if np.any(a < 1e-4):
        warnings.warn(f"Glass absorption_color {tuple(a)} has components below 1e-4; they are clamped to "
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
    """An opaque Lambertian surface lit by the environment, albedo ``color`` in [0, 1]."""
    color: tuple = (0.8, 0.8, 0.8)

    def __post_init__(self):
        self.color = _unit_color("Diffuse color", self.color)


def _unit_color(name, c):
    try:
        a = np.asarray(c, np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 finite values in [0, 1]; got {c!r}") from None
    if a.shape != (3,) or not np.all(np.isfinite(a)) or np.any(a < 0) or np.any(a > 1):
        raise ValueError(f"{name} must be 3 finite values in [0, 1]; got {c!r}")
    return tuple(float(x) for x in a)
