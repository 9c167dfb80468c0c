"""Water caustics on a pool floor (slides "Caustics" and "Water Caustics"; PHYSICS.md section 7).

Sunlight refracted by a wavy water surface concentrates into bright lines on the floor. A scene
asks for caustics with a :class:`Water` object and an object ``inside`` it (the floor), lit by a
light; the option ``caustics`` picks one of three ways of computing the caustic irradiance
E(x, z) on the floor's square patch, seen from straight above (orthographic):

========= ====================================== ===========================================
method    what it computes                        what it assumes
========= ====================================== ===========================================
gsc       Guardado & Sanchez-Crespo (GPU Gems 1,  sun at the zenith; light travels straight
          ch. 2): per floor vertex, a vertical    down (no horizontal travel); no focusing
          ray up to the wave, refracted in        Jacobian; no energy conservation. An
          reverse; its angle to the vertical      aesthetic approximation: brightness means
          looks up a sun texture (disc + halo)    "this floor point sees the sun", not flux.
mesh      the physically based forward mesh:      the light is a distant directional sun of
          refract the light at each grid vertex,  zero size (cusps are clamped at the
          hit the floor, E = E0 (1 - F) (A0/A1)   etendue limit of a 0.53 degree sun); no
          exp(-sigma len), blended additively;    self-shadowing between waves; cusps are
          A0/A1 from a geometry shader's triangle resolved only to the grid's projected
          areas (sub-pixel triangles splatted),   cell size; with "derivatives", cusp
          or from screen-space derivatives        slivers are point-sampled (noisy)
photons   the float64 reference: M^2 rays through the same as mesh, with Monte Carlo noise
          the analytic surface, binned on the     ~ 1/sqrt(photons per bin)
          floor, normalised by ray density
========= ====================================== ===========================================

Geometry: the water surface is ``y = h(x, z, t)`` around y = 0 (:class:`WaterSurface`, a sum of
sines), the floor is the plane ``y = -depth``, and the patch is ``[cx - L/2, cx + L/2] x
[cz - L/2, cz + L/2]``. Image column j sees ``x = x_min + (j + 0.5) L / W`` and row i sees
``z = z_min + (i + 0.5) L / H`` (row 0 at z_min: a camera above looking down with up = -Z).

Irradiance: a light of irradiance E0 (``Light.color``) travelling along ``l`` puts the flux
``E0 (-l . N~) dA0`` on the water above a horizontal cell dA0, where ``N~ = (-h_x, 1, -h_z)``
(``-l . N~ = cos(theta_i) dS / dA0``; it is exactly 1 for a sun at the zenith). A fraction
``1 - F(theta_i)`` enters, travels a path ``len`` to the floor and lands on an area dA1, so

    E(x1) = E0 (1 - F) (A0 / A1) exp(-sigma len),   A0 = (-l . N~) dA0,

the slide formula with A0 the beam cross-section caught by the source cell. On a periodic
patch with sigma = 0 the floor receives ``sum E A_bin = E0 A mean((1 - F)(-l . N~))``, which
is ``E0 A mean(1 - F)`` for a sun at the zenith. Light entering water cannot undergo total
internal reflection (eta = 1/1.333 < 1); GSC's reverse ray (water to air, eta = 1.333) can.

This module holds the slide's float64 twins (each GLSL function under ``shaders/caustics/`` has
one here, of the same name and argument order, tested through :mod:`glfx.twin_specs.caustics`),
the analytic surface (:class:`WaterSurface`), the material (:class:`Water`), the problem an
executor solves (:class:`Pool`), and the facade :class:`WaterCaustics` that renders a caustic map
through the planner. The effect and the GPU passes are glfx/passes/caustics.py; the float64 photon
histogram is :func:`glfx.reference.caustics.photon_histogram`. The wave parameters are compile-time
constants of the programs (:meth:`WaterSurface.defines`); time is a uniform.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from . import optics
from .materials import Glass
from .numerics import dot as _dot, f64 as _f64

__all__ = ["WaterSurface", "Water", "Pool", "WaterCaustics", "pool_objects", "wave_state",
           "water_normal_from_gradient", "water_height", "water_gradient", "water_normal",
           "refract_to_floor", "caustic_weight", "area_ratio", "triangle_area_ratio", "gsc_angle",
           "gsc_sun", "box_filter", "pool_tiles", "floor_flux", "etendue_limit", "N_WATER", "SUN_RADIUS_DEG",
           "HALO_RADIUS_DEG", "HALO_LEVEL", "WATER_SIGMA", "GSC_NO_SUN", "METHODS", "TWIN_SURFACE"]

N_WATER = 1.333
"""Refractive index of water (PHYSICS.md section 4: a constant is adequate for teaching)."""
SUN_RADIUS_DEG = 0.265
"""Angular radius of the sun's disc, degrees (0.53 degrees across)."""
HALO_RADIUS_DEG = 2.65
"""Angular radius of GSC's sun halo, degrees (about 10x the disc)."""
HALO_LEVEL = 0.25
"""Brightness of GSC's halo next to the disc, relative to the disc (an artistic choice)."""
WATER_SIGMA = (0.34, 0.057, 0.0092)
"""Absorption of pure water at about 650, 550 and 450 nm, 1/m (Pope & Fry 1997 as commonly
quoted; [unconfirmed], from memory). Scene units are metres."""
GRAVITY = 9.81
"""m/s^2, for the deep-water dispersion relation omega = sqrt(g k)."""
GSC_NO_SUN = math.pi / 2
"""What :func:`gsc_angle` returns when the reverse ray is totally internally reflected."""
METHODS = ("gsc", "mesh", "photons")
AREAS = ("derivatives", "geometry")
MAX_WAVES = 32


def etendue_limit(n_water=N_WATER, sun_radius_deg=SUN_RADIUS_DEG):
    """Largest concentration of sunlight any passive optics reaches: ``(n / sin(alpha))^2``.

    The mesh method clamps its area ratio A0/A1 here, so a cusp (A1 -> 0) stays finite at the
    brightness a real sun of angular radius alpha could produce. About 8.2e4 for water.

    Parameters
    ----------
    n_water : float, default 1.333
        Index of the medium the light concentrates in, > 0.
    sun_radius_deg : float, default 0.265
        Angular radius of the sun, degrees, in (0, 90].
    """
    return float((n_water / math.sin(math.radians(sun_radius_deg))) ** 2)


# ----------------------------------------------------------------------------- float64 twins

def _waves(waves):
    return TWIN_SURFACE.waves if waves is None else _f64(waves).reshape(-1, 5)


def _phases(x, z, t, w):
    """Wave phases psi_i = k_i . (x, z) - omega_i t + phi_i, shape (..., K)."""
    x, z, t = (_f64(a)[..., None] for a in (x, z, t))
    return x * w[:, 1] + z * w[:, 2] + (w[:, 4] - t * w[:, 3])


def wave_state(x, z, t, w, height=True):
    """``(h, dh/dx, dh/dz)`` of the waves ``w`` (h is None unless asked for): one phase
    evaluation shared by the height and the gradient."""
    psi = _phases(x, z, t, w)
    c = np.cos(psi) * w[:, 0]
    h = np.sin(psi) @ w[:, 0] if height else None
    return h, c @ w[:, 1], c @ w[:, 2]


def water_height(x, z, t, waves=None):
    """Height of the sum-of-sines surface, ``h = sum_i A_i sin(k_i . (x, z) - omega_i t + phi_i)``.

    Twin of ``water_height`` in ``shaders/caustics/water_surface.glsl``, where the waves are
    compile-time constants (:meth:`WaterSurface.defines`).

    Parameters
    ----------
    x, z : array_like, float64, world units
        Horizontal position.
    t : array_like, float64, seconds
        Time.
    waves : (K, 5) array, optional
        Rows ``(A, k_x, k_z, omega, phi)`` (:attr:`WaterSurface.waves`); default the surface
        the cross-language test compiles, :data:`TWIN_SURFACE`.

    Returns
    -------
    ndarray, float64, world units.
    """
    w = _waves(waves)
    return np.sin(_phases(x, z, t, w)) @ w[:, 0]


def water_gradient(x, z, t, waves=None):
    """``(dh/dx, dh/dz) = sum_i A_i cos(psi_i) (k_x, k_z)``; see :func:`water_height`.

    Returns
    -------
    ndarray (..., 2), float64, unitless slopes.
    """
    _, gx, gz = wave_state(x, z, t, _waves(waves), height=False)
    return np.stack([gx, gz], axis=-1)


def water_normal_from_gradient(gx, gz):
    inv = 1.0 / np.sqrt(1.0 + gx * gx + gz * gz)
    return np.stack([-gx * inv, inv, -gz * inv], axis=-1)


def water_normal(x, z, t, waves=None):
    """Upward unit normal ``normalize(-dh/dx, 1, -dh/dz)``; see :func:`water_height`.

    Returns
    -------
    ndarray (..., 3), float64, unit, y > 0.
    """
    _, gx, gz = wave_state(x, z, t, _waves(waves), height=False)
    return water_normal_from_gradient(gx, gz)


def refract_to_floor(S, N, light_dir, eta, floor_y):
    """Where the light refracted at surface point S meets the floor: ``S + T (floor_y - S_y)/T_y``.

    ``T = refract(light_dir, N, eta)``. Entering water (eta = 1/1.333 < 1) T always exists;
    when it does not reach the floor (a facet facing away from the light, or total internal
    reflection when eta > 1) the point straight below S is returned; :func:`caustic_weight`
    is 0 there.

    Parameters
    ----------
    S : array_like (..., 3), float64, world units
        Point on the water surface.
    N : array_like (..., 3), float64, unit
        Upward surface normal at S.
    light_dir : array_like (..., 3), float64, unit
        Direction the light travels (y < 0).
    eta : array_like (...), float64, > 0
        n_air / n_water.
    floor_y : array_like (...), float64, world units
        Height of the floor, below S.

    Returns
    -------
    ndarray (..., 3), float64, the hit point (its y is floor_y).
    """
    S, N, L = (_f64(a) for a in (S, N, light_dir))
    S, N, L = np.broadcast_arrays(S, N, L)
    eta, floor_y = np.broadcast_arrays(_f64(eta), _f64(floor_y))
    eta = np.broadcast_to(eta, S.shape[:-1])
    floor_y = np.broadcast_to(floor_y, S.shape[:-1])
    T = optics.refract(L, N, eta)
    misses = (_dot(L, N) >= 0.0) | (T[..., 1] > -1e-6)
    s = (floor_y - S[..., 1]) / np.where(misses, -1.0, T[..., 1])
    hit = S + s[..., None] * T
    below = np.stack([S[..., 0], floor_y, S[..., 2]], axis=-1)
    return np.where(misses[..., None], below, np.stack([hit[..., 0], floor_y, hit[..., 2]], axis=-1))


def caustic_weight(light_dir, N, n_water, sigma, path):
    """Floor irradiance per unit E0 and unit area ratio: ``(1 - F) (-l . N~) exp(-sigma len)``.

    ``-l . N~ = cos(theta_i) / N_y`` is the beam cross-section caught per unit horizontal
    area of the surface (1 for a sun at the zenith), F the exact Fresnel reflectance entering
    water, and the exponential Beer-Lambert absorption along the refracted path. A facet
    facing away from the light (cos(theta_i) <= 0) gets 0.

    Parameters
    ----------
    light_dir : array_like (..., 3), float64, unit
        Direction the light travels.
    N : array_like (..., 3), float64, unit
        Upward surface normal.
    n_water : array_like (...), float64, > 0
        Index of the water (air is 1).
    sigma : array_like (..., 3), float64, 1/world units, >= 0
        Absorption coefficient per channel.
    path : array_like (...), float64, world units, >= 0
        Length of the refracted path from the surface to the floor.

    Returns
    -------
    ndarray (..., 3), float64, >= 0.
    """
    L, N = np.broadcast_arrays(_f64(light_dir), _f64(N))
    ci = -_dot(L, N)
    lit = ci > 0.0
    F = optics.fresnel_exact(np.where(lit, ci, 0.0), 1.0, n_water)
    beam = np.where(lit, ci / np.maximum(N[..., 1], 1e-6), 0.0)
    return ((1.0 - F) * beam)[..., None] * optics.beer_lambert(sigma, path)


def area_ratio(dsdx, dsdy, pixel_area, max_ratio):
    """Area ratio A0/A1 from the screen-space derivatives of the source position.

    ``|det[dFdx(x0), dFdy(x0)]|`` is the source area that lands in one pixel, so dividing by
    the pixel's floor area gives A0/A1; |det| lets a folded (mirrored) sheet count positively.
    The result is clamped to ``max_ratio`` (also when it is NaN or inf).

    Parameters
    ----------
    dsdx, dsdy : array_like (..., 2), float64, world units per pixel
        ``dFdx`` and ``dFdy`` of the source position (x0, z0).
    pixel_area : array_like (...), float64, world units^2, > 0
        Floor area of one pixel.
    max_ratio : array_like (...), float64, > 0
        Cusp clamp (:func:`etendue_limit`).

    Returns
    -------
    ndarray (...), float64, in [0, max_ratio].
    """
    a, b = np.broadcast_arrays(_f64(dsdx), _f64(dsdy))
    r = np.abs(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]) / _f64(pixel_area)
    m = np.broadcast_to(_f64(max_ratio), r.shape)
    with np.errstate(invalid="ignore"):
        return np.where(r < m, r, m)


def _cross2(u, v):
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def triangle_area_ratio(a0, b0, c0, a1, b1, c1, max_ratio):
    """Area ratio A0/A1 of a source triangle (a0, b0, c0) and where it lands (a1, b1, c1).

    The geometry-shader twin of :func:`area_ratio`: |A1| counts folded triangles positively,
    and a collapsed landing triangle (A1 <= A0 / max_ratio, a cusp) gives ``max_ratio``.

    Parameters
    ----------
    a0, b0, c0 : array_like (..., 2), float64, world units
        Source vertices (x0, z0).
    a1, b1, c1 : array_like (..., 2), float64, world units
        Landing vertices (x1, z1) on the floor.
    max_ratio : array_like (...), float64, > 0

    Returns
    -------
    ndarray (...), float64, in [0, max_ratio].
    """
    a0, b0, c0, a1, b1, c1 = (_f64(v) for v in (a0, b0, c0, a1, b1, c1))
    A0 = 0.5 * np.abs(_cross2(b0 - a0, c0 - a0))
    A1 = 0.5 * np.abs(_cross2(b1 - a1, c1 - a1))
    m = np.broadcast_to(_f64(max_ratio), np.broadcast_shapes(A0.shape, A1.shape))
    cusp = A1 * m <= A0
    return np.where(cusp, m, A0 / np.where(cusp, 1.0, A1))


def gsc_angle(N, eta):
    """GSC's lookup angle: the vertical ray from the floor, refracted out of the water at a
    surface of normal N, makes this angle with the vertical (radians).

    The reverse ray travels up (I = +Y) through the downward normal -N with eta = n_water /
    n_air > 1, so it can be totally internally reflected (normal tilt > 48.6 degrees for
    water); then :data:`GSC_NO_SUN` (pi/2: it cannot see the sun) is returned. The angle is
    ``atan(|T_xz|, T_y)``, accurate near 0 where ``acos(T_y)`` is not.

    Parameters
    ----------
    N : array_like (..., 3), float64, unit
        Upward surface normal.
    eta : array_like (...), float64, > 0
        n_water / n_air (1.333).

    Returns
    -------
    ndarray (...), float64, radians in [0, pi/2].
    """
    N = _f64(N)
    up = np.broadcast_to(np.array([0.0, 1.0, 0.0]), N.shape)
    T = optics.refract(up, -N, np.broadcast_to(_f64(eta), N.shape[:-1]))
    total_internal_reflection = np.all(T == 0.0, axis=-1)
    angle = np.arctan2(np.hypot(T[..., 0], T[..., 2]), T[..., 1])
    return np.where(total_internal_reflection, GSC_NO_SUN, angle)


def gsc_sun(angle, sun_radius, halo_radius):
    """GSC's sun texture as a function of angle: 1 on the disc, a quadratic halo beyond.

    ``1`` for angle <= sun_radius, ``HALO_LEVEL (1 - u)^2`` with ``u = (angle - sun_radius) /
    (halo_radius - sun_radius)`` up to halo_radius, 0 beyond. The programs sample a texture
    baked from this function, as the original samples a picture of the sun.

    Parameters
    ----------
    angle : array_like, float64, radians, >= 0
    sun_radius : array_like, float64, radians, > 0
    halo_radius : array_like, float64, radians, > sun_radius

    Returns
    -------
    ndarray, float64 in [0, 1].
    """
    a, rs, rh = np.broadcast_arrays(_f64(angle), _f64(sun_radius), _f64(halo_radius))
    u = np.clip((a - rs) / (rh - rs), 0.0, 1.0)
    return np.where(a <= rs, 1.0, HALO_LEVEL * (1.0 - u) ** 2)


# ----------------------------------------------------------------------------- the surface

def _array(name, v, k=None):
    """(k,) float64 from one value per wave, or from a scalar shared by all k waves."""
    a = _f64(v).reshape(-1) if np.ndim(v) else np.full(k or 1, float(v))
    if k is not None and len(a) != k:
        raise ValueError(f"WaterSurface {name}: expected {k} values (one per wave), got {len(a)}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"WaterSurface {name} must be finite; got {v!r}")
    return a


def _directions(directions, k):
    d = _f64(directions)
    if d.ndim == 2 and d.shape == (k, 2):
        n = np.linalg.norm(d, axis=1)
        if not np.all(np.isfinite(n)) or np.any(n < 1e-12):
            raise ValueError("WaterSurface directions: each (x, z) vector must be finite and non-zero")
        return d / n[:, None]
    a = np.radians(_array("directions (degrees)", directions, k))
    return np.stack([np.cos(a), np.sin(a)], axis=1)


class WaterSurface:
    """An analytic water surface: a sum of travelling sine waves.

    ``h(x, z, t) = sum_i A_i sin(k_i (d_i . (x, z)) - omega_i t + phi_i)`` with
    ``k_i = 2 pi / wavelength_i`` and ``omega_i = k_i c_i``.

    Parameters
    ----------
    amplitudes : (K,) float, world units, >= 0
        Wave amplitudes; K <= 32 (0 waves: flat water).
    wavelengths : (K,) float, world units, > 0
    directions : (K,) float degrees (angle from +X toward +Z) or (K, 2) (x, z) vectors
        Direction each wave travels.
    phases : (K,) float, radians, default 0
    speeds : (K,) float, world units / s, default deep water ``sqrt(g wavelength / 2 pi)``
        Phase speeds (0 freezes a wave).
    """

    def __init__(self, amplitudes, wavelengths, directions, phases=None, speeds=None):
        A = _array("amplitudes", amplitudes)
        k = len(A)
        if k > MAX_WAVES:
            raise ValueError(f"WaterSurface: at most {MAX_WAVES} waves (they are constant arrays in the shaders); "
                             f"got {k}")
        if np.any(A < 0):
            raise ValueError(f"WaterSurface amplitudes must be >= 0 (a phase of pi flips a wave); got {A.min()}")
        lam = _array("wavelengths", wavelengths, k)
        if np.any(lam <= 0):
            raise ValueError(f"WaterSurface wavelengths must be > 0 world units; got {lam.min()}")
        d = _directions(directions, k) if k else np.zeros((0, 2))
        phi = np.zeros(k) if phases is None else _array("phases", phases, k)
        c = np.sqrt(GRAVITY * lam / (2 * np.pi)) if speeds is None else _array("speeds", speeds, k)
        kk = 2 * np.pi / lam
        self.waves = np.column_stack([A, kk * d[:, 0], kk * d[:, 1], kk * c, phi]) if k else np.zeros((0, 5))
        self.waves.setflags(write=False)

    @classmethod
    def flat(cls):
        """Still water: no waves."""
        return cls([], [], [])

    @classmethod
    def from_waves(cls, waves):
        """A surface from its :attr:`waves` rows ``(A, k_x, k_z, omega, phase)`` (a scene file's form).

        Parameters
        ----------
        waves : (K, 5) float
            Amplitude (world units, >= 0), wave vector (radians per world unit, not zero),
            angular frequency (radians / s) and phase (radians) of each wave.
        """
        w = _f64(waves).reshape(-1, 5) if np.size(waves) else np.zeros((0, 5))
        k = np.hypot(w[:, 1], w[:, 2])
        if np.any(k == 0):
            raise ValueError("WaterSurface.from_waves: a wave vector (k_x, k_z) is zero")
        return cls(w[:, 0], 2 * np.pi / k if len(w) else [], w[:, 1:3] if len(w) else [], w[:, 4],
                   w[:, 3] / k if len(w) else None)

    @classmethod
    def tiled(cls, size, modes, amplitudes, phases=None, speeds=None):
        """Waves that tile a square patch of side ``size``: wave i makes ``modes[i] = (m, n)``
        whole cycles across it along x and z (so the patch is periodic).

        Parameters
        ----------
        size : float, world units, > 0
        modes : (K, 2) int, not (0, 0)
        amplitudes, phases, speeds : as for :class:`WaterSurface`
        """
        m = np.asarray(modes)
        if m.ndim != 2 or m.shape[1] != 2 or not np.all(m == np.round(m)):
            raise ValueError(f"WaterSurface.tiled modes must be (K, 2) integers (cycles along x, z); got {modes!r}")
        cycles = np.hypot(m[:, 0], m[:, 1]).astype(float)
        if np.any(cycles == 0):
            raise ValueError("WaterSurface.tiled: mode (0, 0) is not a wave")
        if not size > 0:
            raise ValueError(f"WaterSurface.tiled size must be > 0; got {size!r}")
        return cls(amplitudes, size / cycles, m.astype(float), phases, speeds)

    @classmethod
    def pool(cls, size=1.0, scale=1.0):
        """A swimming-pool surface: five waves that tile a ``size`` patch (wavelengths size/3.2
        to size/6.4, summed slope bound 0.38); the light first folds into cusps about 0.8
        patch widths below the surface.

        Parameters
        ----------
        size : float, default 1.0, world units, > 0
        scale : float, default 1.0, >= 0
            Multiplies every amplitude (0: flat).
        """
        modes = [(3, 1), (-2, 3), (1, -4), (5, 2), (-4, -5)]
        amps = np.array([4.4e-3, 4.0e-3, 3.2e-3, 2.0e-3, 1.2e-3]) * size * scale
        return cls.tiled(size, modes, amps, phases=[0.0, 1.3, 2.1, 4.0, 5.2])

    def __len__(self):
        return len(self.waves)

    def height(self, x, z, t=0.0):
        """:func:`water_height` of this surface (float64, world units)."""
        return water_height(x, z, t, self.waves)

    def gradient(self, x, z, t=0.0):
        """:func:`water_gradient` of this surface, (..., 2)."""
        return water_gradient(x, z, t, self.waves)

    def normal(self, x, z, t=0.0):
        """:func:`water_normal` of this surface, (..., 3) unit."""
        return water_normal(x, z, t, self.waves)

    def max_height(self) -> float:
        """Upper bound of |h|: the sum of the amplitudes."""
        return float(np.sum(self.waves[:, 0]))

    def max_slope(self) -> float:
        """Upper bound of |grad h|: ``sum_i A_i k_i``."""
        return float(np.sum(self.waves[:, 0] * np.hypot(self.waves[:, 1], self.waves[:, 2])))

    def is_periodic(self, size) -> bool:
        """Whether every wave makes whole cycles across a square patch of side ``size``."""
        c = self.waves[:, 1:3] * size / (2 * np.pi)
        return bool(np.all(np.abs(c - np.round(c)) < 1e-6 * np.maximum(1.0, np.abs(c))))

    def defines(self) -> dict:
        """Compile-time constants for ``shaders/caustics/water_surface.glsl``."""
        w = self.waves if len(self.waves) else np.zeros((1, 5))
        vec = ", ".join(f"vec4({a!r}, {kx!r}, {kz!r}, {p!r})" for a, kx, kz, _, p in w.tolist())
        om = ", ".join(repr(float(o)) for o in w[:, 3])
        return {"WATER_WAVE_COUNT": len(self.waves), "WATER_WAVES": f"vec4[{len(w)}]({vec})",
                "WATER_OMEGA": f"float[{len(w)}]({om})"}

    def __repr__(self):
        return f"WaterSurface({len(self)} waves, max height {self.max_height():.3g}, max slope {self.max_slope():.3g})"


TWIN_SURFACE = WaterSurface.pool(1.0)
"""The surface compiled into the GLSL for the cross-language test of the water_* twins."""


# ----------------------------------------------------------------------------- image helpers

def box_filter(image, size, periodic=True):
    """Mean over a ``size`` x ``size`` box around each pixel (the comparisons' common filter).

    Parameters
    ----------
    image : (H, W) or (H, W, C) array
    size : int, odd, >= 1, pixels
    periodic : bool, default True
        Wrap around the edges (a periodic patch); otherwise repeat the edge pixels.

    Returns
    -------
    ndarray, float32, the shape of ``image``.
    """
    if not isinstance(size, numbers.Integral) or size < 1 or size % 2 == 0:
        raise ValueError(f"box filter size must be an odd number of pixels >= 1 (an even box shifts the "
                         f"image by half a pixel); got {size!r}")
    a = _f64(image)
    r = size // 2
    for axis in (0, 1):
        if periodic:
            a = sum(np.roll(a, s, axis=axis) for s in range(-r, r + 1)) / size
        else:
            pad = [(0, 0)] * a.ndim
            pad[axis] = (r, r)
            p = np.pad(a, pad, mode="edge")
            n = a.shape[axis]
            a = sum(np.take(p, range(s, s + n), axis=axis) for s in range(size)) / size
    return a.astype(np.float32)


def floor_flux(image, size):
    """Power landing on the floor patch: ``sum E A_bin`` per channel (world units^2 x E).

    Parameters
    ----------
    image : (H, W, 3) array
        Caustic irradiance.
    size : float, world units, > 0
        Side of the square patch the image covers.
    """
    a = _f64(image)
    return a.sum(axis=(0, 1)) * (size * size / (a.shape[0] * a.shape[1]))


# ----------------------------------------------------------------------------- the effect

def _positive_number(name, v, why, who="WaterCaustics"):
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) or v <= 0:
        raise ValueError(f"{who} {name} must be a finite number > 0 ({why}); got {v!r}")
    return float(v)


def _count(name, v, low, high, why):
    if isinstance(v, bool) or not isinstance(v, numbers.Integral) or not low <= v <= high:
        raise ValueError(f"WaterCaustics {name} must be an integer in [{low}, {high}] ({why}); got {v!r}")
    return int(v)


def _sigma3(v, who):
    s = np.broadcast_to(_f64(v), (3,)).copy() if np.ndim(v) in (0, 1) and np.size(v) in (1, 3) else None
    if s is None or not np.all(np.isfinite(s)) or np.any(s < 0):
        raise ValueError(f"{who} sigma must be a number or 3 numbers >= 0 (absorption per world unit); got {v!r}")
    return s


def check_light(direction, who):
    if direction[1] >= -math.cos(math.radians(85.0)):
        raise ValueError(f"{who} light direction {tuple(direction)} must travel downward, at most "
                         "85 degrees from the zenith (y < -0.087): grazing light crosses many patches")


# ----------------------------------------------------------------------------- the problem

@dataclass(frozen=True, eq=False)
class Pool:
    """One caustics problem, everything a method needs: a water surface around y = 0, a floor
    ``depth`` below it, the square floor patch ``(x_min, z_min, side)`` the map covers, and a
    directional light. Built by :class:`CausticsEffect` from a scene (glfx/passes/caustics.py) and
    by :class:`WaterCaustics` from its arguments; the executors and the photon reference read it.
    """
    surface: WaterSurface
    depth: float
    patch: tuple
    light_dir: tuple = (0.0, -1.0, 0.0)
    light_color: tuple = (1.0, 1.0, 1.0)
    ior: float = N_WATER
    sigma: tuple = WATER_SIGMA
    time: float = 0.0
    sun_radius: float = SUN_RADIUS_DEG
    halo_radius: float = HALO_RADIUS_DEG
    max_ratio: float = 0.0

    @property
    def periodic(self) -> bool:
        """Whether the surface tiles the patch (then the energy balance is exact)."""
        return self.surface.is_periodic(self.patch[2])

    def reach(self) -> float:
        """Bound on the horizontal distance light travels from the surface to the floor.

        The refracted ray lies on the arc between the light and -N, so its angle from the
        vertical is at most ``min(max(tau, theta_l), theta_l + g(theta_l + tau))`` with tau the
        largest normal tilt and ``g(theta) = theta - asin(sin(theta) / n)`` the bending.
        """
        down = math.acos(min(1.0, -self.light_dir[1]))
        tau = math.atan(self.surface.max_slope())
        t = min(down + tau, math.pi / 2)
        bend = t - math.asin(math.sin(t) / self.ior)
        angle = min(max(tau, down), down + bend)
        return (self.depth + self.surface.max_height()) * math.tan(angle)

    def source_region(self, cells: int):
        """``(x_min, z_min, side, cells)``: the surface region whose light can land on the patch,
        on a lattice of ``cells`` per patch side (extended by whole cells)."""
        x0, z0, L = self.patch
        h = L / cells
        ext = int(math.ceil(self.reach() / h - 1e-9))
        if ext > 4 * cells:
            raise ValueError(f"light can travel {self.reach():.3g} world units sideways, more than 4 patch "
                             "widths: lower the waves' slope or the depth, or raise the sun")
        return x0 - ext * h, z0 - ext * h, (cells + 2 * ext) * h, cells + 2 * ext

    def mesh_region(self, grid: int, width: int, height: int):
        """The mesh's source region: :meth:`source_region` widened by one pixel (a splat reaches
        one pixel past its centroid) and shifted by an irrational fraction of a cell, so grid
        vertices do not sit on pixel centres: a point-sampled vertex picks one of its triangles
        by angle, not area, which biases the flux."""
        sx, sz, side, cells = self.source_region(grid)
        h = side / cells
        pad = int(math.ceil(self.patch[2] / min(width, height) / h))
        return (sx - (pad + MESH_OFFSET[0]) * h, sz - (pad + MESH_OFFSET[1]) * h, side + (2 * pad + 1) * h,
                cells + 2 * pad + 1)


MESH_OFFSET = (0.3819660112501051, 0.6180339887498949)
"""Shift of the mesh's source lattice, in cells (the golden ratio's fractional parts)."""


# ----------------------------------------------------------------------------- the material

class Water(Glass):
    """A body of water under a wavy surface: it refracts as glass of index ``ior``, absorbs by
    ``sigma``, and throws caustics on what lies ``inside`` it (a pool floor), lit by the scene's
    first light (slides "Caustics" and "Water Caustics"; the option ``caustics`` picks the method).

    The surface is analytic (``surface``, around the top of the water object's bounds); the water
    object's mesh is what the camera sees of it.

    Parameters
    ----------
    surface : WaterSurface
    ior : float, default 1.333, >= 1
        Index of the water (air above is 1).
    sigma : float or (3,) float, default :data:`WATER_SIGMA`, 1/world units, >= 0
        Absorption per RGB channel (0: clear).
    time : float, default 0.0, seconds
        When the waves are seen.
    sun_radius, halo_radius : float, default 0.265 and 2.65, degrees, 0 < sun < halo < 45
        The sun's angular radius (its disc bounds how far light can concentrate: the cusp clamp
        at the etendue limit) and GSC's halo (the artistic constant of the cheapest rung).
    max_ratio : float, optional, > 0
        Cusp clamp of the area ratio A0/A1; default :func:`etendue_limit` of ``ior`` and the sun.
    name : str, default "water"
    """

    def __init__(self, surface, ior=N_WATER, sigma=WATER_SIGMA, time=0.0, sun_radius=SUN_RADIUS_DEG,
                 halo_radius=HALO_RADIUS_DEG, max_ratio=None, name="water"):
        if not isinstance(surface, WaterSurface):
            raise TypeError(f"Water surface must be a glfx.caustics.WaterSurface; got {type(surface).__name__}")
        ior = _positive_number("ior", ior, "the water's refractive index; air is 1", who="Water")
        if ior < 1.0:
            raise ValueError(f"Water ior must be >= 1 (water is denser than the air above it); got {ior!r}")
        super().__init__(ior=ior, name=name)
        self.surface = surface
        self.water_sigma = _sigma3(sigma, "Water")
        if isinstance(time, bool) or not isinstance(time, numbers.Real) or not math.isfinite(time):
            raise ValueError(f"Water time must be a finite number of seconds; got {time!r}")
        self.time = float(time)
        self.sun_radius = _positive_number("sun_radius", sun_radius, "degrees", who="Water")
        self.halo_radius = _positive_number("halo_radius", halo_radius, "degrees", who="Water")
        if not self.sun_radius < self.halo_radius < 45.0:
            raise ValueError(f"Water needs 0 < sun_radius < halo_radius < 45 degrees; got {sun_radius!r}, "
                             f"{halo_radius!r}")
        self.max_ratio = etendue_limit(ior, self.sun_radius) if max_ratio is None else \
            _positive_number("max_ratio", max_ratio, "the cusp clamp of A0/A1", who="Water")

    @property
    def absorbs(self) -> bool:
        return bool(np.any(self.water_sigma > 0))

    def sigma(self) -> np.ndarray:
        return self.water_sigma.copy()

    def __repr__(self):
        return f"Water({self.surface!r}, ior={self.ior}, sigma={tuple(self.water_sigma)})"


def pool_objects(surface, depth, size=1.0, center=(0.0, 0.0), water=None, floor=None, thickness=0.02):
    """The two objects of a pool: the water (a box from below the floor up to y = 0, over the
    patch) and the floor ``inside`` it (a slab whose top is the patch at y = -depth).

    Parameters
    ----------
    surface : WaterSurface
    depth : float, world units, > the surface's largest height
    size : float, default 1.0
        Side of the square floor patch, world units.
    center : (2,) float, default (0, 0)
        (x, z) of the patch centre.
    water : Water, optional
        Default ``Water(surface)``.
    floor : Material, optional
        Default a tiled-turquoise ``Diffuse``.
    thickness : float, default 0.02
        The floor slab's thickness, world units.

    Returns
    -------
    list of glfx.Object
        ``[water, floor]``.
    """
    from .materials import Diffuse
    from .meshes import box
    from .scene import Object
    cx, cz = (float(c) for c in center)
    lo_y = -depth - 2.0 * thickness
    wt, ft = np.eye(4), np.eye(4)
    wt[:3, 3] = (cx, lo_y / 2.0, cz)
    ft[:3, 3] = (cx, -depth - thickness / 2.0, cz)
    meshes = []
    for extents in ((size, -lo_y, size), (size, thickness, size)):
        m = box(extents)
        m.metadata["glfx_mesh"] = {"name": "box", "size": [float(x) for x in extents]}   # a scene file names it
        meshes.append(m)
    w = Object(meshes[0], water or Water(surface), wt, name="water")
    f = Object(meshes[1], floor or Diffuse((0.55, 0.78, 0.82)), ft, name="pool floor", inside=w)
    return [w, f]


# ----------------------------------------------------------------------------- the facade

class WaterCaustics:
    """Caustic irradiance on a pool floor under a wavy water surface: a facade over the planner.

    It builds the pool scene (:meth:`scene`: the water and the floor inside it, lit by ``light``)
    and runs its caustics pass through :meth:`glfx.renderer.Renderer.run`, reading the floor's
    caustic map; ``method``, ``grid``, ``area``, ``photons`` and ``seed`` become the render
    options ``caustics``, ``caustics_grid``, ``caustics_area``, ``caustics_photons`` and
    ``caustics_seed``. The same map lights the floor when the scene is rendered from a camera
    (``glfx.render(wc.scene(), ...)``), and ``glfx plan pool`` explains its passes.

    Parameters
    ----------
    surface : WaterSurface
        The water, around y = 0.
    depth : float, world units, > the surface's largest height
        The floor is the plane y = -depth.
    light : glfx.Light, default sun at the zenith, colour (1, 1, 1)
        Directional light; it must shine downward, at most 85 degrees from the zenith.
        ``color`` is E0, the irradiance on a surface facing it.
    grid : int, default 128, [2, 2048]
        Grid cells per patch side: the wave mesh (mesh) or the floor mesh (gsc).
    ior : float, default 1.333, >= 1
        Index of the water (air above is 1).
    sigma : float or (3,) float, default :data:`WATER_SIGMA`, 1/world units, >= 0
        Absorption coefficient of the water per RGB channel (0: clear).
    method : {"gsc", "mesh", "photons"}, default "mesh"
    size : float, default 1.0, world units, > 0
        Side of the square floor patch.
    center : (2,) float, default (0, 0), world units
        (x, z) of the patch centre.
    area : {"geometry", "derivatives"}, default "geometry"
        How the mesh method finds A0/A1. ``"derivatives"``: ``|det|`` of the screen-space
        derivatives of the source position, per fragment (the WebGL-demo form); a triangle is
        point-sampled, so a cusp sliver that happens to cover a pixel centre deposits far more
        than its flux (smooth away from cusps, noisy at them). ``"geometry"``: the triangle's
        area ratio in a geometry shader, and a landing triangle smaller than a pixel is
        splatted like a photon, its flux shared between the 4 nearest pixels with bilinear
        weights (energy exact; some photon-like grain when the grid is finer than the image).
    photons : int or None, default None, [2, 8192]
        Photons per patch side for method "photons" (M, so M^2 rays); None: 8 per pixel side.
    max_ratio : float or None, default None (:func:`etendue_limit`), > 0
        Cusp clamp of A0/A1 for the mesh method.
    sun_radius, halo_radius : float, default 0.265 and 2.65, degrees, 0 < sun < halo < 45
        GSC's sun disc and halo (the sun texture).
    seed : int, default 0
        Photon jitter.
    ctx : moderngl.Context, optional
        Defaults to glfx's context.
    """

    def __init__(self, surface, depth, light=None, grid=128, ior=N_WATER, sigma=WATER_SIGMA, method="mesh",
                 size=1.0, center=(0.0, 0.0), area="geometry", photons=None, max_ratio=None,
                 sun_radius=SUN_RADIUS_DEG, halo_radius=HALO_RADIUS_DEG, seed=0, ctx=None):
        from .scene import Light
        if not isinstance(surface, WaterSurface):
            raise TypeError(f"WaterCaustics surface must be a glfx.caustics.WaterSurface; got {type(surface).__name__}")
        self.surface = surface
        self.depth = _positive_number("depth", depth, "the floor is the plane y = -depth")
        if self.depth <= surface.max_height():
            raise ValueError(f"WaterCaustics depth {depth!r} must exceed the surface's largest height "
                             f"{surface.max_height():.4g}: the troughs would reach through the floor")
        self.light = Light() if light is None else light
        if not isinstance(self.light, Light):
            raise TypeError(f"WaterCaustics light must be a glfx.Light; got {type(self.light).__name__}")
        check_light(self.light.direction, "WaterCaustics")
        self.grid = _count("grid", grid, 2, 2048, "cells per patch side")
        self.ior = _positive_number("ior", ior, "the water's refractive index; air is 1")
        if self.ior < 1.0:
            raise ValueError(f"WaterCaustics ior must be >= 1 (water is denser than the air above it); got {ior!r}")
        self.sigma = _sigma3(sigma, "WaterCaustics")
        if method not in METHODS:
            raise ValueError(f"WaterCaustics method must be one of {', '.join(METHODS)}; got {method!r}")
        if area not in AREAS:
            raise ValueError(f"WaterCaustics area must be one of {', '.join(AREAS)}; got {area!r}")
        self.method, self.area = method, area
        self.size = _positive_number("size", size, "side of the floor patch")
        c = _f64(center)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise ValueError(f"WaterCaustics center must be 2 finite numbers (x, z); got {center!r}")
        self.center = c
        self.photons = None if photons is None else _count("photons", photons, 2, 8192, "photons per patch side")
        self.max_ratio = etendue_limit(self.ior) if max_ratio is None else \
            _positive_number("max_ratio", max_ratio, "the cusp clamp of A0/A1")
        self.sun_radius = _positive_number("sun_radius", sun_radius, "degrees")
        self.halo_radius = _positive_number("halo_radius", halo_radius, "degrees")
        if not self.sun_radius < self.halo_radius < 45.0:
            raise ValueError(f"WaterCaustics needs 0 < sun_radius < halo_radius < 45 degrees; got "
                             f"{sun_radius!r}, {halo_radius!r}")
        self.seed = int(seed)
        self.ctx = ctx

    # ---- geometry
    @property
    def periodic(self) -> bool:
        """Whether the surface tiles the patch (then the energy balance is exact)."""
        return self.surface.is_periodic(self.size)

    @property
    def patch(self):
        """``(x_min, z_min, side)`` of the floor patch."""
        half = self.size / 2
        return float(self.center[0] - half), float(self.center[1] - half), self.size

    def pool(self, time=0.0) -> Pool:
        """The caustics problem this facade describes, at ``time``."""
        return Pool(self.surface, self.depth, self.patch, self.light.direction, self.light.color, self.ior,
                    tuple(self.sigma), float(time), self.sun_radius, self.halo_radius, self.max_ratio)

    def reach(self) -> float:
        """Bound on the horizontal distance light travels from the surface to the floor (:meth:`Pool.reach`)."""
        return self.pool().reach()

    def source_region(self, cells: int):
        """The surface region whose light can land on the patch (:meth:`Pool.source_region`)."""
        return self.pool().source_region(cells)

    # ---- the scene and its plan
    def scene(self, time=0.0, camera=None):
        """The pool as a :class:`glfx.Scene`: the water (:class:`Water`) and the floor inside it,
        lit by this facade's light, seen by ``camera`` (default: from above the patch)."""
        from .scene import Camera, Environment, Scene
        water = Water(self.surface, self.ior, self.sigma, time, self.sun_radius, self.halo_radius, self.max_ratio)
        cx, cz = self.center
        cam = camera or Camera(eye=(cx, 0.9 * self.size, cz + 1.1 * self.size), target=(cx, -self.depth, cz),
                               fov_y=45.0)
        return Scene(camera=cam, environment=Environment.procedural("sky"), lights=[self.light],
                     objects=pool_objects(self.surface, self.depth, self.size, self.center, water))

    def options(self, area=None, map_size=0) -> dict:
        """The render options this facade stands for (``map_size=0``: the map is the frame)."""
        opts = {"caustics": self.method, "caustics_grid": self.grid, "caustics_area": area or self.area,
                "caustics_seed": self.seed, "caustics_map_size": map_size}
        if self.photons is not None:
            opts["caustics_photons"] = self.photons
        return opts

    def plan(self):
        """The caustics passes :meth:`render` runs (the floor's, from the pool scene's plan)."""
        from .planner import plan as make_plan
        return [p for p in make_plan(self.scene(), **self.options()).passes if p.name.startswith("caustics")]

    def _map(self, width, height, time, area=None):
        """The floor's caustic map (H, W, 4) float32 through the one road: RGB irradiance, and in
        alpha the sheets that cover each pixel centre (mesh method, point-sampled)."""
        from .planner import plan as make_plan
        from .renderer import default_renderer
        width = _count("width", width, 1, 4096, "pixels")
        height = _count("height", height, 1, 4096, "pixels")
        if isinstance(time, bool) or not isinstance(time, numbers.Real) or not math.isfinite(time):
            raise ValueError(f"WaterCaustics time must be a finite number of seconds; got {time!r}")
        plan = make_plan(self.scene(float(time)), **self.options(area))
        return default_renderer(self.ctx).run(plan, width, height, read=FLOOR_MAP)[FLOOR_MAP]

    def render(self, width, height, time=0.0, box=1):
        """Caustic irradiance on the floor patch seen from straight above.

        Parameters
        ----------
        width, height : int, pixels, [1, 4096]
        time : float, default 0.0, seconds
        box : int, default 1, odd
            Box filter applied to the result (1: none); the comparisons use the same box for
            every method.

        Returns
        -------
        ndarray (H, W, 3) float32, linear irradiance (units of ``light.color``), row 0 at z_min.
        """
        if box != 1:
            box_filter(np.zeros((1, 1)), box)        # a bad box size fails before the render
        img = self._map(width, height, time)[..., :3]
        if box != 1:
            img = box_filter(img, box, self.periodic)
        bad = ~np.isfinite(img)
        if bad.any():
            from .renderer import RenderError
            raise RenderError(f"caustics ({self.method}) produced {int(bad.any(-1).sum())} NaN or inf pixels")
        return np.ascontiguousarray(img, dtype=np.float32)

    def sheet_count(self, width, height, time=0.0):
        """How many refracted sheets of the wave mesh cover each floor pixel's centre (mesh
        method only, always point-sampled): 1 where the light is not folded, 3, 5, ... inside
        a caustic's fold.

        Returns
        -------
        ndarray (H, W) float32.
        """
        if self.method != "mesh":
            raise ValueError(f"sheet_count needs method='mesh'; this WaterCaustics uses {self.method!r}")
        return self._map(width, height, time, "derivatives")[..., 3].copy()

    def transmitted_flux(self, time=0.0, samples=512):
        """Power entering the water over the patch, ``E0 A mean((1 - F)(-l . N~))``, by float64
        quadrature on a ``samples`` x ``samples`` grid (spectrally accurate when periodic).

        With sigma = 0 and a periodic surface this is exactly what reaches the floor.

        Returns
        -------
        ndarray (3,) float64.
        """
        n = _count("samples", samples, 2, 8192, "quadrature points per side")
        x0, z0, L = self.patch
        u = (np.arange(n) + 0.5) / n * L
        x, z = np.meshgrid(x0 + u, z0 + u)
        _, gx, gz = wave_state(x, z, time, self.surface.waves, height=False)
        w = caustic_weight(np.asarray(self.light.direction), water_normal_from_gradient(gx, gz), self.ior, 0.0, 0.0)
        return w.mean(axis=(0, 1)) * np.asarray(self.light.color) * L * L

    def floor_image(self, width, height, camera=None, time=0.0, albedo=None, ambient=0.15, map_size=128, box=1):
        """The floor as a camera under water sees it: a tiled (or given) albedo lit by the
        caustics and an ambient term, attenuated by the water between floor and camera.

        ``L = albedo / pi (E + ambient E0) exp(-sigma d)`` (2 x 2 samples per pixel), with E
        the caustic map (:meth:`render` at ``map_size``, sampled bilinearly, wrapped when
        periodic) and d the distance along the view ray. The view ray is not refracted (the camera is under water);
        rays that miss the floor patch see the water's ambient colour.

        Parameters
        ----------
        width, height : int, pixels, [1, 4096]
        camera : glfx.Camera, optional
            Must be under the water and above the floor; default a diver's view of the patch.
        time : float, default 0.0, seconds
        albedo : (h, w, 3) float array in [0, 1], optional
            Linear floor albedo over the patch (row 0 at z_min); default pool tiles.
        ambient : float, default 0.15, >= 0
            Sky light reaching the floor, as a fraction of E0.
        map_size : int, default 128, [2, 2048]
            Pixels per side of the caustic map.
        box : int, default 1, odd
            Box filter of the caustic map.

        Returns
        -------
        ndarray (H, W, 3) float32, linear radiance, row 0 at the top.
        """
        from .scene import Camera
        x0, z0, L = self.patch
        cam = camera or Camera(eye=(self.center[0], -self.depth + 0.45 * L, self.center[1] + 0.8 * L),
                               target=(self.center[0], -self.depth, self.center[1] - 0.1 * L), fov_y=55.0)
        if not isinstance(cam, Camera):
            raise TypeError(f"floor_image camera must be a glfx.Camera; got {type(cam).__name__}")
        if not -self.depth < cam.eye[1] < -self.surface.max_height():
            raise ValueError(f"floor_image camera eye y = {cam.eye[1]:.4g} must be under the water (below "
                             f"{-self.surface.max_height():.4g}) and above the floor ({-self.depth:.4g})")
        if not (isinstance(ambient, numbers.Real) and math.isfinite(ambient) and ambient >= 0):
            raise ValueError(f"floor_image ambient must be a finite number >= 0; got {ambient!r}")
        E = _f64(self.render(_count("map_size", map_size, 2, 2048, "pixels"), map_size, time, box))
        w, h = _count("width", width, 1, 4096, "pixels"), _count("height", height, 1, 4096, "pixels")
        d = cam.rays(2 * w, 2 * h)      # 2 x 2 samples per pixel against the tiles' aliasing
        eye = np.asarray(cam.eye)
        t = np.where(d[..., 1] < 0, (-self.depth - eye[1]) / np.minimum(d[..., 1], -1e-12), np.inf)
        p = eye + np.where(np.isfinite(t), t, 0.0)[..., None] * d
        u, v = (p[..., 0] - x0) / L, (p[..., 2] - z0) / L
        hit = np.isfinite(t) & (self.periodic | ((u >= 0) & (u < 1) & (v >= 0) & (v < 1)))
        light = patch_bilinear(E, u, v) + ambient * np.asarray(self.light.color)
        base = patch_bilinear(_albedo(albedo), u, v) if albedo is not None else pool_tiles(u, v)
        radiance = base / np.pi * light * np.exp(-np.minimum(self.sigma * np.where(hit, t, 0.0)[..., None], 80.0))
        water = ambient * np.asarray(self.light.color) * np.array([0.05, 0.16, 0.2]) / np.pi
        img = np.where(hit[..., None], radiance, water)
        return img.reshape(h, 2, w, 2, 3).mean(axis=(1, 3)).astype(np.float32)


FLOOR_MAP = "caustics[1]"
"""The resource the facade reads: the caustic map of its scene's floor (object 1)."""


def patch_bilinear(img, u, v):
    """Bilinear, wrapped sample of an (h, w, 3) image at patch coordinates (u, v) in [0, 1)."""
    h, w = img.shape[:2]
    x, y = u * w - 0.5, v * h - 0.5
    i0, j0 = np.floor(y).astype(np.int64), np.floor(x).astype(np.int64)
    fy, fx = (y - i0)[..., None], (x - j0)[..., None]
    i0, j0, i1, j1 = i0 % h, j0 % w, (i0 + 1) % h, (j0 + 1) % w
    top = img[i0, j0] * (1 - fx) + img[i0, j1] * fx
    bottom = img[i1, j0] * (1 - fx) + img[i1, j1] * fx
    return top * (1 - fy) + bottom * fy


def _albedo(a):
    a = _f64(a)
    if a.ndim != 3 or a.shape[2] != 3 or min(a.shape[:2]) < 1:
        raise ValueError(f"floor_image albedo must be an (h, w, 3) linear RGB image; got shape {a.shape}")
    if not np.all(np.isfinite(a)) or a.min() < 0 or a.max() > 1:
        raise ValueError("floor_image albedo must be finite and within [0, 1] (a reflectance)")
    return a


def pool_tiles(u, v, tiles=8):
    """Linear albedo of pool tiles over patch coordinates (u, v): ``tiles`` per side, light
    turquoise with dark grout lines 6% of a tile wide.

    Returns
    -------
    ndarray (..., 3), float64 in [0, 1].
    """
    fu, fv = np.mod(_f64(u) * tiles, 1.0), np.mod(_f64(v) * tiles, 1.0)
    grout = (np.minimum(fu, 1 - fu) < 0.03) | (np.minimum(fv, 1 - fv) < 0.03)
    return np.where(grout[..., None], np.array([0.22, 0.25, 0.25]), np.array([0.55, 0.78, 0.82]))
