"""Float64 twins of the thickness chunks (``shaders/thickness/*.glsl``), PHYSICS.md section 5.

Each function here has a GLSL function of the same name and argument order; :mod:`glfx.twin_specs.thickness`
tells the cross-language test how to compare them through :func:`glfx.glsl.evaluate`.

All modes measure ``t``, the linear distance from the eye along the pixel's view ray (never the
raw depth buffer), and agree on what an imperfect ray means:

- a ray's inside segments are counted with a winding count: a front face (entering) adds 1,
  a back face (leaving) subtracts 1, and a segment counts while the count is > 0;
- the count starts at 1 when the camera is inside the (closed) object, so the first segment
  runs from the eye (``t = 0``);
- a leaving crossing met while outside (open mesh, missing front face) is dropped, and an
  entering crossing never followed by a leaving one adds nothing (unpaired layers are dropped).

For a closed mesh with the camera outside this is exactly Everitt's pairing
``d = sum_j (t_2j - t_2j-1)`` (slide statement 8, corrected).

The GPU rendering of thickness maps lives in :mod:`glfx.passes.thickness`
(:func:`~glfx.passes.thickness.thickness_map`).
"""
from __future__ import annotations

import numpy as np
from .numerics import f64 as _f64

__all__ = ["two_pass_thickness", "thickness_crossing", "resolve_crossings", "additive_term",
           "additive_thickness", "kbuffer_key", "kbuffer_crossing", "KBUFFER_EMPTY"]

KBUFFER_EMPTY = np.uint32(0xFFFFFFFF)
"""Key of an empty k-buffer slot (larger than every positive float's bits)."""


def _inside(start_inside):
    return _f64(start_inside) > 0.5


def two_pass_thickness(t_front, t_back, start_inside):
    """The slide's two-pass thickness, ``d = |P_b - P_f| = t_b - t_f`` along the view ray.

    Right for a convex object (a ray crosses at most two surfaces); the non-convex case
    needs peeling (slide statement 8's correction).

    Parameters
    ----------
    t_front : array_like, float64, world units, >= 0
        Distance to the nearest front face; 0 where the front pass drew nothing.
    t_back : array_like, float64, world units, >= 0
        Distance to the farthest back face; 0 where the back pass drew nothing.
    start_inside : array_like, float, 0 or 1
        1 when the camera is inside the object: a missing front face then means the segment
        starts at the eye.

    Returns
    -------
    ndarray, float64, world units, >= 0
        0 where the back face is missing, or the front face is missing with the camera
        outside; a small negative difference from precision is clamped to 0.
    """
    tf, tb = np.broadcast_arrays(_f64(t_front), _f64(t_back))
    inside = np.broadcast_to(_inside(start_inside), tf.shape)
    d = np.where(tf > 0.0, np.maximum(tb - tf, 0.0), np.where(inside, tb, 0.0))
    return np.where(tb > 0.0, d, 0.0)


def thickness_crossing(state, crossing):
    """One step of the layer walk (depth peeling, k-buffer): add the segment since the last crossing.

    Parameters
    ----------
    state : array_like, shape (..., 3), float64
        ``(d, count, t_last)``: thickness so far (world units), winding count (>= 0) and the
        distance of the last crossing. Start from ``(0, 1, 0)`` with the camera inside, else
        ``(0, 0, 0)``.
    crossing : array_like, shape (...), float64
        Signed distance along the view ray: ``-t`` for a front face (entering), ``+t`` for a
        back face (leaving), ``0`` for an empty layer (state unchanged).

    Returns
    -------
    ndarray, shape (..., 3), float64
        The next state. A back face met with count 0 is dropped (count stays 0).
    """
    s = _f64(state)
    c = _f64(crossing)
    s, c = np.broadcast_arrays(s, c[..., None])
    c = c[..., 0]
    t = np.abs(c)
    inside = s[..., 1] > 0.5
    d = s[..., 0] + np.where(inside, np.maximum(t - s[..., 2], 0.0), 0.0)
    count = np.where(c < 0.0, s[..., 1] + 1.0, np.maximum(s[..., 1] - 1.0, 0.0))
    out = np.stack([d, count, t], axis=-1)
    return np.where((c == 0.0)[..., None], s, out)


def resolve_crossings(crossings, start_inside=0.0):
    """Thickness from sorted crossings along the last axis (the walk the GPU resolve does).

    Parameters
    ----------
    crossings : array_like, shape (..., K), float64
        Signed crossing distances sorted by ``|t|``, 0 (or NaN) for empty layers.
    start_inside : float or array_like (...), default 0.0
        1 where the camera is inside the object.

    Returns
    -------
    ndarray, shape (...), float64
        Thickness in world units, >= 0.
    """
    c = np.nan_to_num(_f64(crossings), nan=0.0)
    lead = c.shape[:-1]
    state = np.zeros(lead + (3,))
    state[..., 1] = np.broadcast_to(_inside(start_inside), lead)
    for k in range(c.shape[-1]):
        state = thickness_crossing(state, c[..., k])
    return state[..., 0]


def additive_term(t, t_ref, front):
    """What one fragment adds in the additive pass: ``(s (t - t_ref), s)``, s = -1 entering.

    Parameters
    ----------
    t : array_like, float64, world units, > 0
        Distance of the fragment along the view ray.
    t_ref : array_like, float64, world units
        Reference distance (the object centre's), which keeps the float32 sum small.
    front : array_like, bool
        True for a front face (the ray enters), False for a back face.

    Returns
    -------
    ndarray, shape (..., 2), float64
    """
    s = np.where(np.asarray(front, dtype=bool), -1.0, 1.0)
    t, t_ref, s = np.broadcast_arrays(_f64(t), _f64(t_ref), s)
    return np.stack([s * (t - t_ref), s], axis=-1)


def additive_thickness(acc, t_ref, start_inside):
    """Thickness from the additive pass's sums ``(sum s (t - t_ref), sum s)``.

    Exact for a closed mesh: the ``s`` count must equal 1 when the camera starts inside (the
    missing entry is the eye, ``t = 0``) and 0 otherwise; any other count means the mesh leaks
    at this pixel (open, or clipped by the near plane) and the thickness is 0 there.

    Parameters
    ----------
    acc : array_like, shape (..., 2), float64
        The blended sums.
    t_ref : array_like, float64, world units
        The reference distance the pass subtracted.
    start_inside : array_like, float, 0 or 1
        1 when the camera is inside the object.

    Returns
    -------
    ndarray, float64, world units, >= 0
    """
    a = _f64(acc)
    expected = np.where(_inside(start_inside), 1.0, 0.0)
    d = np.maximum(a[..., 0] + expected * _f64(t_ref), 0.0)
    return np.where(np.abs(a[..., 1] - expected) > 0.5, 0.0, d)


def kbuffer_key(t, front):
    """The k-buffer's 32-bit sort key of a crossing (the encoding ``kbuffer_insert`` does on the GPU).

    Parameters
    ----------
    t : array_like, float32-representable, world units, > 0
        Distance along the view ray.
    front : array_like, bool
        True for a front face.

    Returns
    -------
    ndarray, uint32
        The float bits of ``t`` (monotonic for positive floats) with the lowest mantissa bit
        replaced by the facing: 0 front, 1 back.
    """
    bits = np.asarray(t, dtype=np.float32).view(np.uint32) & np.uint32(0xFFFFFFFE)
    return bits | np.where(np.asarray(front, dtype=bool), np.uint32(0), np.uint32(1)).astype(np.uint32)


def kbuffer_crossing(key):
    """Signed crossing distance of a k-buffer key: ``-t`` front, ``+t`` back, 0 for an empty slot.

    Parameters
    ----------
    key : array_like, uint32
        As made by :func:`kbuffer_key`, or ``KBUFFER_EMPTY``.

    Returns
    -------
    ndarray, float64, world units
    """
    k = np.asarray(key, dtype=np.uint32)
    t = (k & np.uint32(0xFFFFFFFE)).view(np.float32).astype(np.float64)
    c = np.where((k & np.uint32(1)) == 0, -t, t)
    return np.where(k == KBUFFER_EMPTY, 0.0, c)
