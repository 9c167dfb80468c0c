"""``refraction="traced"``: an exact reference inside glfx, a GLSL ray tracer of the scene's triangles.

Every object's triangles (world space, with the vertex normals the rasteriser draws) go into
storage buffers with a bounding-volume hierarchy built here in numpy (binned SAH splits, leaves of
about :data:`LEAF_SIZE` triangles, so a small mesh is one leaf: brute force), packed by
:func:`pack_scene` into 32-byte records (both children's boxes of a node on a 16-bit grid of the
root box, rounded outward, so no hit is lost). The surface pass of each glass object then traces,
for each pixel's nearest fragment (back faces culled where they cannot be nearest, and a depth
pre-pass: the knot's own strands hid 1.9x the work), the refracted and the reflected ray through the
whole scene (``shaders/multiple_refraction/traced.glsl``): exact Fresnel branching to
``trace_depth`` interfaces, absorption along every inside segment, the environment at the end. At
the depth limit the remaining weight goes on to the environment, so the white furnace holds; where
no medium absorbs, a ray at the limit is not traced at all (what it would meet does not change its
radiance). Its float64 twin is :func:`glfx.reference.trace_glass`.

Speed on llvmpipe (2 cores, the clear knot at 320x240, depth 4 pruned 0.2): 718 ms before issue
15's second wave, 138-186 ms after, 0.80-0.82 of Mitsuba 3's time to SSIM 0.98 in the same run
(``glfx bench refraction --scene knot --peers``; benchmarks/bench_traced.md).

Nested and touching media (``Object(..., inside=other)``): each ray carries the set of glass
media it is inside, a 64-bit mask over medium ranks (:func:`medium_ranks`: nesting depth, then
index; Schmidt & Budge 2002), and travels in the one of highest rank; every crossing refracts with
n_before / n_after, a crossing that leaves the index unchanged is passed straight through, and
each segment absorbs with its own medium's sigma. Touching media: let the inner one (the liquid)
overlap its container (the glass) slightly; its higher rank makes its surface the interface.

Buffers (std430, bindings :data:`BINDINGS`): nodes (a 32-byte record per pair of siblings, the root's
first), triangles (96 bytes each; :func:`pack_scene`, the layout in bvh.glsl's header) and objects
(2 vec4 each: index of refraction, kind, index around it, medium rank; then absorption or colour,
and the row of the object of that rank). They are cached per context by the scene's
geometry; the object table is rebuilt every frame (it is tiny).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..materials import Diffuse, Glass, Mirror
from ..planner import Effect, Option, Pass, register_effect
from ..renderer import executor
from .surface import nearest_only

LEAF_SIZE = 4
"""Triangles per BVH leaf that is not split further for cost (:func:`build_bvh`)."""
BVH_STACK = 32
"""Traversal stack of ``shaders/multiple_refraction/bvh.glsl``: the tree must be shallower."""
TRACE_STACK = 8
"""Rays waiting on the tracer's branch stack."""
MIN_WEIGHT = 1e-4
"""Branches whose true weight (throughput times the R or 1 - R of their tree) is lighter than this
go straight to the environment."""
EPSILON = 1e-4
"""Spawn offset along the normal, as a fraction of the scene's size (float32 hits err ~1e-6)."""
BINDINGS = {"nodes": 5, "triangles": 6, "objects": 7}
"""Storage-buffer bindings of bvh.glsl and traced.glsl."""
DEPTH_PER_GLASS = 8
"""Interfaces per Glass object a ray can cross, for ``trace_depth="auto"``."""
DEPTH_PER_MIRROR = 2


@dataclass(frozen=True)
class DepthOption(Option):
    """An int option that is ``"auto"`` by default (chosen from the scene)."""
    auto: bool = True

    def check(self, value):
        if isinstance(value, str) and value == "auto":
            return value
        if isinstance(value, str) and value.isdigit():      # a choice control or the command line
            value = int(value)
        return Option.check(self, value)


TRACE_DEPTH = DepthOption("trace_depth", "auto", low=1, high=32, kind=int,
                          doc="bounce depth of the traced reference; 'auto': 8 per glass object and 2 per "
                              "mirror in the scene, in 8 .. 32")


TRACE_PRUNE = Option("trace_prune", 0.0, low=0.0, high=0.5, kind=float,
                     doc="path-weight budget per pixel of the traced reference: weaker branches that fit go "
                         "straight to the environment; error <= trace_prune * max radiance (0: exact)")


def auto_trace_depth(scene) -> tuple:
    """``trace_depth="auto"``: enough interfaces for the transmissive objects a ray can cross.

    A path through k convex glass objects meets 2k interfaces, and each object adds internal
    reflections (and TIR chains) that carry weight onward: :data:`DEPTH_PER_GLASS` = 8 per glass
    object (one object: 8, as before; the sphere in front of an absorbing capsule needs 16, where
    depth 8 leaves +2.2 % red, issue 13) and :data:`DEPTH_PER_MIRROR` per mirror, within the
    option's range 8 .. 32. Weight below ``MIN_WEIGHT`` is pruned, so a deep limit costs only
    where weight is left.

    Returns
    -------
    depth : int
    why : str
        The count, for the plan.
    """
    glass = sum(isinstance(o.material, Glass) for o in scene.objects)
    mirrors = sum(isinstance(o.material, Mirror) for o in scene.objects)
    depth = int(min(TRACE_DEPTH.high, max(8, DEPTH_PER_GLASS * glass + DEPTH_PER_MIRROR * mirrors)))
    return depth, (f"trace_depth auto = {depth}: {glass} glass object(s) x {DEPTH_PER_GLASS}"
                   + (f" + {mirrors} mirror(s) x {DEPTH_PER_MIRROR}" if mirrors else "") + ", in 8 .. 32")


def trace_depth(scene, opts) -> int:
    """The depth ``opts["trace_depth"]`` asks for (``"auto"``: :func:`auto_trace_depth`)."""
    d = opts["trace_depth"]
    return auto_trace_depth(scene)[0] if d == "auto" else int(d)
KINDS = {Glass: 0, Mirror: 1, Diffuse: 2}
MAX_MEDIA = 64
"""Glass objects a ray can be inside at once (a uvec2 bit mask of medium ranks in traced.glsl)."""


# ----------------------------------------------------------------------------- BVH (numpy)

BOX_PAD = 1e-5
"""Node boxes are widened by this fraction of the scene's extent (conservative: no hit is lost)."""
BVH_METHOD = "sah"
"""How :func:`pack_scene` builds the tree (:func:`build_bvh`'s ``method``)."""
SAH_BINS = 16
"""Candidate planes per axis of the binned SAH build."""
SAH_TRAVERSAL = 1.0
"""Cost of visiting an inner node relative to one ray-triangle test (the SAH's C_t / C_i)."""
MEDIAN_BELOW = 24
"""Levels deeper than this split at the median, so the tree stays within the traversal stack."""


def build_bvh(lo, hi, leaf_size: int = LEAF_SIZE, method: str = "sah"):
    """Bounding-volume hierarchy over boxes, built one level at a time (vectorised numpy).

    ``method="sah"`` (default): each node's split is the best of :data:`SAH_BINS` - 1 planes per
    axis by the surface area heuristic (MacDonald & Booth 1990; binned as in Wald 2007, "On fast
    construction of SAH-based bounding volume hierarchies"): cost = C_t + (N_L A_L + N_R A_R) / A,
    in triangle tests; a node becomes a leaf when it holds at most ``leaf_size`` primitives or no
    split is cheaper than testing them all (``N``), up to 4 ``leaf_size``. ``"median"``: the
    median of the centroids along their longest extent. Nodes are numbered breadth first, so the
    two children of a node are adjacent.

    Parameters
    ----------
    lo, hi : array_like, shape (N, 3)
        Each primitive's box corners, N >= 1.
    leaf_size : int, default 4
        Most primitives per leaf that is not split further for cost, >= 1.
    method : {"sah", "median"}

    Returns
    -------
    nodes_lo, nodes_hi : ndarray, shape (M, 3), float64
        Node boxes; node 0 is the root.
    first, count : ndarray, shape (M,), int64
        Leaf: primitives ``order[first:first + count]``; inner node (count 0): children
        ``first`` and ``first + 1``.
    order : ndarray, shape (N,), int64
        Primitive indices in leaf order.
    depth : int
        Levels below the root.
    """
    lo, hi = np.asarray(lo, np.float64), np.asarray(hi, np.float64)
    if lo.ndim != 2 or lo.shape[1] != 3 or lo.shape != hi.shape or len(lo) == 0:
        raise ValueError(f"build_bvh needs (N, 3) box corners with N >= 1; got {lo.shape} and {hi.shape}")
    if int(leaf_size) < 1:
        raise ValueError(f"leaf_size must be >= 1; got {leaf_size}")
    if method not in ("sah", "median"):
        raise ValueError(f"build_bvh method must be 'sah' or 'median'; got {method!r}")
    n = len(lo)
    centre = (lo + hi) / 2
    order = np.arange(n)
    starts, ends, ids = np.array([0]), np.array([n]), np.array([0])      # this level's nodes
    nodes_lo, nodes_hi = np.zeros((2 * n, 3)), np.zeros((2 * n, 3))
    first, count = np.zeros(2 * n, np.int64), np.zeros(2 * n, np.int64)
    next_id, depth = 1, 0
    while len(ids):
        c_min, c_max = _segment_reduce(centre[order], starts, ends)
        b_lo, b_hi = _segment_reduce(lo[order], starts, ends)[0], _segment_reduce(hi[order], starts, ends)[1]
        nodes_lo[ids], nodes_hi[ids] = b_lo, b_hi
        sizes = ends - starts
        split = (sizes > leaf_size) & ((c_max - c_min).max(axis=1) > 0.0)
        segment = np.repeat(np.arange(len(ids)), sizes)
        position = np.repeat(starts - np.cumsum(sizes) + sizes, sizes) + np.arange(sizes.sum())
        if method == "sah" and depth < MEDIAN_BELOW and split.any():
            left, worth = _sah_split(centre[order[position]], lo[order[position]], hi[order[position]], segment,
                                     c_min, c_max, b_lo, b_hi, sizes)
            split &= worth | (sizes > 4 * leaf_size)
            use_sah = split[segment] & worth[segment]
        else:
            left, use_sah = np.zeros(len(position), bool), np.zeros(len(position), bool)
        first[ids[~split]], count[ids[~split]] = starts[~split], sizes[~split]
        if not split.any():
            break
        depth += 1
        axis = np.argmax(c_max - c_min, axis=1)
        median_key = centre[order[position], axis[segment]]
        # SAH nodes: left side first (key 0 / 1); median nodes: by centroid along the longest axis
        key = np.where(use_sah, np.where(left, 0.0, 1.0), np.where(split[segment], median_key, 0.0))
        order[position] = order[position][np.lexsort((key, segment))]
        n_left = np.bincount(segment, weights=(use_sah & left).astype(np.float64), minlength=len(ids)).astype(np.int64)
        sah_node = np.bincount(segment, weights=use_sah.astype(np.float64), minlength=len(ids)) > 0
        mid = np.where(sah_node, starts + n_left, (starts + ends) // 2)
        s_idx = np.flatnonzero(split)
        child = next_id + 2 * np.arange(len(s_idx))
        first[ids[s_idx]] = child
        mid = mid[s_idx]
        starts = np.stack([starts[s_idx], mid], 1).ravel()
        ends = np.stack([mid, ends[s_idx]], 1).ravel()
        ids = np.stack([child, child + 1], 1).ravel()
        next_id += 2 * len(s_idx)
    return nodes_lo[:next_id], nodes_hi[:next_id], first[:next_id], count[:next_id], order, depth


def _half_area(lo, hi):
    e = np.maximum(hi - lo, 0.0)
    return e[..., 0] * e[..., 1] + e[..., 1] * e[..., 2] + e[..., 2] * e[..., 0]


def _sah_split(c, lo, hi, segment, c_min, c_max, b_lo, b_hi, sizes):
    """Binned SAH over this level's nodes. Returns, per primitive, whether it goes left of its
    node's best plane, and per node whether that plane is worth splitting at (cheaper than a leaf
    and both sides non-empty)."""
    K, B = len(sizes), SAH_BINS
    extent = np.maximum(c_max - c_min, 1e-300)
    bins = np.clip(((c - c_min[segment]) / extent[segment] * B).astype(np.int64), 0, B - 1)   # (P, 3)
    inf = np.inf
    best_cost = np.full(K, inf)
    best_axis = np.zeros(K, np.int64)
    best_bin = np.zeros(K, np.int64)
    for axis in range(3):
        cell = segment * B + bins[:, axis]
        cnt = np.bincount(cell, minlength=K * B).reshape(K, B)
        blo = np.full((K * B, 3), inf)
        bhi = np.full((K * B, 3), -inf)
        np.minimum.at(blo, cell, lo)
        np.maximum.at(bhi, cell, hi)
        blo, bhi = blo.reshape(K, B, 3), bhi.reshape(K, B, 3)
        l_lo = np.minimum.accumulate(blo, axis=1)[:, :-1]
        l_hi = np.maximum.accumulate(bhi, axis=1)[:, :-1]
        r_lo = np.minimum.accumulate(blo[:, ::-1], axis=1)[:, ::-1][:, 1:]
        r_hi = np.maximum.accumulate(bhi[:, ::-1], axis=1)[:, ::-1][:, 1:]
        n_l = np.cumsum(cnt, axis=1)[:, :-1]
        n_r = sizes[:, None] - n_l
        with np.errstate(invalid="ignore"):
            cost = n_l * _half_area(l_lo, l_hi) + n_r * _half_area(r_lo, r_hi)
        cost = np.where((n_l > 0) & (n_r > 0), cost, inf)
        k = np.argmin(cost, axis=1)
        c_best = cost[np.arange(K), k]
        better = c_best < best_cost
        best_cost = np.where(better, c_best, best_cost)
        best_axis = np.where(better, axis, best_axis)
        best_bin = np.where(better, k, best_bin)
    area = np.maximum(_half_area(b_lo, b_hi), 1e-300)
    worth = np.isfinite(best_cost) & (SAH_TRAVERSAL + best_cost / area < sizes)
    left = bins[np.arange(len(c)), best_axis[segment]] <= best_bin[segment]
    return left, worth


def _segment_reduce(a, starts, ends):
    """Per segment [starts[k], ends[k]) of the rows of ``a``: (min, max), each (K, 3)."""
    cuts = np.stack([starts, ends], 1).ravel()
    padded = np.vstack([a, a[-1:]])                      # reduceat needs every index < len
    return np.minimum.reduceat(padded, cuts)[::2], np.maximum.reduceat(padded, cuts)[::2]


def scene_triangles(scene, meshes):
    """World-space triangles of every object, oriented outward, with vertex normals.

    Parameters
    ----------
    scene : Scene
    meshes : list of trimesh.Trimesh
        Each object's mesh as drawn (``GpuMesh.shaded``), object space.

    Returns
    -------
    p : ndarray, (T, 3, 3) float64
        Corners; ``cross(p1 - p0, p2 - p0)`` points out of the object.
    n : ndarray, (T, 3, 3) float64
        Unit world vertex normals at the corners.
    obj : ndarray, (T,) int64
        Object index of each triangle.
    """
    ps, ns, os_ = [], [], []
    for k, (o, m) in enumerate(zip(scene.objects, meshes)):
        M = o.transform
        v = np.asarray(m.vertices, np.float64) @ M[:3, :3].T + M[:3, 3]
        vn = np.asarray(m.vertex_normals, np.float64) @ np.linalg.inv(M[:3, :3])
        vn /= np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-300)
        f = np.asarray(m.faces, np.int64)
        if np.linalg.det(M[:3, :3]) < 0:       # a mirroring transform turns the winding inside out
            f = f[:, [0, 2, 1]]
        ps.append(v[f])
        ns.append(vn[f])
        os_.append(np.full(len(f), k))
    return np.concatenate(ps), np.concatenate(ns), np.concatenate(os_)


QUANT = 65535
"""Steps of the 16-bit grid in the root box that inner-node boxes are stored on (bvh.glsl)."""
COUNT_BITS = 5
"""Low bits of a child word holding a leaf's triangle count (at most 4 * leaf_size = 16 < 32)."""


def pack_scene(p, n, obj, leaf_size: int = LEAF_SIZE):
    """The node and triangle buffers of ``shaders/multiple_refraction/bvh.glsl`` (its header says the layout).

    Returns
    -------
    nodes : ndarray, (P, 8) uint32
        Record 0 the root (box as float32 bits, its child word), record k > 0 the two children of
        the inner node whose first child is node 2k - 1 (boxes on the 16-bit grid, child words).
    tris : ndarray, (3T, 8) uint32
        Per triangle p0, e1, e2, object row, n0, n1, n2 (float32 bits but the row).
    stats : dict
        ``triangles``, ``nodes``, ``depth``.
    """
    lo, hi, first, count, order, depth = build_bvh(p.min(1), p.max(1), leaf_size, BVH_METHOD)
    if depth + 2 > BVH_STACK:
        raise ValueError(f"the scene's BVH is {depth} levels deep; the GLSL traversal stack holds {BVH_STACK}")
    if count.max() >= 1 << COUNT_BITS or len(p) >= 1 << (32 - COUNT_BITS):
        raise ValueError(f"the BVH packs at most {(1 << COUNT_BITS) - 1} triangles a leaf and "
                         f"{1 << (32 - COUNT_BITS)} in all; got {count.max()} and {len(p)}")
    # the root box widened by BOX_PAD of the scene's extent (a ray along a flat scene's plane stays
    # inside its slab), the grid's frame; each node box rounded outward on it, one step wider a side
    pad = BOX_PAD * max(float(np.max(hi[0] - lo[0])), 1e-30)
    root_lo, root_hi = (lo[0] - pad).astype(np.float32), (hi[0] + pad).astype(np.float32)
    size = (root_hi.astype(np.float64) - root_lo) / QUANT
    qlo = np.clip(np.floor((lo - root_lo) / size) - 1, 0, QUANT).astype(np.uint32)
    qhi = np.clip(np.ceil((hi - root_lo) / size) + 1, 0, QUANT).astype(np.uint32)
    word = (first.astype(np.uint32) << COUNT_BITS) | count.astype(np.uint32)
    child = np.stack([qlo[:, 0] | qlo[:, 1] << 16, qlo[:, 2] | qhi[:, 0] << 16, qhi[:, 1] | qhi[:, 2] << 16, word], 1)
    nodes = np.zeros((1 + (len(lo) - 1) // 2, 8), np.uint32)
    nodes[0, :3] = root_lo.view(np.uint32)
    nodes[0, 3:6] = root_hi.view(np.uint32)
    nodes[0, 6] = word[0]
    if len(lo) > 1:                      # nodes 1, 2, ... in pairs (breadth first: siblings adjacent)
        nodes[1:, :4], nodes[1:, 4:] = child[1::2], child[2::2]
    p, n, obj = p[order], n[order], obj[order]
    tris = np.zeros((len(p), 24), np.float32)
    tris[:, 0:3] = p[:, 0]
    tris[:, 3:6] = p[:, 1] - p[:, 0]
    tris[:, 6:9] = p[:, 2] - p[:, 0]
    tris[:, 9] = obj.astype(np.int32).view(np.float32)
    tris[:, 10:19] = n.reshape(-1, 9)
    return nodes, tris.view(np.uint32).reshape(-1, 8), {"triangles": len(p), "nodes": len(lo), "depth": depth}


def unpack_boxes(nodes) -> tuple:
    """The boxes :func:`pack_scene` stores, decoded as bvh.glsl decodes them (float64).

    Returns
    -------
    lo, hi : ndarray, (M, 3)
        Node m's box (m = 0 the root, then nodes 1, 2, ... as :func:`build_bvh` numbers them).
    ref, count : ndarray, (M,) int64
        Its child word's fields.
    """
    nodes = np.asarray(nodes, np.uint32)
    root_lo, root_hi = nodes[0, :3].view(np.float32).astype(np.float64), nodes[0, 3:6].view(np.float32).astype(np.float64)
    size = (root_hi - root_lo) / QUANT
    child = nodes[1:].reshape(-1, 4)
    q = np.stack([child[:, 0] & 0xFFFF, child[:, 0] >> 16, child[:, 1] & 0xFFFF,
                  child[:, 1] >> 16, child[:, 2] & 0xFFFF, child[:, 2] >> 16], 1).astype(np.float64)
    lo = np.vstack([root_lo, root_lo + q[:, :3] * size])
    hi = np.vstack([root_hi, root_lo + q[:, 3:] * size])
    word = np.concatenate([nodes[0, 6:7], child[:, 3]]).astype(np.int64)
    return lo, hi, word >> COUNT_BITS, word & ((1 << COUNT_BITS) - 1)


def bvh_buffers(ctx, nodes, tris, what: str, hint: str) -> dict:
    """The buffers bvh.glsl reads (bind them with :func:`bind_bvh`), from :func:`pack_scene`'s
    ``nodes`` and ``tris``; a LimitError names ``what`` and ``hint`` where one is too big."""
    from .. import context
    for part, a in (("BVH nodes", nodes), ("triangles", tris)):
        context.check_limit(ctx, "GL_MAX_SHADER_STORAGE_BLOCK_SIZE", a.nbytes, f"{what} ({part})", hint)
    return {"nodes": ctx.buffer(nodes.tobytes()), "triangles": ctx.buffer(tris.tobytes())}


def bind_bvh(bufs: dict) -> None:
    """Bind :func:`bvh_buffers` at :data:`BINDINGS`."""
    bufs["nodes"].bind_to_storage_buffer(BINDINGS["nodes"])
    bufs["triangles"].bind_to_storage_buffer(BINDINGS["triangles"])


def medium_ranks(scene) -> dict:
    """Each Glass object's medium rank (nested dielectrics by priority, Schmidt & Budge 2002):
    nesting depth first (an object inside another outranks it), then the object's index.

    Returns
    -------
    dict
        object index -> rank in 0 .. 63 (opaque objects have none).

    Raises
    ------
    ValueError
        More than 64 Glass objects (a ray's media are a 64-bit mask in traced.glsl).
    """
    glass = [k for k, o in enumerate(scene.objects) if isinstance(o.material, Glass)]
    if len(glass) > MAX_MEDIA:
        raise ValueError(f"the traced mode tracks at most {MAX_MEDIA} glass media per ray; the scene has "
                         f"{len(glass)} Glass objects: merge some into one mesh")

    def depth(k):
        n, c = 0, scene.container(k)
        while c is not None:
            n, c = n + 1, scene.container(c)
        return n
    return {k: r for r, k in enumerate(sorted(glass, key=lambda k: (depth(k), k)))}


def outside_media(scene, index) -> tuple:
    """The uvec2 rank mask of the media around object ``index`` (its containers, transitively)."""
    ranks, mask, c = medium_ranks(scene), 0, scene.container(index)
    while c is not None:
        mask |= 1 << ranks[c] if c in ranks else 0
        c = scene.container(c)
    return mask & 0xFFFFFFFF, mask >> 32


def object_table(scene) -> np.ndarray:
    """(2K, 4) float32 rows per object k: (ior at the d line, kind, index of the medium around it,
    medium rank or -1), (sigma or colour, the row of the object of rank k); integers as float bits.
    A diffuse object has no index: its x holds the checker's second albedo (8 bits per channel in
    the float's bits) and its z the checker's cell (0: none)."""
    rows = np.zeros((len(scene.objects), 2, 4), np.float32)
    ranks = medium_ranks(scene)
    rank_bits = np.full(len(scene.objects), -1, np.int32)
    row_of_rank = np.zeros(len(scene.objects), np.int32)
    for k, r in ranks.items():
        rank_bits[k], row_of_rank[r] = r, k
    for k, o in enumerate(scene.objects):
        m = o.material
        kind = next((v for cls, v in KINDS.items() if isinstance(m, cls)), None)
        if kind is None:
            raise ValueError(f"the traced mode cannot trace object {k}'s material {type(m).__name__}")
        rows[k, 0, :3] = (m.ior_d if kind == 0 else 1.0, kind, scene.outside_ior(k))
        rows[k, 1, :3] = m.sigma() if kind == 0 else m.color
        if isinstance(m, Diffuse):      # the checker (passes/envmap_irradiance.py, multiple_refraction/trace_opaque.glsl)
            from .envmap_irradiance import packed_checker   # an opaque object has no index: its x and z hold it
            rows[k, 0, 0] = packed_checker(m)
            rows[k, 0, 2] = m.checker_size if m.checker is not None else 0.0
    rows[:, 0, 3] = rank_bits.view(np.float32)
    rows[:, 1, 3] = row_of_rank.view(np.float32)
    return rows.reshape(-1, 4)


def absorbs(scene) -> bool:
    """Whether a glass object of ``scene`` absorbs (``TRACE_ABSORBS``: without it the tracer has no
    absorption code and ends a ray at the depth limit in the environment untraced, which is exact
    when no segment absorbs)."""
    return any(isinstance(o.material, Glass) and bool(np.any(o.material.sigma() > 0)) for o in scene.objects)


def scene_size(scene) -> float:
    lo, hi = scene.bounds()
    return float(np.linalg.norm(hi - lo)) or 1.0


# ----------------------------------------------------------------------------- the effect

@register_effect
class TracedEffect(Effect):
    """Ray-traced refraction and reflection through the scene's triangles (the ground truth)."""
    name = "traced"
    order = 40
    options = (TRACE_DEPTH, TRACE_PRUNE)

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass) and opts["refraction"] == "traced"

    def defines(self, scene, index, obj, opts):
        return {"TRACE_DEPTH": trace_depth(scene, opts), "TRACE_STACK": TRACE_STACK,
                "TRACE_MIN_WEIGHT": MIN_WEIGHT, "TRACE_BVH_STACK": BVH_STACK,
                "TRACE_PRUNE": opts["trace_prune"] or None, "TRACE_ABSORBS": absorbs(scene) or None,
                # what the scene does not have costs nothing: the tracer compiles in only its kinds
                "TRACE_HAS_DIFFUSE": any(isinstance(o.material, Diffuse) for o in scene.objects) or None,
                "TRACE_HAS_MIRROR": any(isinstance(o.material, Mirror) for o in scene.objects) or None}

    def params(self, scene, index, obj, opts):
        # the tracer sees every surface behind the nearest: shade the nearest fragment alone
        return {"u_trace_self": index, "u_trace_epsilon": EPSILON * scene_size(scene),
                "u_trace_outside": outside_media(scene, index), **nearest_only(scene, index, self_hiding=True)}

    def object_passes(self, scene, index, obj, opts):
        n = sum(len(o.mesh.faces) for o in scene.objects)
        depth = (auto_trace_depth(scene)[1] if opts["trace_depth"] == "auto"
                 else f"trace_depth = {opts['trace_depth']}")
        return [Pass(f"trace-scene[{index}]", "trace-scene",
                     f"bind the scene's {n} triangles and their BVH (storage buffers) for object {index}'s tracer "
                     f"({depth})", object=index, writes=("trace-scene",))]


def _geometry_key(scene):
    return ("trace-scene",) + tuple((id(o.mesh), len(o.mesh.faces), o.transform.tobytes()) for o in scene.objects)


def scene_buffers(frame):
    """The node and triangle buffers of ``frame``'s scene, built once per geometry (cached)."""
    def build():
        meshes = [frame.mesh(i).shaded for i in range(len(frame.scene.objects))]
        nodes, tris, stats = pack_scene(*scene_triangles(frame.scene, meshes))
        what = f"the traced reference's BVH of the scene's {sum(len(m.faces) for m in meshes)} triangles"
        return {**bvh_buffers(frame.ctx, nodes, tris, what, "use fewer or coarser meshes with refraction='traced'"),
                "stats": stats}
    return frame.cache.get(_geometry_key(frame.scene), build)


@executor("trace-scene")
def run_trace_scene(frame, p):
    bufs = scene_buffers(frame)
    table = frame.cache.get(("trace-objects", len(frame.scene.objects)),
                            lambda: frame.ctx.buffer(reserve=max(1, len(frame.scene.objects)) * 32))
    table.write(object_table(frame.scene).tobytes())
    bind_bvh(bufs)
    table.bind_to_storage_buffer(BINDINGS["objects"])
    frame.res["trace-scene"] = bufs
