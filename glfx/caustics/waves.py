"""The caustics slide's float64 twins and its analytic water surface (PHYSICS.md section 7).

Each GLSL function under ``shaders/caustics/`` has a twin here of the same name and argument
order (tested through :mod:`glfx.twin_specs.caustics`); :class:`WaterSurface` is the sum of
sines they evaluate, whose wave parameters are compile-time constants of the programs
(:meth:`WaterSurface.defines`); time is a uniform.
"""
from __future__ import annotations

import math

import numpy as np

from .. import optics
from ..numerics import dot as _dot, f64 as _f64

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


def triangle_pixel_overlap(a, b, c, lo):
    """The triangle (a, b, c) clipped to the unit square [lo, lo + 1]^2: (area, first moment).

    Twin of ``caustics/pixel_coverage.glsl``: Sutherland-Hodgman clipping by the square's four
    sides, then the shoelace area and centroid of the clipped polygon (at most 7 vertices).

    Parameters
    ----------
    a, b, c : array_like (..., 2), float64, pixels
        The triangle's vertices, either winding.
    lo : array_like (..., 2), float64, pixels
        The square's lower corner.

    Returns
    -------
    ndarray (..., 3), float64: the overlap's area (pixels^2, in [0, 1]) and its first moment about
    ``lo`` (area times the centroid's offset from ``lo``; the centroid is ``lo + moment / area``),
    zeros where they do not overlap.
    """
    a, b, c, lo = np.broadcast_arrays(*(_f64(v) for v in (a, b, c, lo)))
    shape = a.shape[:-1]
    a, b, c, lo = (v.reshape(-1, 2) for v in (a, b, c, lo))
    m = a.shape[0]
    P = np.zeros((m, 8, 2))
    P[:, 0], P[:, 1], P[:, 2] = a - lo, b - lo, c - lo
    n = np.full(m, 3)
    rows = np.arange(m)
    sides = (lambda p: p[..., 0], lambda p: 1.0 - p[..., 0], lambda p: p[..., 1], lambda p: 1.0 - p[..., 1])
    for side in sides:
        Q = np.zeros_like(P)
        k = np.zeros(m, int)
        for i in range(7):
            live = i < n
            p = P[:, i]
            q = P[rows, np.where(i + 1 < n, i + 1, 0)]
            dp, dq = side(p), side(q)
            keep = live & (dp >= 0.0)
            Q[rows[keep], k[keep]] = p[keep]
            k = k + keep
            cross = live & ((dp >= 0.0) != (dq >= 0.0))
            with np.errstate(divide="ignore", invalid="ignore"):
                x = p + (q - p) * (dp / (dp - dq))[:, None]
            Q[rows[cross], k[cross]] = x[cross]
            k = k + cross
        P, n = Q, k
    a2 = np.zeros(m)
    cs = np.zeros((m, 2))
    for i in range(7):
        live = i < n
        p = P[:, i]
        q = P[rows, np.where(i + 1 < n, i + 1, 0)]
        kk = np.where(live, p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1], 0.0)
        a2 += kk
        cs += (p + q) * kk[:, None]
    empty = n < 3
    out = np.empty((m, 3))
    out[:, 0] = np.where(empty, 0.0, 0.5 * np.abs(a2))
    out[:, 1:] = np.where(empty[:, None], 0.0, cs * (np.sign(a2) / 6.0)[:, None])
    return out.reshape(shape + (3,))


def barycentric_weights(p, a, b, c):
    """``p``'s barycentric coordinates in the triangle (a, b, c), (..., 3); (1/3, 1/3, 1/3) for a
    degenerate triangle. Twin of ``caustics/pixel_coverage.glsl``."""
    p, a, b, c = (_f64(v) for v in (p, a, b, c))
    u, v, w = b - a, c - a, p - a
    d = _cross2(u, v)
    bad = np.abs(d) <= 1e-20
    d = np.where(bad, 1.0, d)
    s, t = _cross2(w, v) / d, _cross2(u, w) / d
    out = np.stack([1.0 - s - t, s, t], axis=-1)
    return np.where(bad[..., None], 1.0 / 3.0, out)


def gsc_angle(N, eta, s):
    """GSC's lookup angle: the reverse ray from the floor, refracted out of the water at a surface
    of normal N, makes this angle with the direction ``s`` toward the sun (radians).

    The reverse ray goes up along the sun's ray refracted by flat water, reversed (``+Y`` for the
    slide's zenith sun), so flat water sees the sun at angle 0 whatever its direction.

    The reverse ray travels up (I = +Y) through the downward normal -N with eta = n_water /
    n_air > 1, so it can be totally internally reflected (normal tilt > 48.6 degrees for
    water); then :data:`GSC_NO_SUN` (pi/2: it cannot see the sun) is returned. The angle is
    ``atan(|T x s|, T . s)``, accurate near 0 where ``acos(T . s)`` is not; for the slide's zenith
    sun (``s = +Y``) that is ``atan(|T_xz|, T_y)``.

    Parameters
    ----------
    N : array_like (..., 3), float64, unit
        Upward surface normal.
    eta : array_like (...), float64, > 0
        n_water / n_air (1.333).
    s : array_like (..., 3), float64, unit
        Toward the sun: ``-Light.direction``.

    Returns
    -------
    ndarray (...), float64, radians in [0, pi] (pi/2 under total internal reflection).
    """
    N = _f64(N)
    eta = np.broadcast_to(_f64(eta), N.shape[:-1])
    s = np.broadcast_to(_f64(s), N.shape)
    flat = np.broadcast_to(np.array([0.0, 1.0, 0.0]), N.shape)
    up = -optics.refract(-s, flat, 1.0 / eta)          # the sun's in-water ray over flat water, reversed
    T = optics.refract(up, -N, eta)
    total_internal_reflection = np.all(T == 0.0, axis=-1)
    angle = np.arctan2(np.linalg.norm(np.cross(T, s), axis=-1), np.sum(T * s, axis=-1))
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
