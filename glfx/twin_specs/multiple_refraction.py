"""Twin specs of :mod:`glfx.multiple_refraction` (see :mod:`glfx.twin_specs` for the format)."""
from __future__ import annotations

import numpy as np

from ..numerics import dot
from . import f32_grid, unit

TWINS = "glfx.multiple_refraction"

# exit_interface.glsl calls the fresnel() dispatcher, so its entries compile with FRESNEL_EXACT.
# Every input lies on the float32 grid. Random samples stay away from the float32-discontinuous
# places: the critical angle at the exit (|k| < 5e-3), and for ray_triangle the widened triangle
# border (|u|, |v|, |1 - u - v| within 1e-3 of it) and near-parallel rays.

def _exit_sample(rng, n):
    T, N = unit(rng, n), unit(rng, n)
    eta = rng.uniform(1.05, 2.5, n)
    c = np.abs(dot(T, N))
    k = 1.0 - eta ** 2 * (1.0 - c ** 2)
    bad = (np.abs(k) < 5e-3 * eta ** 2) | (c < 1e-3)
    T[bad] = N[bad]                      # replace the ill-conditioned rows by normal incidence
    return f32_grid({"T": T, "N_out": N, "eta_out": eta})


def _exit_hard():
    s = np.sin(np.radians([0.0, 30.0, 41.0, 42.0, 60.0, 89.0]))
    T = np.stack([s, -np.sqrt(1 - s ** 2), 0 * s], -1) * np.array([1.0, -1.0, 1.0])   # moving along +y
    rows = list(T) + [np.array([0.3, -0.9539392, 0.0])]     # a normal facing away from T
    N = [np.array([0.0, 1.0, 0.0])] * len(rows)
    return f32_grid({"T": np.array(rows), "N_out": np.array(N), "eta_out": np.full(len(rows), 1.5)})


def _without_eta(arrays):
    return {k: v for k, v in arrays.items() if k != "eta_out"}


_EXIT_LABELS = ("normal exit", "30 deg", "41 deg, below critical 41.8", "42 deg, TIR", "60 deg, TIR",
                "89 deg, TIR", "outward normal facing away from T")


def _wyman_sample(rng, n):
    ti = rng.uniform(0.0, np.pi / 2 - 1e-3, n)
    eta = rng.uniform(0.3, 0.95, n)
    tt = np.arcsin(eta * np.sin(ti))
    return f32_grid({"theta_i": ti, "theta_t": tt, "eta": eta, "d_v": rng.uniform(0, 3, n), "d_n": rng.uniform(0, 3, n)})


def _wyman_hard():
    deg = np.radians([0.0, 5e-5, 10.0, 30.0, 45.0, 60.0, 75.0, 89.9])
    tt = np.arcsin(np.sin(deg) / 1.5)
    return f32_grid({"theta_i": deg, "theta_t": tt, "eta": np.full(len(deg), 1 / 1.5),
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
    cosang = np.abs(dot(normal, d)) / (np.linalg.norm(normal, axis=-1) * np.linalg.norm(d, axis=-1))
    keep = ~border & (cosang > 0.05)
    d[~keep] = normal[~keep]                            # straight on, through a vertex-free point
    o[~keep] = p0[~keep] + 0.25 * (e1[~keep] + e2[~keep]) - d[~keep]
    return f32_grid({"o": o, "d": d, "p0": p0, "e1": e1, "e2": e2})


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
    return f32_grid({"o": o, "d": d, "p0": np.tile(p0, (m, 1)), "e1": np.tile(e1, (m, 1)), "e2": np.tile(e2, (m, 1))})


_TRIANGLE_LABELS = ("front hit", "back hit", "behind the origin", "through a vertex", "on an edge",
                    "outside", "parallel")


def _box_sample(rng, n):
    lo = rng.uniform(-1, 0, (n, 3))
    hi = lo + rng.uniform(0.1, 2, (n, 3))
    d = unit(rng, n)
    d = np.where(np.abs(d) < 1e-3, 1e-3, d)
    return f32_grid({"o": rng.uniform(-3, 3, (n, 3)), "inv_d": 1.0 / d, "lo": lo, "hi": hi})


def _box_hard():
    big = 1e20                                          # a zero direction component, made tiny
    o = np.array([[0.0, 0.0, -5.0], [2.0, 0.0, -5.0], [0.0, 0.0, 0.0], [0.0, 0.0, 5.0]])
    inv_d = np.array([[big, big, 1.0], [big, big, 1.0], [1.0, 1.0, 1.0], [big, big, 1.0]])
    lo, hi = np.tile([-1.0, -1.0, -1.0], (4, 1)), np.tile([1.0, 1.0, 1.0], (4, 1))
    return f32_grid({"o": o, "inv_d": inv_d, "lo": lo, "hi": hi})


def _steps_sample(rng, n):
    """Boxes on a 16-bit grid of the root box [-1, 1]^3, as the tracer's quantised BVH stores them."""
    box = _box_sample(rng, n)
    size = np.full((n, 3), 2.0 / 65535.0)
    qlo = rng.integers(0, 65000, (n, 3)).astype(np.float64)
    qhi = np.minimum(qlo + rng.integers(0, 20000, (n, 3)), 65535.0)
    base = (-1.0 - box["o"]) * box["inv_d"]
    return f32_grid({"base": base, "step": size * box["inv_d"], "qlo": qlo, "qhi": qhi})


def _steps_hard():
    """Root-sized, one-step and flat (qlo = qhi) boxes, a ray inside, beside, pointing away, and with
    a tiny direction component (inv_d 1e20)."""
    big = 1e20
    o = np.array([[0.0, 0.0, -5.0], [2.0, 0.0, -5.0], [0.0, 0.0, 0.0], [0.0, 0.0, 5.0], [0.0, 0.0, -5.0]])
    inv_d = np.array([[big, big, 1.0], [big, big, 1.0], [1.0, 1.0, 1.0], [big, big, 1.0], [big, big, 1.0]])
    qlo = np.array([[0.0] * 3, [0.0] * 3, [0.0] * 3, [0.0] * 3, [32767.0, 32767.0, 32767.0]])
    qhi = np.array([[65535.0] * 3, [65535.0] * 3, [65535.0] * 3, [65535.0] * 3, [32768.0, 32768.0, 32767.0]])
    size = np.full((5, 3), 2.0 / 65535.0)
    return f32_grid({"base": (-1.0 - o) * inv_d, "step": size * inv_d, "qlo": qlo, "qhi": qhi})


def _camera(n):
    right, up, fwd = np.tile([1.0, 0.0, 0.0], (n, 1)), np.tile([0.0, 1.0, 0.0], (n, 1)), np.tile([0.0, 0.0, -1.0], (n, 1))
    return {"right": right, "up": up, "forward": fwd, "tan_half_fov": np.full(n, np.tan(np.radians(18.0))),
            "aspect": np.full(n, 4.0 / 3.0), "resolution": np.tile([320.0, 240.0], (n, 1))}


def _window_sample(rng, n):
    v = rng.uniform(-1, 1, (n, 3))
    v[:, 2] = -rng.uniform(0.5, 6.0, n)                 # in front of the eye (forward is -z)
    return f32_grid({"v": v, **_camera(n)})


def _window_hard():
    v = np.array([[0.0, 0.0, -4.0], [0.0, 0.0, 4.0], [1.0, 0.0, 0.0], [0.0, 1.0, -1e-3], [0.3, -0.2, -1e4]])
    return f32_grid({"v": v, **_camera(len(v))})


def _step_sample(rng, n):
    v = rng.uniform(-1, 1, (n, 3))
    v[:, 2] -= 4.0
    return f32_grid({"v": v, "D": unit(rng, n), "pixel_angle": np.full(n, 2 * np.tan(np.radians(18.0)) / 240),
                     "pixels": rng.uniform(0.5, 8.0, n), "gap": rng.uniform(0.0, 0.5, n)})


def _step_hard():
    v = np.tile([0.0, 0.0, -4.0], (5, 1))
    D = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.6, 0.0, -0.8], [0.0, 0.0, -1.0]])
    return f32_grid({"v": v, "D": D, "pixel_angle": np.full(5, 0.0027), "pixels": np.full(5, 2.0),
                     "gap": np.array([0.3, 0.3, 0.0, 1e30, 0.0])})


def _sphere_sample(rng, n):
    s = np.concatenate([rng.uniform(-1, 1, (n, 3)), rng.uniform(0.2, 2.0, (n, 1))], 1)
    return f32_grid({"o": rng.uniform(-3, 3, (n, 3)), "d": unit(rng, n), "sphere": s})


def _sphere_hard():
    o = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -5.0], [0.0, 0.0, 5.0], [0.0, 2.0, -5.0]])
    d = np.tile([0.0, 0.0, 1.0], (4, 1))
    return f32_grid({"o": o, "d": d, "sphere": np.tile([0.0, 0.0, 0.0, 1.0], (4, 1))})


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
    "ray_box_steps": dict(sample=_steps_sample, hard=_steps_hard,
                          hard_labels=("through", "beside", "from inside", "pointing away", "one step, flat in z"),
                          atol=1e-4, rtol=1e-5, chunk="multiple_refraction/ray_triangle.glsl"),
    "layered_window": dict(sample=_window_sample, hard=_window_hard, atol=2e-3, rtol=1e-5,
                           hard_labels=("centre", "behind the eye", "beside the eye", "grazing the eye plane",
                                        "far"), chunk="multiple_refraction/layered_step.glsl"),
    "layered_step": dict(sample=_step_sample, hard=_step_hard, atol=1e-6, rtol=1e-4,
                         hard_labels=("along the view ray", "across the view ray", "toward the eye, no gap",
                                      "oblique, no layer ahead", "along the view ray, no gap"),
                         chunk="multiple_refraction/layered_step.glsl"),
    "layered_sphere_exit": dict(sample=_sphere_sample, hard=_sphere_hard, atol=1e-5, rtol=1e-5,
                                hard_labels=("from the centre", "through from outside", "behind", "missing"),
                                chunk="multiple_refraction/layered_step.glsl"),
}
