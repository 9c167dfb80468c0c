"""Float64 twins of subsurface scattering (slide "Sub-surface Scattering"; PHYSICS.md section 8).

The slide-level formulas (``scattering_albedo``, ``reduced_albedo``, ``wrap_diffuse``,
``jensen_fdr``, ``dipole_rd``, ``dipole_total_reflectance``; chunks ``optics/wrap_diffuse.glsl``
and ``optics/dipole.glsl``, also reachable as ``glfx.optics.<name>``) and the pieces of the
``sss=`` rungs (chunks ``shaders/sss/*.glsl``; the effect is glfx/passes/sss.py). Each function
here that has a GLSL function has the same name and argument order; the cross-language test's
inputs and tolerances are in :mod:`glfx.twin_specs.sss`.

- ``wrap``: :func:`wrap_diffuse` plus Green's :func:`scatter_band`;
  :func:`wrap_diffuse_normalised` is Hill's energy-conserving variant (shown, not a rung);
- ``frostbite``: :func:`frostbite_back_light` times a local translucency;
- ``depth-map``: :func:`light_space` and :func:`depth_map_path`;
- ``dipole``: :func:`dipole_profile` and :func:`dipole_cumulative` from the precomputed
  :func:`dipole_coefficients`.
"""
from __future__ import annotations

import math

import numpy as np

from .numerics import dot as _dot, f64 as _f64, in_range as _in_range, non_negative as _non_negative

__all__ = ["scattering_albedo", "reduced_albedo", "wrap_diffuse", "jensen_fdr", "dipole_rd",
           "dipole_total_reflectance", "wrap_diffuse_normalised", "scatter_band", "frostbite_back_light",
           "light_space", "depth_map_path", "dipole_coefficients", "dipole_profile", "dipole_cumulative",
           "pcg_hash", "pcg_unit", "slab_transmittance", "hg_phase", "hg_sample_cos", "refracted_beam_ratio",
           "slab_table_transmittance"]


def _positive(name, x, why):
    a = _f64(x)
    if not np.all(np.isfinite(a)) or np.any(a <= 0.0):
        raise ValueError(f"{name} must be finite and > 0 ({why}); got {a.ravel()[:3].tolist()}")
    return a


# ----------------------------------------------------------------------------- the slide's formulas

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


# ----------------------------------------------------------------------------- wrap lighting

def wrap_diffuse_normalised(n_dot_l, w):
    """Energy-conserving wrap lighting, ``max(0, (N.L + w) / (1 + w)^2)``.

    Green's wrap ``(N.L + w)/(1 + w)`` integrates to ``pi (1 + w)`` over the sphere of
    directions, Lambert's cosine to ``pi``; dividing once more by ``1 + w`` restores Lambert's
    total (Hill 2011, "Righting Wrap").

    Parameters
    ----------
    n_dot_l : array_like (...), float64, unitless, dot(N, L) in [-1, 1].
    w : array_like (...), float64, unitless, wrap amount in [0, 1] (0 is Lambert).

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    return wrap_diffuse(n_dot_l, w) / (1.0 + _f64(w))


def scatter_band(diffuse, width):
    """Green's scatter band near the terminator, ``smoothstep(0, W, D) (1 - smoothstep(W, 2W, D))``.

    The chapter writes the second factor ``smoothstep(2W, W, D)``; GLSL leaves ``smoothstep``
    undefined for edge0 >= edge1, and ``1 - smoothstep(W, 2W, D)`` is the same curve written
    within the specification. The band rises from 0 at D = 0 to 1 at D = W and falls back to 0
    at D = 2W, where D is the wrapped diffuse term.

    Parameters
    ----------
    diffuse : array_like (...), float64, unitless, the wrapped diffuse term D in [0, 1].
    width : array_like (...), float64, unitless, band half-width W > 0.

    Returns
    -------
    ndarray (...) float64 in [0, 1].
    """
    d = _f64(diffuse)
    w = _positive("width", width, "the scatter band's half-width in units of the diffuse term")
    return _smoothstep(0.0, w, d) * (1.0 - _smoothstep(w, 2.0 * w, d))


def _smoothstep(e0, e1, x):
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


# ----------------------------------------------------------------------------- Frostbite

def frostbite_back_light(V, L, N, distortion, power, scale):
    """Barre-Brisebois & Bouchard's back light, ``saturate(V . -(L + N delta))^p * scale``.

    ``L + N delta`` is the light vector bent toward the surface normal by the distortion delta
    and, as in the original, not renormalised (which also keeps ``L = -N delta`` finite).

    Parameters
    ----------
    V : array_like (..., 3), float64, unit vector from the surface toward the eye.
    L : array_like (..., 3), float64, unit vector from the surface toward the light.
    N : array_like (..., 3), float64, unit outward normal.
    distortion : array_like (...), float64, unitless, delta >= 0.
    power : array_like (...), float64, unitless, p > 0.
    scale : array_like (...), float64, unitless, >= 0.

    Returns
    -------
    ndarray (...) float64 in [0, scale].
    """
    V, L, N = (_f64(x) for x in (V, L, N))
    p = _positive("power", power, "the exponent of the back-light lobe")
    x = np.clip(-_dot(V, L + N * _f64(distortion)[..., None]), 0.0, 1.0)
    return x ** p * _f64(scale)


# ----------------------------------------------------------------------------- Green's depth map

def light_space(P, origin, right, up, direction, extent):
    """Orthographic light space of a directional light: ``(u, v, depth)``.

    ``u = 0.5 + 0.5 dot(P - o, right) / extent``, ``v`` likewise with ``up``, and
    ``depth = dot(P - o, direction)``, the linear distance travelled from the light's plane through
    ``o`` (PHYSICS.md section 8: linear distance, orthographic for a directional light).

    Parameters
    ----------
    P : array_like (..., 3), float64, world position.
    origin : array_like (..., 3), float64, centre of the light's plane, world units.
    right, up : array_like (..., 3), float64, unit axes of the plane.
    direction : array_like (..., 3), float64, unit direction the light travels.
    extent : array_like (...), float64, half-size of the map, world units, > 0.

    Returns
    -------
    ndarray (..., 3) float64: u and v in [0, 1] inside the map, depth in world units.
    """
    d = _f64(P) - _f64(origin)
    e = _positive("extent", extent, "the light map's half-size")
    return np.stack([0.5 + 0.5 * _dot(d, _f64(right)) / e, 0.5 + 0.5 * _dot(d, _f64(up)) / e,
                     _dot(d, _f64(direction))], axis=-1)


def depth_map_path(depth, d_in):
    """Green's distance travelled inside the object, ``s = max(0, depth - d_in)``.

    ``depth`` is the shaded point's distance from the light's plane and ``d_in`` the stored
    distance to the first surface the light meets; the bias of the map can make the
    difference negative on the lit side, hence the clamp.

    Parameters
    ----------
    depth : array_like (...), float64, world units.
    d_in : array_like (...), float64, world units.

    Returns
    -------
    ndarray (...) float64 >= 0, world units.
    """
    return np.maximum(_f64(depth) - _f64(d_in), 0.0)


# ----------------------------------------------------------------------------- dipole

def dipole_coefficients(sigma_a, sigma_s_prime, eta):
    """Jensen's dipole constants per channel, derived in float64 for upload.

    Parameters
    ----------
    sigma_a : array_like (...), float64, 1/length, >= 0.
    sigma_s_prime : array_like (...), float64, 1/length, >= 0; sigma_a + sigma_s' > 0.
    eta : array_like (...), float64, unitless, relative index in [1, 3].

    Returns
    -------
    dict of ndarray (...) float64
        ``sigma_tr = sqrt(3 sigma_a sigma_t')`` (1/length), ``z_r = 1/sigma_t'`` and
        ``z_v = z_r (1 + 4A/3)`` (length), ``alpha_prime = sigma_s'/sigma_t'``.
    """
    alpha = reduced_albedo(sigma_a, sigma_s_prime)
    sigma_t = _f64(sigma_a) + _f64(sigma_s_prime)
    f = jensen_fdr(eta)
    A = (1.0 + f) / (1.0 - f)
    z_r = 1.0 / sigma_t
    return {"sigma_tr": np.sqrt(3.0 * _f64(sigma_a) * sigma_t), "z_r": z_r,
            "z_v": z_r * (1.0 + 4.0 / 3.0 * A), "alpha_prime": alpha}


def _pole_terms(r, sigma_tr, z):
    d = np.sqrt(r * r + z * z)
    return d, np.exp(-sigma_tr * d)


def dipole_profile(r, sigma_tr, z_r, z_v, alpha_prime):
    """Jensen's R_d(r) from precomputed coefficients, per channel.

    ``R_d = alpha'/(4 pi) sum_{z in (z_r, z_v)} z (1 + sigma_tr d) e^(-sigma_tr d) / d^3``,
    ``d = sqrt(r^2 + z^2)``; equal to :func:`glfx.dipole_rd`.

    Parameters
    ----------
    r : array_like (...), float64, length, >= 0.
    sigma_tr, z_r, z_v, alpha_prime : array_like (..., 3), float64
        From :func:`dipole_coefficients` (1/length, length, length, unitless); z_r, z_v > 0.

    Returns
    -------
    ndarray (..., 3) float64 >= 0, 1/length^2.
    """
    r = _f64(r)[..., None]
    s = _f64(sigma_tr)
    total = 0.0
    for z in (_positive("z_r", z_r, "the real source's depth"), _positive("z_v", z_v, "the virtual source's height")):
        d, e = _pole_terms(r, s, z)
        total = total + z * (1.0 + s * d) * e / (d * d * d)
    return _f64(alpha_prime) / (4.0 * math.pi) * total


def dipole_cumulative(r, sigma_tr, z_r, z_v, alpha_prime):
    """The dipole's reflectance within radius r, ``P(r) = int_0^r R_d(r') 2 pi r' dr'``, closed form.

    With ``d' = r' dr' / d`` and ``d/dd (-e^(-sigma d)/d) = (1 + sigma d) e^(-sigma d)/d^2``:
    ``P(r) = alpha'/2 sum_z (e^(-sigma_tr z) - z e^(-sigma_tr d)/d)``. ``P(inf)`` is
    :func:`glfx.dipole_total_reflectance`. The dipole rung uses it for the disc around the
    shaded point, where point samples of the 1/r^3 peak would be poor.

    Parameters
    ----------
    r : array_like (...), float64, length, >= 0.
    sigma_tr, z_r, z_v, alpha_prime : array_like (..., 3), float64, as :func:`dipole_profile`.

    Returns
    -------
    ndarray (..., 3) float64 in [0, P(inf)], unitless.
    """
    r = _f64(r)[..., None]
    s = _f64(sigma_tr)
    total = 0.0
    for z in (_positive("z_r", z_r, "the real source's depth"), _positive("z_v", z_v, "the virtual source's height")):
        d, e = _pole_terms(r, s, z)
        total = total + np.exp(-s * z) - z * e / d
    return 0.5 * _f64(alpha_prime) * total


# ----------------------------------------------------------------------------- sss="traced" (shaders/sss/traced.glsl)

def pcg_hash(v):
    """O'Neill's PCG hash of 32-bit unsigned integers (Jarzynski & Olano 2020, "Hash functions for GPU
    rendering"): the random-walk's seeds are ``pcg_hash(x + pcg_hash(y + pcg_hash(path + pcg_hash(seed))))``.

    Parameters
    ----------
    v : array_like (...) of integers in [0, 2^32).

    Returns
    -------
    ndarray (...) uint32, bit-identical to the GLSL.
    """
    v = np.asarray(v).astype(np.uint64) & 0xFFFFFFFF
    state = (v * 747796405 + 2891336453) & 0xFFFFFFFF
    word = (((state >> ((state >> 28) + 4)) ^ state) * 277803737) & 0xFFFFFFFF
    return ((word >> 22) ^ word).astype(np.uint32)


def pcg_unit(v):
    """``pcg_hash(v) >> 8`` over 2^24: the walk's uniform numbers in [0, 1), exact in float32.

    Parameters
    ----------
    v : array_like (...) of integers in [0, 2^32).

    Returns
    -------
    ndarray (...) float64 in [0, 1).
    """
    return (pcg_hash(v) >> np.uint32(8)).astype(np.float64) / 16777216.0


def hg_phase(cos_theta, g):
    """Henyey-Greenstein phase function ``(1 - g^2) / (4 pi (1 + g^2 - 2 g cos)^(3/2))``, per steradian.

    Source: Henyey & Greenstein 1941; PBRT 3rd ed. 11.3.1.

    Parameters
    ----------
    cos_theta : array_like (...), float64, cosine between the light's travel before and after, [-1, 1].
    g : array_like (...), float64, mean cosine in (-1, 1).

    Returns
    -------
    ndarray (...) float64 > 0, 1/sr; integrates to 1 over the sphere.
    """
    c = _f64(cos_theta)
    g = _in_range("g", g, -1.0, 1.0, "the phase function's mean cosine")
    d = 1.0 + g * g - 2.0 * g * c
    return (1.0 - g * g) / (4.0 * math.pi) / (d * np.sqrt(np.maximum(d, 1e-30)))


def hg_sample_cos(u, g):
    """Inverse CDF of Henyey-Greenstein in the cosine: ``(1 + g^2 - ((1 - g^2)/(1 - g + 2 g u))^2) / (2 g)``
    (isotropic ``1 - 2u`` for ``|g| < 1e-3``); u = 1 is forward for g > 0.

    Parameters
    ----------
    u : array_like (...), float64, uniform in [0, 1).
    g : array_like (...), float64, in (-1, 1).

    Returns
    -------
    ndarray (...) float64 in [-1, 1].
    """
    u = _f64(u)
    g = _in_range("g", g, -1.0, 1.0, "the phase function's mean cosine") + 0.0 * u
    small = np.abs(g) < 1e-3
    gs = np.where(small, 0.5, g)
    q = (1.0 - gs * gs) / (1.0 - gs + 2.0 * gs * u)
    c = (1.0 + gs * gs - q * q) / (2.0 * gs)
    return np.clip(np.where(small, 1.0 - 2.0 * u, c), -1.0, 1.0)


SSS_MIN_SPREAD = 1e-2
"""The cap of :func:`refracted_beam_ratio`: a beam focused below 1 % of its area (a caustic) stays there."""


def refracted_beam_ratio(ya, yb, dta, dtb, t, s):
    """Area of a surface element over the cross-section of the beam refracted through it, after distance s.

    ``|ya x yb| / max(|((ya + s dta) x (yb + s dtb)) . t|, SSS_MIN_SPREAD |ya x yb|)``: the Jacobian of the
    refracted collimated light's irradiance (``1/cos(theta_t)`` at s = 0 for a planar boundary; a convex
    boundary focuses, so the ratio grows with s).

    Parameters
    ----------
    ya, yb : array_like (..., 3), float64, edges of the surface element (world units).
    dta, dtb : array_like (..., 3), float64, derivatives of the refracted direction along them.
    t : array_like (..., 3), float64, unit refracted direction.
    s : array_like (...), float64, distance travelled inside, >= 0.

    Returns
    -------
    ndarray (...) float64 in (0, 1 / SSS_MIN_SPREAD].
    """
    ya, yb, dta, dtb, t = (_f64(a) for a in (ya, yb, dta, dtb, t))
    s = _f64(s)[..., None]
    surface = np.linalg.norm(np.cross(ya, yb), axis=-1)
    beam = np.abs(_dot(np.cross(ya + s * dta, yb + s * dtb), t))
    return surface / np.maximum(beam, SSS_MIN_SPREAD * surface)


def slab_transmittance(s, sigma_tr, z_r, z_v, alpha_prime):
    """Diffuse transmittance of a slab of thickness s in diffusion theory (exponential source, extrapolated faces).

    ``T = alpha' sigma' / sinh(k (s + 2 z_b)) int_0^s e^(-sigma' z) sinh(k (z + z_b)) dz`` with
    ``sigma' = 1/z_r``, ``z_b = (z_v - z_r)/2`` and ``k = sigma_tr`` clamped to [1e-3, 0.999] sigma' (see
    shaders/sss/slab_transmittance.glsl for the closed form), plus ``e^(-sigma' s)``, the light that crosses
    without a reduced scattering event. The ``depth-map`` rung's ``sss_attenuation="slab"``.

    Source: Ishimaru 1978, "Wave Propagation and Scattering in Random Media", ch. 9; Farrell et al. 1992.

    Parameters
    ----------
    s : array_like (...), float64, slab thickness (length), >= 0.
    sigma_tr, z_r, z_v, alpha_prime : array_like (..., 3), float64, from :func:`dipole_coefficients`.

    Returns
    -------
    ndarray (..., 3) float64 in [0, 1] (1 at s = 0).
    """
    d = np.maximum(_f64(s), 0.0)[..., None]
    tr, zr, zv, ap = (_f64(a) for a in (sigma_tr, z_r, z_v, alpha_prime))
    sp = 1.0 / _positive("z_r", zr, "the depth of the first scattering")
    k = np.clip(tr, 1e-3 * sp, 0.999 * sp)
    zb = 0.5 * (zv - zr)
    L = d + 2.0 * zb
    grow = np.exp(-k * (d + zb)) * np.expm1((k - sp) * d) / (k - sp)
    decay = np.exp(-k * (L + zb)) * np.expm1(-(k + sp) * d) / (k + sp)
    return ap * sp * (grow + decay) / -np.expm1(-2.0 * k * L) + np.exp(-sp * d)


def thin_part_path(chord, thickness):
    """The path light diffuses through in a thin part: ``max(min(chord, thickness), 0)``.

    ``chord`` is the distance from P toward the light to where the light entered P's body (the depth-map
    path, traced without air gaps), ``thickness`` the body's thickness at P along its inward normal: light
    that entered along a long chord (a ring lit nearly along its tube) has a shorter way across the part.
    The ``depth-map`` rung's ``sss_path="shorter"`` (shaders/sss/thin_path.glsl).

    Parameters
    ----------
    chord, thickness : array_like (...), float64, lengths (negative values count as 0).

    Returns
    -------
    ndarray (...) float64 >= 0.
    """
    return np.maximum(np.minimum(_f64(chord), _f64(thickness)), 0.0)


def slab_table_transmittance(s, mu, s_max, decay, u_slab_table=None):
    """The random walk's slab table read at thickness ``s`` and outside cosine ``mu`` (shaders/sss/slab_table.glsl).

    ``u_slab_table`` (rows, bands, 3) is :func:`glfx.reference.sss.slab_walk_table`: row i at
    ``s_max (i / (rows - 1))^2`` per channel, band j centred on ``mu^2 = (j + 1/2) / bands``. Bilinear in (row,
    band) with the band clamped to the table and ``mu`` to [0, 1]; beyond ``s_max`` the last row times
    ``e^(-decay (s - s_max))``. The ``depth-map`` rung's ``sss_attenuation="walk"``.

    Parameters
    ----------
    s : array_like (...), float64, thickness (length); negative counts as 0.
    mu : array_like (...), float64, cosine of the exit direction with the normal, outside.
    s_max, decay : array_like (..., 3), float64, > 0 and >= 0: the table's thickest row and the decay beyond it.
    u_slab_table : ndarray (rows, bands, 3), rows >= 2; the texture the GLSL reads.

    Returns
    -------
    ndarray (..., 3) float64 >= 0: pi L / E.
    """
    if u_slab_table is None:
        raise ValueError("slab_table_transmittance needs u_slab_table, the (rows, bands, 3) walk table")
    t = _f64(u_slab_table)
    if t.ndim != 3 or t.shape[0] < 2 or t.shape[2] != 3:
        raise ValueError(f"slab_table_transmittance: u_slab_table must be (rows >= 2, bands, 3); got {t.shape}")
    rows, bands = t.shape[:2]
    d = np.maximum(_f64(s), 0.0)[..., None]
    m = np.clip(_f64(mu), 0.0, 1.0)
    sm = _positive("s_max", _f64(s_max), "the thickest slab of the table")
    dec = _f64(decay)
    x = np.clip(m * m * bands - 0.5, 0.0, bands - 1.0)
    j = np.minimum(np.floor(x).astype(np.int64), max(bands - 2, 0))
    j1 = np.minimum(j + 1, bands - 1)
    fx = (x - j)[..., None]
    r = np.minimum((rows - 1) * np.sqrt(d / sm), rows - 1.0)
    i = np.minimum(np.floor(r).astype(np.int64), rows - 2)
    fy = r - i
    c = np.arange(3)
    jj, jj1 = j[..., None], j1[..., None]
    a = t[i, jj, c] * (1 - fx) + t[i, jj1, c] * fx
    b = t[i + 1, jj, c] * (1 - fx) + t[i + 1, jj1, c] * fx
    return (a * (1 - fy) + b * fy) * np.exp(-dec * np.maximum(d - sm, 0.0))
