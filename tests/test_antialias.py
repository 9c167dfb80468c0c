"""samples=N anti-aliasing (CONVENTIONS.md: samples per pixel, box-filtered): supersampling with a
rotated-grid sub-pixel jitter of every pass, averaged in linear radiance."""
import numpy as np
import pytest

import glfx
from glfx import scenes
from glfx.passes import antialias

W = 32


def _box_reference(scene, **options):
    """A more exact image: 4x the resolution with 16 samples each, box-filtered down (256 per pixel)."""
    hi = glfx.render(scene, 4 * W, 4 * W, samples=16, **options)
    return hi.reshape(W, 4, W, 4, 3).mean(axis=(1, 3))


def _edges(img, thresh=0.02):
    """Pixels whose 4-neighbourhood varies: where aliasing lives."""
    g = np.zeros(img.shape[:2], bool)
    d0 = np.abs(np.diff(img, axis=0)).max(-1) > thresh
    d1 = np.abs(np.diff(img, axis=1)).max(-1) > thresh
    g[1:] |= d0
    g[:-1] |= d0
    g[:, 1:] |= d1
    g[:, :-1] |= d1
    return g


def test_samples_one_is_bit_identical_to_no_option():
    s = scenes.builtin("sphere")
    assert np.array_equal(glfx.render(s, W, W), glfx.render(s, W, W, samples=1))


@pytest.mark.parametrize("options", [{}, {"refraction": "two-interface"}])
def test_edges_get_smoother_monotonically(options):
    """Error at the silhouette against a box-filtered 256-sample reference falls 1 -> 4 -> 16. The
    environment is evaluated exactly (a map's mip level follows the pixel size, which would make
    the high-resolution reference blur less than the image it measures)."""
    options = {"envmap": "procedural", **options}
    s = scenes.builtin("sphere")
    ref = _box_reference(s, **options)
    imgs = {n: glfx.render(s, W, W, samples=n, **options) for n in (1, 4, 16)}
    edge = _edges(imgs[1])
    assert edge.sum() > 40, "the sphere's silhouette must be in view"
    err = {n: float(np.sqrt(np.mean((im[edge] - ref[edge]) ** 2))) for n, im in imgs.items()}
    assert err[1] > 1.5 * err[4] > 1.5 * 1.3 * err[16], err
    assert err[1] > 0.01, err   # the one-sample image really aliases


def test_flat_interior_unchanged_and_edge_blended():
    """A two-colour environment (a step at the horizon): far from the step every sample sees one
    colour, so samples=16 equals samples=1 there; at the step it blends."""
    env = np.zeros((32, 64, 3), np.float32)
    env[:16] = (0.2, 0.4, 0.8)
    env[16:] = (0.9, 0.5, 0.1)
    scene = glfx.Scene(camera=glfx.Camera(eye=(0, 0, 0), target=(0, 0, -1), up=(0, 1, 0), fov_y=40.0),
                       environment=glfx.Environment.latlong(env), objects=[])
    one = glfx.render(scene, W, W, samples=1)
    many = glfx.render(scene, W, W, samples=16)
    flat = ~_edges(one, 1e-6)
    flat[W // 2 - 4:W // 2 + 4] = False     # the step's rows and their neighbours
    assert flat.sum() > W * W // 2
    np.testing.assert_allclose(many[flat], one[flat], atol=1e-6)
    assert np.abs(many - one).max() > 1e-3, "the horizon's step must blend"


def test_patterns_are_box_filter_offsets():
    for n, pat in antialias.PATTERNS.items():
        o = antialias.offsets(n)
        assert o.shape == (n, 2) and np.all(o >= -0.5) and np.all(o < 0.5)
        assert len(set(map(tuple, pat))) == n
        if n > 1:   # rotated grid: every sample on its own row and column
            assert len(set(o[:, 0])) == n and len(set(o[:, 1])) == n
        assert np.allclose(o.mean(0), 0.0, atol=1 / 16 + 1e-12)


@pytest.mark.parametrize("bad", [3, 0, "4", 4.0, True, -1, None])
def test_bad_samples_get_a_clear_error(bad):
    with pytest.raises(ValueError, match="samples"):
        glfx.plan(scenes.builtin("sphere"), samples=bad)


def test_plan_mentions_samples():
    text = glfx.plan(scenes.builtin("sphere"), samples=4).explain()
    assert "samples=4" in text and "4 times" in text
    assert "samples" not in " ".join(glfx.plan(scenes.builtin("sphere")).notes)
