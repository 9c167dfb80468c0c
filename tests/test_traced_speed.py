"""What makes ``refraction="traced"`` fast stays exact, or within its stated bound (issue 15 item 2).

The binned SAH BVH partitions the triangles and costs less than median splits; path-weight pruning
(``trace_prune``) conserves energy and errs by at most ``trace_prune * max radiance`` per pixel.
Speed itself is shown by ``glfx bench`` (and the figures in the commit messages), not timed here.
"""
import numpy as np
import pytest

import glfx
from glfx import envmap, meshes
from glfx.passes.multiple_refraction_traced import build_bvh


def _sah_cost(lo, hi, count):
    e = hi - lo
    a = e[:, 0] * e[:, 1] + e[:, 1] * e[:, 2] + e[:, 2] * e[:, 0]
    leaf = count > 0
    return (a[~leaf].sum() + (a[leaf] * count[leaf]).sum()) / a[0]


def test_sah_tree_partitions_and_beats_median_splits():
    tri = meshes.torus().triangles
    lo, hi = tri.min(1), tri.max(1)
    got = {}
    for method in ("sah", "median"):
        nlo, nhi, first, count, order, depth = build_bvh(lo, hi, leaf_size=4, method=method)
        assert sorted(order.tolist()) == list(range(len(tri)))
        leaf = count > 0
        for k in np.flatnonzero(leaf):                     # every leaf box holds its triangles
            idx = order[first[k]:first[k] + count[k]]
            assert np.all(lo[idx] >= nlo[k] - 1e-12) and np.all(hi[idx] <= nhi[k] + 1e-12)
        inner = np.flatnonzero(~leaf)                      # children inside their parent
        for c in (first[inner], first[inner] + 1):
            assert np.all(nlo[c] >= nlo[inner] - 1e-12) and np.all(nhi[c] <= nhi[inner] + 1e-12)
        assert count[leaf].max() <= 16 and depth + 2 <= 32
        got[method] = _sah_cost(nlo, nhi, count)
    assert got["sah"] < 0.95 * got["median"], got         # measured 33.8 vs 42.4 (knot: 42.9 vs 53.4)
    with pytest.raises(ValueError, match="method"):
        build_bvh(lo, hi, method="octree")


def _torus_scene(env):
    return glfx.Scene(camera=glfx.Camera(eye=(0.0, 1.5, 3.5), fov_y=35.0), environment=glfx.Environment.procedural(env),
                      objects=[glfx.Object(meshes.torus(), glfx.Glass(1.5))])


OPTS = dict(refraction="traced", envmap="procedural", trace_depth=6)


def test_pruning_is_within_its_bound_and_conserves_energy(gl):
    prune = 0.05
    white = glfx.render(_torus_scene("white"), 40, 40, trace_prune=prune, **OPTS)
    assert np.abs(white - 1.0).max() < 2e-3                # measured 1.8e-7: pruned weight goes on to the sky
    exact = glfx.render(_torus_scene("studio"), 40, 40, **OPTS)
    pruned = glfx.render(_torus_scene("studio"), 40, 40, trace_prune=prune, **OPTS)
    rng = np.random.default_rng(1)
    d = rng.normal(size=(200000, 3))
    env_max = float(envmap.env_studio(d / np.linalg.norm(d, axis=1, keepdims=True)).max())
    err = np.abs(pruned - exact).max(-1)
    assert err.max() <= prune * env_max + 1e-4, (err.max(), prune * env_max)   # measured 0.10 <= 2.58 (the sun)
    assert (err > 1e-4).sum() > 20                         # something was pruned (measured 462 pixels)


def test_pruning_is_off_by_default():
    plan = glfx.plan(_torus_scene("studio"), refraction="traced")
    assert "TRACE_PRUNE" not in plan.find("surface")[0].defines
    assert glfx.plan(_torus_scene("studio"), refraction="traced", trace_prune=0.1).find(
        "surface")[0].defines["TRACE_PRUNE"] == 0.1
    with pytest.raises(ValueError, match="trace_prune"):
        glfx.plan(_torus_scene("studio"), refraction="traced", trace_prune=0.9)
