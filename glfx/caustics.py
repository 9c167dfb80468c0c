"""Water caustics on a pool floor (slides "Caustics" and "Water Caustics"; PHYSICS.md section 7).

Sunlight refracted by a wavy water surface concentrates into bright lines on the floor. Three
ways of computing the caustic irradiance E(x, z) on a square floor patch, seen from straight
above (orthographic), are offered by :class:`WaterCaustics`:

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

Each GLSL function under ``shaders/caustics/`` has a float64 twin here of the same name and
argument order, tested through :mod:`glfx.twin_specs.caustics`. The wave parameters are compile-time
constants of the programs (:meth:`WaterSurface.defines`); time is a uniform.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from . import optics
from .numerics import dot as _dot, f64 as _f64

__all__ = ["WaterSurface", "WaterCaustics", "water_height", "water_gradient", "water_normal",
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


def _surface(x, z, t, w, height=True):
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
    _, gx, gz = _surface(x, z, t, _waves(waves), height=False)
    return np.stack([gx, gz], axis=-1)


def _normal(gx, gz):
    inv = 1.0 / np.sqrt(1.0 + gx * gx + gz * gz)
    return np.stack([-gx * inv, inv, -gz * inv], axis=-1)


def water_normal(x, z, t, waves=None):
    """Upward unit normal ``normalize(-dh/dx, 1, -dh/dz)``; see :func:`water_height`.

    Returns
    -------
    ndarray (..., 3), float64, unit, y > 0.
    """
    _, gx, gz = _surface(x, z, t, _waves(waves), height=False)
    return _normal(gx, gz)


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

def _positive_number(name, v, why):
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) or v <= 0:
        raise ValueError(f"WaterCaustics {name} must be a finite number > 0 ({why}); got {v!r}")
    return float(v)


def _count(name, v, low, high, why):
    if isinstance(v, bool) or not isinstance(v, numbers.Integral) or not low <= v <= high:
        raise ValueError(f"WaterCaustics {name} must be an integer in [{low}, {high}] ({why}); got {v!r}")
    return int(v)


class WaterCaustics:
    """Caustic irradiance on a pool floor under a wavy water surface.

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
        if self.light.direction[1] >= -math.cos(math.radians(85.0)):
            raise ValueError(f"WaterCaustics light direction {self.light.direction} must travel downward, at most "
                             "85 degrees from the zenith (y < -0.087): grazing light crosses many patches")
        self.grid = _count("grid", grid, 2, 2048, "cells per patch side")
        self.ior = _positive_number("ior", ior, "the water's refractive index; air is 1")
        if self.ior < 1.0:
            raise ValueError(f"WaterCaustics ior must be >= 1 (water is denser than the air above it); got {ior!r}")
        s = np.broadcast_to(_f64(sigma), (3,)).copy() if np.ndim(sigma) in (0, 1) and np.size(sigma) in (1, 3) \
            else None
        if s is None or not np.all(np.isfinite(s)) or np.any(s < 0):
            raise ValueError(f"WaterCaustics sigma must be a number or 3 numbers >= 0 (absorption per world unit); "
                             f"got {sigma!r}")
        self.sigma = s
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

    def reach(self) -> float:
        """Bound on the horizontal distance light travels from the surface to the floor.

        The refracted ray lies on the arc between the light and -N, so its angle from the
        vertical is at most ``min(max(tau, theta_l), theta_l + g(theta_l + tau))`` with tau the
        largest normal tilt and ``g(theta) = theta - asin(sin(theta) / n)`` the bending.
        """
        down = math.acos(min(1.0, -self.light.direction[1]))
        tau = math.atan(self.surface.max_slope())
        t = min(down + tau, math.pi / 2)
        bend = t - math.asin(math.sin(t) / self.ior)
        angle = min(max(tau, down), down + bend)
        return (self.depth + self.surface.max_height()) * math.tan(angle)

    def source_region(self, cells: int):
        """``(x_min, z_min, side, cells)``: the surface region whose light can land on the patch,
        on a lattice of ``cells`` per patch side (extended by whole cells)."""
        h = self.size / cells
        ext = int(math.ceil(self.reach() / h - 1e-9))
        if ext > 4 * cells:
            raise ValueError(f"light can travel {self.reach():.3g} world units sideways, more than 4 patch "
                             "widths: lower the waves' slope or the depth, or raise the sun")
        x0, z0, _ = self.patch
        return x0 - ext * h, z0 - ext * h, (cells + 2 * ext) * h, cells + 2 * ext

    def _mesh_region(self, width, height):
        """The mesh's source region: :meth:`source_region` widened by one pixel (a splat reaches
        one pixel past its centroid) and shifted by an irrational fraction of a cell, so grid
        vertices do not sit on pixel centres: a point-sampled vertex picks one of its triangles
        by angle, not area, which biases the flux."""
        sx, sz, side, cells = self.source_region(self.grid)
        h = side / cells
        pad = int(math.ceil(self.size / min(width, height) / h))
        return (sx - (pad + MESH_OFFSET[0]) * h, sz - (pad + MESH_OFFSET[1]) * h, side + (2 * pad + 1) * h,
                cells + 2 * pad + 1)

    # ---- what runs
    def plan(self):
        """The passes :meth:`render` runs, as :class:`glfx.planner.Pass` records."""
        from .planner import Pass
        n = self.grid
        defines = {"WATER_WAVE_COUNT": len(self.surface)}
        if self.method == "gsc":
            return [Pass("gsc_sun", "texture", f"bake the sun texture: disc {self.sun_radius} deg, halo "
                         f"{self.halo_radius} deg ({SUN_TEXELS} texels of gsc_sun)", writes=("sun",)),
                    Pass("gsc_floor", "caustics", f"floor grid {n}x{n}: vertical ray up to the wave, refract in "
                         "reverse (eta = n), angle to the vertical -> sun texture; no focusing, not energy "
                         "conserving", defines=defines, reads=("sun",), writes=("caustic_map",),
                         params={"program": ("programs/caustics_gsc.vert", "programs/caustics_gsc.frag")})]
        if self.method == "mesh":
            cells = self.source_region(n)[3]
            how = ("fragment shader: A0/A1 = |det[dFdx(x0), dFdy(x0)]| / pixel area" if self.area == "derivatives"
                   else "geometry shader: A0/A1 = source / landing triangle area, a landing triangle "
                   "under a pixel splatted bilinearly over 2 x 2 pixels, worth exactly its flux")
            geom = ("programs/caustics_mesh.geom",) if self.area == "geometry" else ()
            return [Pass("caustic_mesh", "caustics",
                         f"wave grid of {cells}x{cells} cells and a pixel's margin ({n} per patch side, widened by "
                         f"the light's reach {self.reach():.3g}): refract the light at each vertex, hit "
                         f"the floor, additive ONE+ONE into RGBA32F; {how}, clamped at {self.max_ratio:.3g}",
                         defines={**defines, f"CAUSTIC_AREA_{self.area.upper()}": True}, writes=("caustic_map",),
                         params={"program": ("programs/caustics_mesh.vert", "programs/caustics_mesh.frag") + geom})]
        return [Pass("photon_trace", "numpy", "float64: M^2 jittered photons through the analytic surface, "
                     "refracted, attenuated and landed on the floor", writes=("photons",)),
                Pass("photon_histogram", "numpy", "bin the photons on the floor, normalised by ray density "
                     "(E = sum of photon flux / bin area)", reads=("photons",), writes=("caustic_map",))]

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
        width = _count("width", width, 1, 4096, "pixels")
        height = _count("height", height, 1, 4096, "pixels")
        if isinstance(time, bool) or not isinstance(time, numbers.Real) or not math.isfinite(time):
            raise ValueError(f"WaterCaustics time must be a finite number of seconds; got {time!r}")
        if self.method == "photons":
            img = self._photons(width, height, float(time))
        else:
            img = self._raster(width, height, float(time))[..., :3]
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
        return self._raster(_count("width", width, 1, 4096, "pixels"),
                            _count("height", height, 1, 4096, "pixels"), float(time), "derivatives")[..., 3].copy()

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
        _, gx, gz = _surface(x, z, time, self.surface.waves, height=False)
        w = caustic_weight(np.asarray(self.light.direction), _normal(gx, gz), self.ior, 0.0, 0.0)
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
        light = _bilinear(E, u, v) + ambient * np.asarray(self.light.color)
        base = _bilinear(_albedo(albedo), u, v) if albedo is not None else pool_tiles(u, v)
        radiance = base / np.pi * light * np.exp(-np.minimum(self.sigma * np.where(hit, t, 0.0)[..., None], 80.0))
        water = ambient * np.asarray(self.light.color) * np.array([0.05, 0.16, 0.2]) / np.pi
        img = np.where(hit[..., None], radiance, water)
        return img.reshape(h, 2, w, 2, 3).mean(axis=(1, 3)).astype(np.float32)

    # ---- photons (the float64 reference)
    def _photons(self, width, height, time):
        M = self.photons or 8 * max(width, height)
        sx, sz, side, cells = self.source_region(M)
        h = side / cells
        x_min, z_min, L = self.patch
        ld = np.asarray(self.light.direction)
        acc = np.zeros((3, height * width))
        rng = np.random.default_rng(self.seed)
        rows = max(1, (1 << 18) // cells)
        for i0 in range(0, cells, rows):
            i = np.arange(i0, min(cells, i0 + rows))[:, None]
            j = np.arange(cells)[None, :]
            x = (sx + (j + rng.random((len(i), cells))) * h).ravel()
            z = (sz + (i + rng.random((len(i), cells))) * h).ravel()
            y, gx, gz = _surface(x, z, time, self.surface.waves)
            N = _normal(gx, gz)
            S = np.stack([x, y, z], axis=-1)
            X = refract_to_floor(S, N, ld, 1.0 / self.ior, -self.depth)
            w = caustic_weight(ld, N, self.ior, self.sigma, np.linalg.norm(X - S, axis=-1))
            col = np.floor((X[:, 0] - x_min) / L * width).astype(np.int64)
            row = np.floor((X[:, 2] - z_min) / L * height).astype(np.int64)
            keep = (col >= 0) & (col < width) & (row >= 0) & (row < height)
            idx = row[keep] * width + col[keep]
            for c in range(3):
                acc[c] += np.bincount(idx, weights=w[keep, c], minlength=height * width)
        scale = np.asarray(self.light.color)[:, None] * (h * h) / (L * L / (width * height))
        return (acc * scale).T.reshape(height, width, 3)

    # ---- GL
    def _raster(self, width, height, time, area=None):
        from . import context
        from .renderer import set_uniform
        ctx = context.get(self.ctx)
        with context.use(ctx):
            cache = _gpu_cache(ctx)
            tgt = cache.get(("target", width, height), lambda: _target(ctx, width, height))
            prog, uniforms, region = self._program(ctx, width, height, time, area or self.area)
            vao = cache.get(("grid", region[3]), lambda: _Grid(ctx, region[3])).vao(prog)
            tgt[1].use()
            ctx.viewport = (0, 0, width, height)
            tgt[1].clear(0.0, 0.0, 0.0, 0.0)
            ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE)   # folded triangles face away: keep them
            if self.method == "mesh":
                ctx.enable(ctx.BLEND)
                ctx.blend_func = ctx.ONE, ctx.ONE
            else:
                ctx.disable(ctx.BLEND)
                cache.get(("sun", self.sun_radius, self.halo_radius), lambda: _sun_texture(ctx, self)).use(0)
            for k, v in uniforms.items():
                if k in prog:
                    set_uniform(prog, k, v)
            vao.render()
            ctx.disable(ctx.BLEND)
            ctx.blend_func = ctx.DEFAULT_BLENDING
            data = np.frombuffer(tgt[0].read(), np.float32).reshape(height, width, 4)
        return np.ascontiguousarray(data[::-1])

    def _program(self, ctx, width, height, time, area):
        from . import shaderlib
        x0, z0, L = self.patch
        common = {"u_time": time, "u_n_water": self.ior, "u_light_color": np.asarray(self.light.color)}
        defines = self.surface.defines()
        if self.method == "gsc":
            prog = shaderlib.program(ctx, "programs/caustics_gsc.vert", "programs/caustics_gsc.frag", defines=defines)
            region = (x0, z0, L, self.grid)
            return prog, {**common, "u_source": (x0, z0, L, L), "u_sun": 0,
                          "u_sun_max_angle": _sun_max_angle(self), "u_sun_texels": float(SUN_TEXELS)}, region
        defines[f"CAUSTIC_AREA_{area.upper()}"] = True
        geom = "programs/caustics_mesh.geom" if area == "geometry" else None
        prog = shaderlib.program(ctx, "programs/caustics_mesh.vert", "programs/caustics_mesh.frag", geom, defines)
        region = self._mesh_region(width, height)
        return prog, {**common, "u_source": (region[0], region[1], region[2], region[2]), "u_patch": (x0, z0, L),
                      "u_light_dir": np.asarray(self.light.direction), "u_floor_y": -self.depth,
                      "u_sigma": self.sigma, "u_pixel_area": L * L / (width * height),
                      "u_pixel_ndc": (2.0 / width, 2.0 / height), "u_max_ratio": self.max_ratio}, region


MESH_OFFSET = (0.3819660112501051, 0.6180339887498949)
"""Shift of the mesh's source lattice, in cells (the golden ratio's fractional parts)."""


def _bilinear(img, u, v):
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


SUN_TEXELS = 256
"""Texels of GSC's sun texture, covering angles 0 to 1.25 x the halo radius."""


def _sun_max_angle(c):
    return 1.25 * math.radians(c.halo_radius)


def _sun_texture(ctx, c):
    a = np.linspace(0.0, _sun_max_angle(c), SUN_TEXELS)
    texels = gsc_sun(a, math.radians(c.sun_radius), math.radians(c.halo_radius)).astype(np.float32)
    tex = ctx.texture((SUN_TEXELS, 1), 1, texels.tobytes(), dtype="f4")
    tex.filter = (ctx.LINEAR, ctx.LINEAR)
    tex.repeat_x = tex.repeat_y = False
    return tex


class _Grid:
    """A (cells + 1)^2 vertex grid over [0, 1]^2 (attribute ``in_uv``), two triangles per cell,
    with one vertex array per program that draws it."""

    def __init__(self, ctx, cells):
        u = np.arange(cells + 1, dtype=np.float64) / cells
        uu, vv = np.meshgrid(u, u)
        n = cells + 1
        k = np.arange(cells * n).reshape(cells, n)[:, :cells].ravel()
        tris = np.stack([k, k + 1, k + n, k + 1, k + n + 1, k + n], axis=1).astype(np.int32)
        self.ctx = ctx
        self.vbo = ctx.buffer(np.stack([uu, vv], -1).astype("f4").tobytes())
        self.ibo = ctx.buffer(tris.tobytes())
        self.vaos: dict = {}

    def vao(self, prog):
        if id(prog) not in self.vaos:
            self.vaos[id(prog)] = self.ctx.vertex_array(prog, [(self.vbo, "2f", "in_uv")], index_buffer=self.ibo)
        return self.vaos[id(prog)]

    def release(self):
        for v in self.vaos.values():
            v.release()
        self.vbo.release()
        self.ibo.release()


def _target(ctx, width, height):
    tex = ctx.texture((width, height), 4, dtype="f4")
    tex.filter = (ctx.NEAREST, ctx.NEAREST)
    return tex, ctx.framebuffer([tex])


_caches: dict = {}


def _gpu_cache(ctx):
    from .renderer import GpuCache
    if id(ctx) not in _caches:
        _caches[id(ctx)] = GpuCache(ctx, limit=24)
    return _caches[id(ctx)]
