"""Float64 twins of the multiple-refraction chunks (``shaders/multiple_refraction/*.glsl``), PHYSICS.md section 6.

Each function here has a GLSL function of the same name and argument order; ``TWIN_SPECS`` tells
the cross-language test (tests/test_twins.py) how to compare them through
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
=================  =============================  ===========================================
"""
from __future__ import annotations

import numpy as np

from . import optics

__all__ = ["exit_normal", "exit_direction", "exit_reflectance", "wyman_distance", "ray_triangle",
           "ray_box", "RAY_TRIANGLE_SLACK", "strongest_exit", "TWIN_SPECS"]

RAY_TRIANGLE_SLACK = 1e-5
"""Barycentric widening of every triangle: no cracks where a ray meets a shared edge or vertex."""


def _f64(x):
    return np.asarray(x, dtype=np.float64)


def _dot(a, b):
    return np.sum(a * b, axis=-1)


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


# ----------------------------------------------------------------------------- TWIN_SPECS
# exit_interface.glsl calls the fresnel() dispatcher, so its entries compile with FRESNEL_EXACT.
# Every input lies on the float32 grid. Random samples stay away from the float32-discontinuous
# places: the critical angle at the exit (|k| < 5e-3), and for ray_triangle the widened triangle
# border (|u|, |v|, |1 - u - v| within 1e-3 of it) and near-parallel rays.

def _f32(arrays):
    return {k: np.asarray(v, np.float64).astype(np.float32).astype(np.float64) for k, v in arrays.items()}


def _unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _exit_sample(rng, n):
    T, N = _unit(rng, n), _unit(rng, n)
    eta = rng.uniform(1.05, 2.5, n)
    c = np.abs(_dot(T, N))
    k = 1.0 - eta ** 2 * (1.0 - c ** 2)
    bad = (np.abs(k) < 5e-3 * eta ** 2) | (c < 1e-3)
    T[bad] = N[bad]                      # replace the ill-conditioned rows by normal incidence
    return _f32({"T": T, "N_out": N, "eta_out": eta})


def _exit_hard():
    s = np.sin(np.radians([0.0, 30.0, 41.0, 42.0, 60.0, 89.0]))
    T = np.stack([s, -np.sqrt(1 - s ** 2), 0 * s], -1) * np.array([1.0, -1.0, 1.0])   # moving along +y
    rows = list(T) + [np.array([0.3, -0.9539392, 0.0])]     # a normal facing away from T
    N = [np.array([0.0, 1.0, 0.0])] * len(rows)
    return _f32({"T": np.array(rows), "N_out": np.array(N), "eta_out": np.full(len(rows), 1.5)})


def _without_eta(arrays):
    return {k: v for k, v in arrays.items() if k != "eta_out"}


_EXIT_LABELS = ("normal exit", "30 deg", "41 deg, below critical 41.8", "42 deg, TIR", "60 deg, TIR",
                "89 deg, TIR", "outward normal facing away from T")


def _wyman_sample(rng, n):
    ti = rng.uniform(0.0, np.pi / 2 - 1e-3, n)
    eta = rng.uniform(0.3, 0.95, n)
    tt = np.arcsin(eta * np.sin(ti))
    return _f32({"theta_i": ti, "theta_t": tt, "eta": eta, "d_v": rng.uniform(0, 3, n), "d_n": rng.uniform(0, 3, n)})


def _wyman_hard():
    deg = np.radians([0.0, 5e-5, 10.0, 30.0, 45.0, 60.0, 75.0, 89.9])
    tt = np.arcsin(np.sin(deg) / 1.5)
    return _f32({"theta_i": deg, "theta_t": tt, "eta": np.full(len(deg), 1 / 1.5),
                 "d_v": 2 * np.cos(deg), "d_n": np.full(len(deg), 2.0)})


_WYMAN_LABELS = ("normal incidence (0/0, uses eta)", "5e-5 rad (below the 1e-4 switch)", "10 deg sphere",
                 "30 deg sphere", "45 deg sphere", "60 deg sphere", "75 deg sphere", "grazing 89.9 deg")


def _triangle_sample(rng, n):
    p0 = rng.uniform(-1, 1, (n, 3))
    e1, e2 = rng.uniform(-1, 1, (n, 3)), rng.uniform(-1, 1, (n, 3))
    u, v = rng.uniform(-0.5, 1.2, n), rng.uniform(-0.5, 1.2, n)
    target = p0 + u[:, None] * e1 + v[:, None] * e2
    o = target + rng.uniform(-2, 2, (n, 3))
    d = target - o
    d *= rng.choice([-1.0, 1.0], n)[:, None]            # some triangles behind the origin
    w = 1.0 - u - v
    border = np.minimum(np.minimum(np.abs(u), np.abs(v)), np.abs(w)) < 1e-3
    normal = np.cross(e1, e2)
    cosang = np.abs(_dot(normal, d)) / (np.linalg.norm(normal, axis=-1) * np.linalg.norm(d, axis=-1))
    keep = ~border & (cosang > 0.05)
    d[~keep] = normal[~keep]                            # straight on, through a vertex-free point
    o[~keep] = p0[~keep] + 0.25 * (e1[~keep] + e2[~keep]) - d[~keep]
    return _f32({"o": o, "d": d, "p0": p0, "e1": e1, "e2": e2})


def _triangle_hard():
    p0, e1, e2 = [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]
    rows = [((0.25, 0.25, 1.0), (0.0, 0.0, -1.0)),      # hit from the front
            ((0.25, 0.25, -1.0), (0.0, 0.0, 1.0)),      # hit from the back
            ((0.25, 0.25, 1.0), (0.0, 0.0, 1.0)),       # triangle behind the origin
            ((0.0, 0.0, 1.0), (0.0, 0.0, -1.0)),        # exactly through vertex p0
            ((0.5, 0.5, 1.0), (0.0, 0.0, -1.0)),        # exactly on the edge u + v = 1
            ((2.0, 2.0, 1.0), (0.0, 0.0, -1.0)),        # outside
            ((0.25, 0.25, 1.0), (1.0, 0.0, 0.0))]       # parallel to the plane
    o, d = (np.array([r[i] for r in rows]) for i in (0, 1))
    m = len(rows)
    return _f32({"o": o, "d": d, "p0": np.tile(p0, (m, 1)), "e1": np.tile(e1, (m, 1)), "e2": np.tile(e2, (m, 1))})


_TRIANGLE_LABELS = ("front hit", "back hit", "behind the origin", "through a vertex", "on an edge",
                    "outside", "parallel")


def _box_sample(rng, n):
    lo = rng.uniform(-1, 0, (n, 3))
    hi = lo + rng.uniform(0.1, 2, (n, 3))
    d = _unit(rng, n)
    d = np.where(np.abs(d) < 1e-3, 1e-3, d)
    return _f32({"o": rng.uniform(-3, 3, (n, 3)), "inv_d": 1.0 / d, "lo": lo, "hi": hi})


def _box_hard():
    big = 1e20                                          # a zero direction component, made tiny
    o = np.array([[0.0, 0.0, -5.0], [2.0, 0.0, -5.0], [0.0, 0.0, 0.0], [0.0, 0.0, 5.0]])
    inv_d = np.array([[big, big, 1.0], [big, big, 1.0], [1.0, 1.0, 1.0], [big, big, 1.0]])
    lo, hi = np.tile([-1.0, -1.0, -1.0], (4, 1)), np.tile([1.0, 1.0, 1.0], (4, 1))
    return _f32({"o": o, "inv_d": inv_d, "lo": lo, "hi": hi})


TWIN_SPECS = {
    "exit_normal": dict(sample=lambda rng, n: _without_eta(_exit_sample(rng, n)),
                        hard=lambda: _without_eta(_exit_hard()), hard_labels=_EXIT_LABELS, atol=1e-6,
                        chunk="multiple_refraction/exit_interface.glsl", defines={"FRESNEL_EXACT": True}),
    "exit_direction": dict(sample=_exit_sample, hard=_exit_hard, hard_labels=_EXIT_LABELS, atol=2e-5,
                           chunk="multiple_refraction/exit_interface.glsl", defines={"FRESNEL_EXACT": True}),
    "exit_reflectance": dict(sample=_exit_sample, hard=_exit_hard, hard_labels=_EXIT_LABELS, atol=2e-5,
                             chunk="multiple_refraction/exit_interface.glsl", defines={"FRESNEL_EXACT": True}),
    "wyman_distance": dict(sample=_wyman_sample, hard=_wyman_hard, hard_labels=_WYMAN_LABELS, atol=2e-6,
                           rtol=2e-6, chunk="multiple_refraction/wyman_distance.glsl"),
    "ray_triangle": dict(sample=_triangle_sample, hard=_triangle_hard, hard_labels=_TRIANGLE_LABELS,
                         atol=1e-4, rtol=1e-4, chunk="multiple_refraction/ray_triangle.glsl"),
    "ray_box": dict(sample=_box_sample, hard=_box_hard, hard_labels=("through", "beside", "from inside",
                                                                     "pointing away"),
                    atol=1e-4, rtol=1e-5, chunk="multiple_refraction/ray_triangle.glsl"),
}
