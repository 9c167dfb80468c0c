"""Conservative visibility between a scene's objects, from their bounds.

What ``dynamic_cube="auto"`` pays for (:mod:`glfx.passes.envmap_dynamic`): a glass or mirror
object gets a cube map only when another object can be seen from it and the camera can see it,
and its cube draws only the objects that can be seen from it. "Can be seen" is decided from
boxes, and is conservative: where the test is unsure it says "visible" (and the plan pays), so
dropping what it calls hidden never changes an image.

The test. Object A's box (its mesh's bounding box, moved by its transform: a parallelepiped that
holds it) and object B's box are *hidden from each other* by an opaque object C when C is a solid
box (an opaque material, a watertight mesh whose volume is its bounding box's) and one of C's
three mid-plane slabs separates them: every corner of A lies on one side of a plane P through C,
every corner of B on the other, and every segment from a corner of A to a corner of B meets P
inside C's cross-section. The cross-section of the convex hull of A and B with P is the convex
hull of those 64 crossing points (a polytope's section is the hull of its edges' crossings), and
C's cross-section is convex, so every segment from any point of A to any point of B then passes
through solid C: no ray, refracted or reflected, leaves A's box and reaches B's without first
hitting C. The camera is the box of one point (its eye). The test works in C's own coordinates
(lines stay lines under an affine map), so rotated and sheared boxes are exact too. Opaque
objects that are not boxes (a diffuse sphere) and pairs of occluders that hide only together are
not used: the plan pays there.
"""
from __future__ import annotations

import numpy as np

from .materials import Diffuse, Mirror

OPAQUE = (Diffuse, Mirror)
"""Materials no ray passes through (occluders, when their mesh is a solid box)."""


def corners(obj) -> np.ndarray:
    """(8, 3) float64 world corners of ``obj``'s mesh bounding box moved by its transform (the
    parallelepiped holds every vertex)."""
    lo, hi = (np.asarray(b, np.float64) for b in obj.mesh.bounds)
    box = np.array([[(lo, hi)[(k >> a) & 1][a] for a in range(3)] for k in range(8)])
    return box @ obj.transform[:3, :3].T + obj.transform[:3, 3]


def solid_box(obj):
    """``(world to box coordinates 4x4, lo, hi)`` when ``obj`` is an opaque solid box, else None.

    Solid: an opaque material (:data:`OPAQUE`), a watertight mesh, and its volume equals its
    bounding box's to 1e-6 (a box, however tessellated).
    """
    if not isinstance(obj.material, OPAQUE):
        return None
    m = obj.mesh
    lo, hi = (np.asarray(b, np.float64) for b in m.bounds)
    ext = hi - lo
    vol = float(np.prod(ext))
    if not np.all(ext > 0) or not m.is_watertight or abs(abs(float(m.volume)) - vol) > 1e-6 * vol:
        return None
    return np.linalg.inv(obj.transform), lo, hi


def _local(points, inv):
    return np.asarray(points, np.float64) @ inv[:3, :3].T + inv[:3, 3]


def blocks(box, a_points, b_points, margin: float = 1e-6) -> bool:
    """True when solid box ``box`` (:func:`solid_box`) meets every segment from the convex hull
    of ``a_points`` to that of ``b_points`` (world coordinates), found by one of its mid-plane
    slabs separating them (module docstring). ``margin``: a fraction of the box's size the
    crossings must keep inside its faces (float rounding never turns "unsure" into "hidden")."""
    inv, lo, hi = box
    return _blocks_local(lo, hi, _local(a_points, inv), _local(b_points, inv), margin)


def _blocks_local(lo, hi, a, b, margin=1e-6) -> bool:
    """:func:`blocks` with the points already in the box's coordinates."""
    tol = margin * float(np.max(hi - lo))
    for ax in range(3):
        for p_, q_ in ((a, b), (b, a)):
            # p_ above a plane at height h in [lo, hi] along ax, q_ below
            top, bottom = max(lo[ax], q_[:, ax].max()), min(hi[ax], p_[:, ax].min())
            if top > bottom:
                continue
            h = (top + bottom) / 2
            pa, qb = p_[:, None, :], q_[None, :, :]
            da, db = pa[..., ax] - h, qb[..., ax] - h               # >= 0 and <= 0
            den = da - db
            t = np.divide(da, den, out=np.zeros_like(den), where=den > 0)
            x = pa + t[..., None] * (qb - pa)                       # the crossings of plane ax = h
            others = [k for k in range(3) if k != ax]
            inside = np.all((x[..., others] >= lo[others] + tol) & (x[..., others] <= hi[others] - tol))
            # a segment lying in the plane (den 0) is inside when both its ends are
            flat = den <= 0
            if flat.any():
                ends = np.concatenate([np.broadcast_to(pa, x.shape)[flat], np.broadcast_to(qb, x.shape)[flat]])
                inside &= bool(np.all((ends[:, others] >= lo[others] + tol) & (ends[:, others] <= hi[others] - tol)))
            if inside:
                return True
    return False


def _key(scene):
    return (tuple(scene.camera.eye),) + tuple((o.uid, id(o.mesh), id(o.material), o.transform.tobytes())
                                             for o in scene.objects)


_TABLES: dict = {}


def table(scene) -> dict:
    """``{(i, j): occluder or None}`` for every pair of objects (both orders) and ``("camera", j)``:
    the first solid box found hiding them from each other (:func:`blocks`). Worked out once per
    geometry, materials and eye (a few recent scenes are kept), since every plan asks for it per
    object and per cube face."""
    key = _key(scene)
    if key in _TABLES:
        return _TABLES[key]
    objs = scene.objects
    boxes = [(k, b) for k, b in ((k, solid_box(o)) for k, o in enumerate(objs)) if b is not None]
    pts = {i: corners(o) for i, o in enumerate(objs)}
    pts["camera"] = np.asarray([scene.camera.eye], np.float64)
    local = {k: {i: _local(p, b[0]) for i, p in pts.items()} for k, b in boxes}   # in each box's frame
    out = {}
    for i in ["camera", *range(len(objs))]:
        for j in range(len(objs)):
            if i == j or (i, j) in out:
                continue
            k = next((k for k, (_, lo, hi) in boxes
                      if k not in (i, j) and _blocks_local(lo, hi, local[k][i], local[k][j])), None)
            out[(i, j)] = k
            if i != "camera":
                out[(j, i)] = k
    if len(_TABLES) > 16:
        _TABLES.pop(next(iter(_TABLES)))
    _TABLES[key] = out
    return out


def hidden_by(scene, i, j):
    """Index of an opaque solid box that hides objects ``i`` and ``j`` of ``scene`` from each
    other (:func:`blocks`), or None where rays may pass between them (or the test is unsure).
    ``i`` may be ``"camera"`` (the eye)."""
    return table(scene)[(i, j)]


def camera_sees(scene, i) -> bool:
    """Whether the camera may see object ``i`` directly (no opaque solid box hides it); an object
    it cannot see is drawn only where another object's cube map or the tracer finds it."""
    return len(scene.objects) == 1 or table(scene)[("camera", i)] is None   # alone: nothing can hide it


def seen_from(scene, i) -> dict:
    """``{j: None or occluder}`` for every other object ``j``: None where ``j`` may be seen from
    object ``i`` (by rays leaving ``i``, refracted or reflected), else the object that hides it."""
    t = table(scene)
    return {j: t[(i, j)] for j in range(len(scene.objects)) if j != i}


def label(scene, k) -> str:
    """``object k (its name or material)``, for plans."""
    o = scene.objects[k]
    return f"object {k} ({o.name or type(o.material).__name__})"

