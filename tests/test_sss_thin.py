"""sss_path="normal" and "shorter": the depth map's path through thin parts, against the random walk (issue 16).

- the probe of each path on the sphere (diameter 2) and the torus (tube diameter 0.6): the body's thickness along
  the inward normal, and the shorter of it and the traced chord;
- each rung's energy within 25 % per channel of sss="traced" on the scene where it holds: "normal" (a slab as
  thick as the part) on the wax sphere, "shorter" on the back-lit torus. Neither holds on both (glfx bench sss
  sss-torus: "normal" 1.06/0.90/1.10 and 1.09/0.87/0.61, "shorter" 1.51/1.34/1.43 and 1.17/0.98/0.77).
"""
import numpy as np
import pytest

from glfx import metrics
from glfx.ladders.sss import ladder_scene, torus_scene
from glfx.passes.sss import light_path_map
from glfx.renderer import render

W = 32


def test_normal_path_is_the_body_thickness(gl):
    s = light_path_map(ladder_scene(subdivisions=3), 0, W, W, sss_path="normal")
    inner = s["mask"] & (np.linalg.norm(s["position"][..., :2], axis=-1) < 0.9)
    assert inner.sum() > 300
    np.testing.assert_allclose(s["path"][inner], 2.0, atol=0.02)        # the icosphere's diameter, less its sag
    t = light_path_map(torus_scene(segments=48, rings=24), 0, W, W, sss_path="normal")
    assert t["mask"].sum() > 200
    assert np.percentile(t["path"][t["mask"]], 5) > 0.57 and t["path"][t["mask"]].max() < 0.61   # the tube: 0.6


def test_shorter_path_is_the_minimum_of_chord_and_thickness(gl):
    sc = torus_scene(segments=48, rings=24)
    paths = {p: light_path_map(sc, 0, W, W, sss_path=p)["path"] for p in ("traced", "normal", "shorter")}
    want = np.where(paths["traced"] > 0, np.minimum(paths["traced"], paths["normal"]), 0.0)
    np.testing.assert_allclose(paths["shorter"], want, atol=1e-5)
    assert (paths["traced"] > paths["normal"] + 0.1).sum() > 20      # the light runs along the tube somewhere


@pytest.mark.parametrize("which,path", [("sphere", "normal"), ("torus", "shorter")])
def test_thin_path_energy_within_a_quarter_of_the_walk(gl, which, path):
    sc = ladder_scene(subdivisions=3) if which == "sphere" else torus_scene(segments=48, rings=24)
    ref = render(sc, W, W, sss="traced", sss_samples=8)
    img = render(sc, W, W, sss="depth-map", sss_attenuation="slab", sss_path=path)
    e = metrics.energy_ratio(img, ref)
    assert np.all(np.abs(e - 1.0) <= 0.25), e        # measured 1.08/0.95/1.16 (sphere), 1.20/1.01/0.80 (torus)
