"""sss_attenuation="walk": the depth map's slab law tabulated by the float64 random walk (issue 16).

- the table (glfx.reference.sss.slab_walk_table, one batch for every channel and thickness) against the same walk
  run alone for one slab (glfx.reference.sss.slab_radiance, another seed, 5x the photons), band by band;
- the plan shows the table as a pass and says why; bad table arguments get a clear error;
- the rung "normal thickness, walk table" holds its energy within 25 % per channel of sss="traced" on the wax sphere
  and on the back-lit torus (glfx bench sss sss-torus, 128x128 against 32 paths: 1.07/0.91/1.10 and 1.22/1.02/0.81;
  red on the torus is the thinnest margin: its diffusion length 1/sigma_tr = 1.05 exceeds the tube's radius 0.3, and
  the infinite slab leaves its light where it entered instead of spreading it round the tube).
"""
import numpy as np
import pytest

from glfx import metrics, optics
from glfx.ladders.sss import ladder_scene, torus_scene
from glfx.materials import Translucent
from glfx.passes import sss as sss_pass
from glfx.planner import plan
from glfx.reference.sss import slab_radiance, slab_walk_table
from glfx.renderer import render


def test_batched_table_matches_the_single_slab_walk():
    m = Translucent(g=0.5, sigma_s=12.0)
    s_max = np.array([1.2, 1.2, 1.2])
    t = slab_walk_table(m.sigma_a, m.sigma_s, m.g, m.ior, s_max, rows=5, bands=3, n_paths=4000, seed=1)
    assert t.shape == (5, 3, 3) and np.all(t[0] == 0.0)       # s = 0 passes no scattered light
    s = 1.2 * (2 / 4) ** 2                                    # row 2: 0.3
    edges = np.sqrt(np.linspace(0.0, 1.0, 4))
    r0 = optics.fresnel_r0(1.0, m.ior)
    for c in range(3):
        r = slab_radiance(m.sigma_a[c], m.sigma_s[c], m.g, m.ior, thickness=s, mu_edges=edges, n_paths=20000,
                          seed=7)
        ballistic = (1.0 - r0) ** 2 * np.exp(-m.sigma_t[c] * s)    # unscattered, along the normal: not in the table
        want = np.pi * r["transmitted"] - np.array([0.0, 0.0, 3 * ballistic])
        np.testing.assert_allclose(t[2, :, c], want, rtol=0.15)    # a band of 4000 photons: ~5 % noise
        np.testing.assert_allclose(t[2, :, c].mean(), r["T"] - ballistic, rtol=0.05)   # the total: ~2 %
    assert np.all(np.diff(t[2:].mean(axis=1), axis=0) < 0)   # beyond a few mean free paths thicker slabs pass less


def test_plan_shows_the_table_and_why():
    p = plan(torus_scene(), sss="depth-map", sss_attenuation="walk", sss_path="normal")
    (table,) = p.find("slab-table")
    assert "random walk" in table.reason and "diffusion" in table.reason
    (surf,) = p.find("surface")
    assert surf.params["textures"]["u_slab_table"] == table.writes[0]
    assert surf.defines["SSS_SLAB_ROWS"] == sss_pass.SLAB_TABLE_ROWS


@pytest.mark.parametrize("kw,match", [({"s_max": (1.0, 0.0, 1.0)}, "s_max"), ({"rows": 1}, "rows >= 2"),
                                      ({"sigma_a": (-1.0, 0.1, 0.1)}, "sigma_a")])
def test_bad_table_arguments_are_refused(kw, match):
    args = {"sigma_a": (0.05, 0.2, 0.6), "sigma_s": (8.0, 8.0, 8.0), "g": 0.0, "eta": 1.3, "s_max": (1.0, 1.0, 1.0)}
    with pytest.raises(ValueError, match=match):
        slab_walk_table(**{**args, **kw})


@pytest.mark.parametrize("which,width", [("sphere", 32), ("torus", 48)])
def test_walk_table_energy_within_a_quarter_of_the_walk(gl, which, width):
    sc = ladder_scene(subdivisions=3) if which == "sphere" else torus_scene()
    ref = render(sc, width, width, sss="traced", sss_samples=8)
    img = render(sc, width, width, sss="depth-map", sss_attenuation="walk", sss_path="normal")
    e = metrics.energy_ratio(img, ref)
    assert np.all(np.abs(e - 1.0) <= 0.25), e   # measured 1.10/0.95/1.16 (sphere, 32 px), 1.24/1.03/0.82 (torus, 48 px)
    slab = metrics.energy_ratio(render(sc, width, width, sss="depth-map", sss_attenuation="slab", sss_path="normal"), ref)
    if which == "torus":
        assert e[2] > slab[2] + 0.1, (e, slab)     # the walk passes more blue through the tube than diffusion (0.64)


def test_exit_cosine_fit_keeps_linear_rows_and_band_means():
    rng = np.random.default_rng(3)
    e = np.sqrt(np.arange(7) / 6)
    x = 2 / 3 * (e[1:] ** 3 - e[:-1] ** 3) / (e[1:] ** 2 - e[:-1] ** 2)
    a, b = rng.uniform(0.1, 0.5, (4, 1, 3)), rng.uniform(0.0, 0.3, (4, 1, 3))
    linear = a + b * x[None, :, None]
    np.testing.assert_allclose(sss_pass.smooth_exit_cosine(linear), linear, atol=1e-12)
    noisy = linear * rng.uniform(0.9, 1.1, linear.shape)
    fit = sss_pass.smooth_exit_cosine(noisy)
    np.testing.assert_allclose(fit.mean(axis=1), noisy.mean(axis=1), atol=1e-12)   # a least-squares line: same mean
    assert np.abs(fit - linear).max() < np.abs(noisy - linear).max()
