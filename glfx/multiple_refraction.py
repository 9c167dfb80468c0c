"""Float64 twins of the multiple-refraction chunks (``shaders/multiple_refraction/*.glsl``), PHYSICS.md section 6.

Each function here has a GLSL function of the same name and argument order; :mod:`glfx.twin_specs.multiple_refraction`
tells the cross-language test (tests/test_twins.py) how to compare them through
:func:`glfx.glsl.evaluate`. The chunks that read textures or storage buffers (the heightfield
march, the BVH traversal, the tracer) cannot run in ``evaluate``; their float64 counterparts are
:func:`strongest_exit` here and :func:`glfx.reference.trace_glass`, compared image against image.

=================  =============================  ===========================================
twin               chunk                          what
=================  =============================  ===========================================
exit_normal        multiple_refraction/exit_interface      the inward normal on T's side at an exit
exit_direction     multiple_refraction/exit_interface      refract out, or reflect under TIR
exit_reflectance   multiple_refraction/exit_interface      Fresnel at the exit, 1 under TIR
wyman_distance     multiple_refraction/wyman_distance      Wyman 2005's d~
ray_triangle       multiple_refraction/ray_triangle        Moller & Trumbore 1997, widened edges
ray_box            multiple_refraction/ray_triangle        Kay & Kajiya 1986 slab test
layered_window     multiple_refraction/layered_step        where the layered march's point projects
layered_step       multiple_refraction/layered_step        its step: pixels on screen, gap in depth
layered_sphere_exit  multiple_refraction/layered_step      where a ray leaves the glass's bounding sphere
=================  =============================  ===========================================
"""
from __future__ import annotations

import numpy as np

from . import optics
from .numerics import dot as _dot, f64 as _f64

__all__ = ["exit_normal", "exit_direction", "exit_reflectance", "wyman_distance", "ray_triangle",
           "ray_box", "RAY_TRIANGLE_SLACK", "strongest_exit", "layered_window", "layered_step",
           "layered_sphere_exit"]

RAY_TRIANGLE_SLACK = 1e-5
"""Barycentric widening of every triangle: no cracks where a ray meets a shared edge or vertex."""


# ----------------------------------------------------------------------------- leaving the glass

def exit_normal(T, N_out):
    """The normal on ``T``'s side at an exit point: ``-N_out``, flipped if it faces away from ``T``.

    Parameters
    ----------
    T : array_like, (..., 3)
        Direction of the ray inside, unit.
    N_out : array_like, (..., 3)
        Outward unit normal of the exit surface.

    Returns
    -------
    ndarray, (..., 3), float64
        ``faceforward(-N_out, T, -N_out)``.
    """
    return optics.faceforward(-_f64(N_out), _f64(T), -_f64(N_out))


def exit_direction(T, N_out, eta_out):
    """Where the ray goes at an exit point: ``refract(T, -N_out, eta_out)``, or the reflection under TIR.

    Parameters
    ----------
    T : array_like, (..., 3)
        Unit direction inside.
    N_out : array_like, (..., 3)
        Outward unit normal.
    eta_out : float or array_like
        ``n_inside / n_outside`` (1.5 for glass in air), > 0.

    Returns
    -------
    ndarray, (..., 3), float64
        Unit direction; never the zero vector.
    """
    T = _f64(T)
    N = exit_normal(T, N_out)
    t = optics.refract(T, N, eta_out)
    total_internal_reflection = _dot(t, t) == 0.0
    return np.where(total_internal_reflection[..., None], optics.reflect(T, N), t)


def exit_reflectance(T, N_out, eta_out):
    """Exact Fresnel reflectance at an exit point (1 under TIR); ``fresnel`` depends on n1/n2 only.

    Parameters
    ----------
    T, N_out : array_like, (..., 3)
        As in :func:`exit_direction`.
    eta_out : float or array_like
        ``n_inside / n_outside``, > 0.

    Returns
    -------
    ndarray, (...), float64
        Reflectance in [0, 1].
    """
    N = exit_normal(T, N_out)
    ci = np.clip(-_dot(N, _f64(T)), 0.0, 1.0)
    return optics.fresnel_exact(ci, _f64(eta_out), 1.0)


# ----------------------------------------------------------------------------- Wyman 2005

def wyman_distance(theta_i, theta_t, eta, d_v, d_n):
    """Wyman's (2005) estimate of the refracted path: ``(theta_t/theta_i) d_V + (1 - theta_t/theta_i) d_N``.

    Parameters
    ----------
    theta_i, theta_t : float or array_like
        Incidence and refraction angles at the front surface, radians, in [0, pi/2].
    eta : float or array_like
        ``n_outside / n_inside``: the limit of ``theta_t / theta_i`` as ``theta_i -> 0``
        (used below 1e-4 rad).
    d_v : float or array_like
        Front-to-back distance along the view ray, world units, >= 0.
    d_n : float or array_like
        Distance to the far side along ``-N``, world units, >= 0.

    Returns
    -------
    ndarray, float64
        World units. For a sphere it is 0.3 %, 3.2 %, 7.4 %, 13.5 % and 21.1 % short of the true
        chord at 10, 30, 45, 60 and 75 degrees (n = 1.5; :func:`glfx.reference.wyman_distance_error`).
    """
    theta_i, theta_t = _f64(theta_i), _f64(theta_t)
    ratio = np.where(theta_i > 1e-4, theta_t / np.where(theta_i > 1e-4, theta_i, 1.0), _f64(eta))
    return ratio * _f64(d_v) + (1.0 - ratio) * _f64(d_n)


# ----------------------------------------------------------------------------- ray casting

def ray_triangle(o, d, p0, e1, e2):
    """Moller & Trumbore (1997) ray-triangle hit ``(t, u, v)``, or ``(-1, 0, 0)`` for a miss.

    Parameters
    ----------
    o, d : array_like, (..., 3)
        Ray origin and direction (any length; ``t`` is in units of ``|d|``).
    p0, e1, e2 : array_like, (..., 3)
        Triangle corner and edges ``p1 - p0``, ``p2 - p0``.

    Returns
    -------
    ndarray, (..., 3), float64
        A hit needs ``t > 0`` and barycentric ``u, v >= -slack``, ``u + v <= 1 + slack`` with
        ``slack = RAY_TRIANGLE_SLACK``; ``|dot(e1, cross(d, e2))| < 1e-12`` counts as parallel.
    """
    o, d, p0, e1, e2 = (_f64(x) for x in (o, d, p0, e1, e2))
    q = np.cross(d, e2)
    a = _dot(e1, q)
    parallel = np.abs(a) < 1e-12
    f = 1.0 / np.where(parallel, 1.0, a)
    s = o - p0
    u = f * _dot(s, q)
    r = np.cross(s, e1)
    v = f * _dot(d, r)
    t = f * _dot(e2, r)
    slack = RAY_TRIANGLE_SLACK
    hit = ~parallel & (u >= -slack) & (v >= -slack) & (u + v <= 1.0 + slack) & (t > 0.0)
    out = np.stack([t, u, v], axis=-1)
    return np.where(hit[..., None], out, np.array([-1.0, 0.0, 0.0]))


def ray_box(o, inv_d, lo, hi):
    """Kay & Kajiya (1986) slab test: the span ``(t_near, t_far)`` of the ray inside the box.

    Parameters
    ----------
    o, inv_d : array_like, (..., 3)
        Origin and the reciprocal direction (finite: zero components replaced by tiny ones).
    lo, hi : array_like, (..., 3)
        Box corners, ``lo <= hi``.

    Returns
    -------
    ndarray, (..., 2), float64
        The box is missed when ``t_near > t_far``.
    """
    o, inv_d, lo, hi = (_f64(x) for x in (o, inv_d, lo, hi))
    t0, t1 = (lo - o) * inv_d, (hi - o) * inv_d
    near, far = np.minimum(t0, t1), np.maximum(t0, t1)
    return np.stack([near.max(axis=-1), far.min(axis=-1)], axis=-1)


def ray_box_steps(base, step, qlo, qhi):
    """:func:`ray_box` for a box on a grid: corners ``lo0 + q * size``, with the per-ray
    ``base = (lo0 - o) * inv_d`` and ``step = size * inv_d`` (the tracer's 16-bit BVH boxes).

    Parameters
    ----------
    base, step : array_like, (..., 3)
    qlo, qhi : array_like, (..., 3)
        The corners in grid steps, ``qlo <= qhi``.

    Returns
    -------
    ndarray, (..., 2), float64
        ``(t_near, t_far)``; missed when ``t_near > t_far``.
    """
    base, step, qlo, qhi = (_f64(x) for x in (base, step, qlo, qhi))
    t0, t1 = base + qlo * step, base + qhi * step
    near, far = np.minimum(t0, t1), np.maximum(t0, t1)
    return np.stack([near.max(axis=-1), far.min(axis=-1)], axis=-1)


def strongest_exit(mesh, ior, origins, dirs, max_depth=8):
    """Follow each ray's stronger Fresnel branch through a glass mesh in air (float64).

    The counterpart of the GLSL ``trace_strongest`` (what :func:`glfx.passes.multiple_refraction.refraction_exits`
    reports for ``refraction="traced"``), and the reference direction for the image-space modes.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Closed mesh with outward normals, world space (flat face normals are used).
    ior : float
        Absolute index of the glass, > 0.
    origins : array_like, (3,) or (N, 3)
        Ray origins, world units.
    dirs : array_like, (N, 3)
        Unit directions.
    max_depth : int, default 8
        Interfaces followed, >= 1.

    Returns
    -------
    direction : ndarray, (N, 3)
        The direction the branch finally leaves along.
    inside : ndarray, (N,)
        Its length inside the glass, world units.
    hit : ndarray, (N,) bool
        Rays that meet the mesh at all.
    tir : ndarray, (N,) int
        Total internal reflections on the way.
    """
    from .reference import first_hits
    from .reference.rays import fresnel_exact, normalize, reflect, refract
    d = normalize(np.asarray(dirs, np.float64).reshape(-1, 3)).copy()
    o = np.broadcast_to(np.asarray(origins, np.float64), d.shape).copy()
    alive = np.ones(len(d), bool)
    inside, hit_any, tir = np.zeros(len(d)), np.zeros(len(d), bool), np.zeros(len(d), int)
    scale = float(np.ptp(mesh.vertices, axis=0).max()) or 1.0
    for k in range(int(max_depth)):
        idx = np.flatnonzero(alive)
        hit, tri, t = first_hits(mesh, o[idx], d[idx])
        alive[idx[~hit]] = False
        idx, tri, t = idx[hit], tri[hit], t[hit]
        if len(idx) == 0:
            break
        hit_any[idx] |= k == 0
        P = o[idx] + t[:, None] * d[idx]
        Ng = mesh.face_normals[tri]
        leaving = _dot(d[idx], Ng) > 0.0
        inside[idx[leaving]] += t[leaving]
        N = np.where(leaving[:, None], -Ng, Ng)
        n1, n2 = np.where(leaving, ior, 1.0), np.where(leaving, 1.0, ior)
        T, total_internal_reflection = refract(d[idx], N, n1 / n2)
        R = np.where(total_internal_reflection, 1.0, fresnel_exact(np.clip(-_dot(d[idx], N), 0, 1), n1, n2))
        tir[idx] += total_internal_reflection
        stronger_reflection = R >= 0.5
        d[idx] = np.where(stronger_reflection[:, None], reflect(d[idx], N), normalize(T))
        o[idx] = P + 1e-9 * scale * np.where(stronger_reflection[:, None], N, -N)
    return d, inside, hit_any, tir


# ----------------------------------------------------------------------------- the layered march

def layered_window(v, right, up, forward, tan_half_fov, aspect, resolution):
    """Window position (pixels, y up) of the point ``eye + v``: (-1, -1) when it is not in front.

    Parameters
    ----------
    v : array_like, (..., 3)
        The point minus the eye, world units.
    right, up, forward : array_like, (..., 3)
        The camera's unit axes.
    tan_half_fov, aspect : float or array_like
        tan(fov_y / 2) and width / height.
    resolution : array_like, (..., 2)
        (W, H) pixels.

    Returns
    -------
    ndarray, (..., 2), float64
    """
    v = _f64(v)
    z = _dot(v, _f64(forward))
    ahead = z > 1e-6 * np.linalg.norm(v, axis=-1)
    zs = np.where(ahead, z, 1.0)
    t, a = _f64(tan_half_fov), _f64(aspect)
    ndc = np.stack([_dot(v, _f64(right)) / (a * t), _dot(v, _f64(up)) / t], -1) / zs[..., None]
    return np.where(ahead[..., None], (0.5 * ndc + 0.5) * _f64(resolution), -1.0)


def layered_step(v, D, pixel_angle, pixels, gap):
    """Step length of the layered march from ``eye + v`` along unit ``D``.

    ``min(pixels * r * alpha / |D_perp|, max(gap, r * alpha / 2) / |D . v / r|)``: at most ``pixels``
    pixels on screen and at most ``gap`` (but at least half a pixel's world size) in eye distance.

    Parameters
    ----------
    v : array_like, (..., 3)
        The point minus the eye.
    D : array_like, (..., 3)
        Unit direction.
    pixel_angle : float or array_like
        One pixel's angle, ``2 tan(fov_y / 2) / H``.
    pixels : float or array_like
        Longest screen-space step, pixels, > 0.
    gap : float or array_like
        Eye-distance gap to the next layer in the direction of motion, world units.

    Returns
    -------
    ndarray, (...), float64
    """
    v, D = _f64(v), _f64(D)
    r = np.linalg.norm(v, axis=-1)
    along = _dot(D, v) / np.maximum(r, 1e-30)
    perp = np.sqrt(np.maximum(1.0 - along ** 2, 0.0))
    size = r * _f64(pixel_angle)
    screen = _f64(pixels) * size / np.maximum(perp, 1e-6)
    depth = np.maximum(_f64(gap), 0.5 * size) / np.maximum(np.abs(along), 1e-6)
    return np.minimum(screen, depth)


def layered_sphere_exit(o, d, sphere):
    """Distance along unit ``d`` from ``o`` to where the ray leaves ``sphere`` (centre xyz, radius w);
    0 when it does not meet the sphere ahead.

    Parameters
    ----------
    o, d : array_like, (..., 3)
    sphere : array_like, (..., 4)

    Returns
    -------
    ndarray, (...), float64
    """
    o, d, sphere = _f64(o), _f64(d), _f64(sphere)
    m = o - sphere[..., :3]
    b = _dot(m, d)
    c = _dot(m, m) - sphere[..., 3] ** 2
    disc = b * b - c
    far = -b + np.sqrt(np.maximum(disc, 0.0))
    return np.where(disc <= 0.0, 0.0, np.maximum(far, 0.0))
