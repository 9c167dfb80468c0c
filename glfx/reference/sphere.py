"""Analytic float64 glass-sphere oracle (PHYSICS.md section 11) and sphere formulas of section 6.

A ray that hits a sphere of index ``n`` in air contributes

* ``R(theta_i) * env(reflect)`` from the first surface, and
* for k = 0, 1, 2, ... internal reflections, ``(1 - R)^2 R^k exp(-sigma (k+1) l) * env(exit_k)``,
  with chord ``l = 2 R cos(theta_t)``.

Every internal chord meets the surface at the same angle ``theta_t``, so the
internal reflectance equals the outer one (reciprocity) and there is no TIR.
Exit directions are found by tracing the ray geometrically in float64 with
exact refraction at each interface, not by formula, so :func:`descartes_deviation`
is an independent check. The series is summed until its remainder falls below
``tol``; that remainder (a geometric tail) is added along the last exit, so a
white environment gives exactly 1.
"""

import numpy as np

from .rays import camera_rays, fresnel_exact, normalize, reflect, refract
from .thickness import as_rays

__all__ = ["glass_sphere", "sphere_image", "sphere_exit_direction", "descartes_deviation", "concentric_spheres",
           "wyman_distance_error"]


def _intersect(origins, dirs, centre, radius):
    """Nearest forward hit distance of unit rays with the sphere, and a hit mask."""
    oc = origins - centre
    b = np.einsum("ij,ij->i", oc, dirs)
    c = np.einsum("ij,ij->i", oc, oc) - radius * radius
    if np.any(c < -1e-12 * radius * radius):
        raise ValueError("the sphere oracle needs every ray origin outside the sphere")
    disc = b * b - c
    hit = (disc >= 0.0) & (b < 0.0)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    return t, hit


def _enter(origins, dirs, centre, radius, n):
    """First-surface state of hitting rays: point, outward normal, cos_i and refracted direction."""
    t, hit = _intersect(origins, dirs, centre, radius)
    P = origins[hit] + t[hit, None] * dirs[hit]
    N = normalize(P - centre)
    cos_i = np.clip(-np.einsum("ij,ij->i", dirs[hit], N), 0.0, 1.0)
    T, _ = refract(dirs[hit], N, 1.0 / n)
    return hit, P, N, cos_i, normalize(T)


def _cross_inside(P, T, centre, radius, n):
    """Follow an internal chord: next surface point, its outward normal and the exit direction."""
    chord = -2.0 * np.einsum("ij,ij->i", T, P - centre)
    P_next = centre + radius * normalize(P + chord[:, None] * T - centre)
    N_out = normalize(P_next - centre)
    exit_dir, tir = refract(T, -N_out, n)
    exit_dir[tir] = reflect(T[tir], N_out[tir])  # never happens in exact arithmetic (no TIR in a sphere)
    return P_next, N_out, normalize(exit_dir)


def _check_sphere(radius, n):
    """Raise ValueError for a non-positive radius or index."""
    if not radius > 0:
        raise ValueError(f"sphere radius must be > 0, got {radius}")
    if not np.all(np.asarray(n, dtype=np.float64) > 0):
        raise ValueError(f"index of refraction must be > 0, got {n}")


def _transmitted(P, T, weight, q, env, centre, radius, n, tol, max_bounces):
    """Sum the internal-reflection series for rays entering at P along T (one index n)."""
    out = np.zeros_like(weight)
    active = np.arange(len(P))
    for k in range(int(max_bounces) + 1):
        P_next, N_out, exit_dir = _cross_inside(P, T, centre, radius, n)
        out[active] += weight * env(exit_dir)
        q_a = q[active]
        tail = np.divide(weight * q_a, 1.0 - q_a, out=np.zeros_like(weight), where=q_a < 1.0)
        done = (tail.max(axis=1) < tol) | (k == max_bounces)
        out[active[done]] += tail[done] * env(exit_dir[done])
        keep = ~done
        active, weight = active[keep], weight[keep] * q_a[keep]
        P, T = P_next[keep], reflect(T[keep], N_out[keep])
        if len(active) == 0:
            break
    return out


def _glass_sphere_one_ior(origins, dirs, env, centre, radius, n, sigma, tol, max_bounces):
    """Oracle radiance (N, 3) for one scalar index ``n`` (all channels)."""
    out = np.asarray(env(dirs), dtype=np.float64).copy()
    hit, P, N, cos_i, T = _enter(origins, dirs, centre, radius, n)
    if not hit.any():
        return out
    R = fresnel_exact(cos_i, 1.0, n)
    cos_t = np.einsum("ij,ij->i", -T, N)
    absorb = np.exp(-np.outer(2.0 * radius * cos_t, sigma))
    weight = ((1.0 - R) ** 2)[:, None] * absorb
    q = R[:, None] * absorb
    out[hit] = R[:, None] * env(reflect(dirs[hit], N))
    out[hit] += _transmitted(P, T, weight, q, env, centre, radius, n, tol, max_bounces)
    return out


def glass_sphere(origins, dirs, env, centre=(0.0, 0.0, 0.0), radius=1.0, ior=1.5,
                 sigma=(0.0, 0.0, 0.0), tol=1e-6, max_bounces=100000):
    """Exact radiance seen along rays through a glass sphere in air (PHYSICS.md section 11).

    Parameters
    ----------
    origins : array_like, shape (..., 3)
        Ray origins, world units, all outside the sphere (broadcast against ``dirs``).
    dirs : array_like, shape (..., 3)
        Ray directions (normalised here).
    env : callable
        ``env(d)`` maps unit directions (m, 3) to linear RGB radiance (m, 3); the
        environment is at infinity.
    centre : array_like, shape (3,), default (0, 0, 0)
        Sphere centre, world units.
    radius : float, default 1.0
        Sphere radius, world units, > 0.
    ior : float or sequence of 3 floats, default 1.5
        Absolute index of the glass (air = 1), > 0; an (r, g, b) triple traces each channel separately.
    sigma : float or sequence of 3 floats, default (0, 0, 0)
        Absorption coefficient per channel, 1 / world units, >= 0.
    tol : float, default 1e-6
        Stop a ray's series once the weight of all remaining terms is below ``tol``.
    max_bounces : int, default 100000
        Hard cap on internal reflections (reached only at grazing incidence).

    Returns
    -------
    ndarray, shape (..., 3), float64
        Linear RGB radiance; rays that miss return ``env(dir)``.
    """
    origins, dirs, shape = as_rays(origins, dirs)
    centre = np.asarray(centre, dtype=np.float64).reshape(3)
    sigma = np.broadcast_to(np.asarray(sigma, dtype=np.float64), (3,))
    ior = np.broadcast_to(np.asarray(ior, dtype=np.float64), (3,))
    _check_sphere(radius, ior)
    if np.any(sigma < 0) or not np.all(np.isfinite(sigma)):
        raise ValueError(f"sigma must be finite and >= 0, got {sigma.tolist()}")
    args = (origins, dirs, env, centre, float(radius))
    if np.all(ior == ior[0]):
        out = _glass_sphere_one_ior(*args, ior[0], sigma, tol, max_bounces)
    else:
        out = np.stack([_glass_sphere_one_ior(*args, ior[c], sigma, tol, max_bounces)[:, c]
                        for c in range(3)], axis=-1)
    return out.reshape(shape + (3,))


def sphere_image(eye, target, up, fov_y, width, height, env, **sphere):
    """Oracle image of a glass sphere seen by a CONVENTIONS.md camera.

    Parameters
    ----------
    eye, target, up : array_like, shape (3,)
        Camera frame, world units.
    fov_y : float
        Vertical field of view, degrees, in (0, 180).
    width, height : int
        Image size W x H in pixels.
    env : callable
        Environment, as in :func:`glass_sphere`.
    **sphere
        ``centre``, ``radius``, ``ior``, ``sigma``, ``tol``, ``max_bounces`` of :func:`glass_sphere`.

    Returns
    -------
    ndarray, shape (H, W, 3), float64
        Linear RGB, row 0 at the top.
    """
    dirs = camera_rays(eye, target, up, fov_y, width, height)
    return glass_sphere(np.asarray(eye, dtype=np.float64), dirs, env, **sphere)


def sphere_exit_direction(origins, dirs, centre=(0.0, 0.0, 0.0), radius=1.0, n=1.5, k=0):
    """Direction in which a ray leaves the sphere after ``k`` internal reflections (traced).

    Parameters
    ----------
    origins : array_like, shape (..., 3)
        Ray origins outside the sphere, world units.
    dirs : array_like, shape (..., 3)
        Ray directions (normalised here).
    centre : array_like, shape (3,), default (0, 0, 0)
        Sphere centre, world units.
    radius : float, default 1.0
        Sphere radius, world units, > 0.
    n : float, default 1.5
        Absolute index of the sphere (air = 1), > 0.
    k : int, default 0
        Number of internal reflections before the exit, >= 0.

    Returns
    -------
    ndarray, shape (..., 3), float64
        Unit exit directions; rays that miss keep their direction.
    """
    _check_sphere(radius, n)
    origins, dirs, shape = as_rays(origins, dirs)
    centre = np.asarray(centre, dtype=np.float64).reshape(3)
    out = dirs.copy()
    hit, P, _, _, T = _enter(origins, dirs, centre, float(radius), float(n))
    for _ in range(int(k)):
        P, N_out, _ = _cross_inside(P, T, centre, float(radius), float(n))
        T = reflect(T, N_out)
    out[hit] = _cross_inside(P, T, centre, float(radius), float(n))[2]
    return out.reshape(shape + (3,))


def descartes_deviation(theta_i, n, k=0):
    """Descartes' total deviation ``D_k = 2(theta_i - theta_t) + k(pi - 2 theta_t)`` through a sphere.

    The ray turns by ``D_k`` toward the sphere's centre, in the plane of the
    incident direction and the entry normal; ``k = 1`` is the primary rainbow.

    Parameters
    ----------
    theta_i : float or array_like
        Incidence angle, radians, in [0, pi/2].
    n : float
        Relative index of the sphere (sphere / outside), > 0.
    k : int, default 0
        Number of internal reflections, >= 0.

    Returns
    -------
    ndarray, float64
        Deviation, radians.
    """
    theta_i = np.asarray(theta_i, dtype=np.float64)
    theta_t = np.arcsin(np.clip(np.sin(theta_i) / n, -1.0, 1.0))
    return 2.0 * (theta_i - theta_t) + k * (np.pi - 2.0 * theta_t)


def wyman_distance_error(theta_i_deg, n=1.5):
    """Relative underestimate of Wyman's (2005) distance estimate for a sphere (PHYSICS.md section 6).

    With ``d_V = 2R cos(theta_i)``, ``d_N = 2R`` and the true refracted chord
    ``2R cos(theta_t)``, Wyman's ``d~ = (theta_t/theta_i) d_V + (1 - theta_t/theta_i) d_N``
    gives the error ``(true - d~) / true``, independent of R
    (0.3 %, 3.2 %, 7.4 %, 13.5 %, 21.1 % at 10, 30, 45, 60, 75 deg for n = 1.5).

    Parameters
    ----------
    theta_i_deg : float or array_like
        Incidence angle at the front surface, degrees, in [0, 90).
    n : float, default 1.5
        Relative index of the sphere, > 1.

    Returns
    -------
    ndarray, float64
        Relative underestimate (0.032 means 3.2 % too short); ``theta_t/theta_i -> 1/n`` at 0.
    """
    theta_i = np.radians(np.asarray(theta_i_deg, dtype=np.float64))
    theta_t = np.arcsin(np.sin(theta_i) / n)
    ratio = np.divide(theta_t, theta_i, out=np.full_like(theta_i, 1.0 / n), where=theta_i > 1e-4)
    estimate = ratio * np.cos(theta_i) + (1.0 - ratio)
    true = np.cos(theta_t)
    return (true - estimate) / true


def concentric_spheres(origins, dirs, env, radii, iors, sigmas=None, centre=(0.0, 0.0, 0.0), max_depth=8,
                       min_weight=1e-6):
    """Exact float64 ray cast through nested concentric spheres (the nested-media oracle).

    Layer j is the ball of radius ``radii[j]`` minus the ball of ``radii[j + 1]`` (the last is a
    full ball), of index ``iors[j]`` and absorption ``sigmas[j]``; outside is air (n = 1). Hit
    distances come from the ray-sphere quadratic, each interface splits by exact Fresnel and
    Snell's law with n1 / n2 of the two layers (R = 1 under TIR), every segment absorbs with its
    layer's sigma, an interface of equal indices is passed straight through, and after
    ``max_depth`` interfaces (or below ``min_weight``) the rest goes on to the environment, as
    :func:`glfx.reference.trace_media` counts them.

    Parameters
    ----------
    origins, dirs : array_like, shape (..., 3)
        Rays (origins outside the outer sphere), directions normalised here.
    env : callable
        ``env(d)`` (m, 3) unit directions to (m, 3) linear RGB radiance.
    radii : sequence of float
        Strictly decreasing, > 0.
    iors : sequence of float
        One index per layer, > 0.
    sigmas : sequence of (r, g, b), optional
        Absorption per layer, 1 / world units, >= 0 (default 0).
    centre : (3,) float
    max_depth : int, default 8
    min_weight : float, default 1e-6

    Returns
    -------
    ndarray, shape (..., 3), float64
    """
    radii = np.asarray(radii, np.float64)
    n_layer = np.concatenate([[1.0], np.asarray(iors, np.float64)])          # by region + 1
    L = len(radii)
    sig = np.zeros((L, 3)) if sigmas is None else np.asarray(sigmas, np.float64).reshape(L, 3)
    sig = np.vstack([np.zeros((1, 3)), sig])
    if L == 0 or len(n_layer) != L + 1 or np.any(np.diff(radii) >= 0) or radii[-1] <= 0 or np.any(n_layer <= 0):
        raise ValueError(f"need decreasing radii > 0 and one index > 0 per layer; got {radii}, {iors}")
    origins, dirs, shape = as_rays(origins, dirs)
    c = np.asarray(centre, np.float64)
    out = np.zeros((len(dirs), 3))
    o, d, w = origins, dirs, np.ones((len(dirs), 3))
    pix, region = np.arange(len(dirs)), np.full(len(dirs), -1)
    depth = np.zeros(len(dirs), np.int64)

    def finish(m):
        np.add.at(out, pix[m], w[m] * env(d[m]))

    for _ in range(100000):
        if len(pix) == 0:
            break
        oc = o - c
        b = np.einsum("ij,ij->i", oc, d)
        inner = np.minimum(region + 1, L - 1)
        disc_in = b * b - (np.einsum("ij,ij->i", oc, oc) - radii[inner] ** 2)
        t_in = -b - np.sqrt(np.maximum(disc_in, 0.0))
        go_in = (region + 1 < L) & (disc_in > 0.0) & (t_in > 0.0)
        outer = np.maximum(region, 0)
        disc_out = b * b - (np.einsum("ij,ij->i", oc, oc) - radii[outer] ** 2)
        t_out = -b + np.sqrt(np.maximum(disc_out, 0.0))
        hit = go_in | (region >= 0)
        t = np.where(go_in, t_in, t_out)
        w = w * np.exp(-np.where(hit, t, 0.0)[:, None] * sig[region + 1])
        miss = ~hit
        finish(miss)
        keep = hit
        o, d, w, pix, region, depth, t, go_in = (a[keep] for a in (o, d, w, pix, region, depth, t, go_in))
        P = o + t[:, None] * d
        N = normalize(P - c)
        N_inc = np.where(go_in[:, None], N, -N)
        far = np.where(go_in, region + 1, region - 1)
        n1, n2 = n_layer[region + 1], n_layer[far + 1]
        through = n1 == n2
        real = ~through
        stop = real & ((depth >= max_depth) | (w.max(axis=1) < min_weight))
        finish(stop)
        cos_i = np.clip(-np.einsum("ij,ij->i", d, N_inc), 0.0, 1.0)
        R = fresnel_exact(cos_i, n1, n2)
        T, tir = refract(d, N_inc, n1 / n2)
        R = np.where(tir, 1.0, R)
        eps = 1e-9 * radii[0]
        split = real & ~stop
        refl_o, refl_d = P[split] + eps * N_inc[split], reflect(d[split], N_inc[split])
        tr = split & (R < 1.0)
        pas = through
        new_o = np.concatenate([refl_o, P[tr] - eps * N_inc[tr], P[pas] - eps * N_inc[pas]])
        new_d = np.concatenate([refl_d, normalize(T[tr]), d[pas]])
        new_w = np.concatenate([w[split] * R[split, None], w[tr] * (1.0 - R[tr, None]), w[pas]])
        new_pix = np.concatenate([pix[split], pix[tr], pix[pas]])
        new_region = np.concatenate([region[split], far[tr], far[pas]])
        new_depth = np.concatenate([depth[split] + 1, depth[tr] + 1, depth[pas]])
        alive = new_w.max(axis=1) > 0.0
        o, d, w, pix, region, depth = (a[alive] for a in (new_o, new_d, new_w, new_pix, new_region, new_depth))
    return out.reshape(shape + (3,))
