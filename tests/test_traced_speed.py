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


def test_packed_boxes_hold_the_tree_and_stay_within_a_step():
    """pack_scene stores inner boxes on a 16-bit grid of the root box, rounded outward: each decoded
    box (as bvh.glsl decodes it) holds the float64 box build_bvh made, and is at most three grid
    steps wider a side; the child words give back each node's first and count."""
    from glfx.passes.multiple_refraction_traced import BOX_PAD, QUANT, pack_scene, unpack_boxes
    p = glfx.scenes.knot(triangles=4800).objects[0].mesh.triangles
    lo, hi, first, count, order, depth = build_bvh(p.min(1), p.max(1), leaf_size=4)
    nodes, tris, stats = pack_scene(p, np.zeros_like(p), np.zeros(len(p), np.int64))
    assert nodes.shape == (1 + (len(lo) - 1) // 2, 8) and tris.shape == (3 * len(p), 8)
    qlo, qhi, ref, cnt = unpack_boxes(nodes)
    assert len(qlo) == len(lo) and np.array_equal(ref, first) and np.array_equal(cnt, count)
    step = (qhi[0] - qlo[0]) / QUANT
    assert np.all(qlo <= lo) and np.all(qhi >= hi)                 # conservative: no hit is lost
    pad = BOX_PAD * np.max(hi[0] - lo[0])
    assert np.all(lo - qlo <= 3 * step + pad) and np.all(qhi - hi <= 3 * step + pad)
    f = tris.view(np.float32).reshape(len(p), 24)                   # p0, e1, e2 of the leaf order
    np.testing.assert_allclose(f[:, 0:3], p[order, 0], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(f[:, 6:9], p[order, 2] - p[order, 0], rtol=1e-6, atol=1e-6)


def test_untraced_rays_at_the_depth_limit_leave_the_image(gl, monkeypatch):
    """Without absorption a ray at the depth limit is not traced (it ends in the environment
    whatever it meets); tracing it anyway (TRACE_ABSORBS) gives the same image, and the surface
    pass shading only the nearest fragment (back faces culled, a depth pre-pass) does too."""
    from glfx.passes import multiple_refraction_traced as T
    from glfx.passes import surface
    scene = glfx.scenes.knot(triangles=4800)
    opts = dict(refraction="traced", envmap="procedural", trace_depth=3)
    defines = glfx.plan(scene, **opts).find("surface")[0].defines
    assert "TRACE_ABSORBS" not in defines and T.absorbs(glfx.scenes.builtin("knot_absorbing"))
    params = glfx.plan(scene, **opts).find("surface")[0].params
    assert params["cull_back"] and params["depth_prepass"]
    fast = glfx.render(scene, 96, 72, **opts)
    monkeypatch.setattr(T, "absorbs", lambda s: True)
    traced = glfx.render(scene, 96, 72, **opts)
    monkeypatch.setattr(surface, "DEPTH_PREPASS", False)
    monkeypatch.setattr(surface, "CULL_BACK", False)
    every = glfx.render(scene, 96, 72, **opts)
    assert fast.std() > 0.05
    np.testing.assert_array_equal(fast, traced)
    assert np.mean(np.abs(fast - every).max(-1) > 1e-4) < 0.002      # equal but where two fragments tie in depth
