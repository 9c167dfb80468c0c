"""Render basics. Object transforms: a mirroring transform (negative determinant) reverses triangle winding,
which must not flip what gl_FrontFacing means to any refraction mode."""
import numpy as np
import pytest

import glfx
from glfx import meshes, metrics


def _render(transform, mode):
    scene = glfx.Scene(camera=glfx.Camera(eye=(0, 0, 4)),
                       objects=[glfx.Object(meshes.sphere(1.0, 3), glfx.Glass(1.5), transform=transform)])
    return glfx.render(scene, 64, 64, refraction=mode)


@pytest.mark.parametrize("mode", ["single", "two-interface", "traced"])
def test_mirrored_sphere_renders_like_the_unmirrored_one(gl, mode):
    # a sphere mirrored in x is the same sphere; measured SSIM 1.0000, max |diff| <= 3e-4
    plain = _render(None, mode)
    mirrored = _render(np.diag([-1.0, 1.0, 1.0, 1.0]), mode)
    assert metrics.ssim(mirrored, plain) > 0.999
    assert metrics.max_abs(mirrored, plain) < 2e-3


def test_translation_moves_the_object(gl):
    t = np.eye(4)
    t[0, 3] = 0.8
    a, b = _render(None, "single"), _render(t, "single")
    # the shifted sphere's silhouette centre moves right in the image
    def centre(img):
        bg = _render_background()
        mask = np.abs(img - bg).sum(-1) > 1e-3
        return np.argwhere(mask)[:, 1].mean()
    assert centre(b) > centre(a) + 5


def _render_background():
    return glfx.render(glfx.Scene(camera=glfx.Camera(eye=(0, 0, 4))), 64, 64)


def test_an_entirely_black_render_is_not_silent(gl):
    scene = glfx.Scene(camera=glfx.Camera(eye=(0, 0, 4)),
                       environment=glfx.Environment.latlong(np.zeros((8, 16, 3), np.float32)))
    with pytest.warns(RuntimeWarning, match="entirely black.*environment is black"):
        img = glfx.render(scene, 16, 16)
    assert not img.any()


def test_run_reads_resources_and_runs_only_the_passes_they_need(gl):
    """Renderer.run is the one way a plan runs: it returns the resources asked for (row 0 at the top)
    and runs only the passes that produce them."""
    from glfx.renderer import Renderer
    scene = glfx.scenes.builtin("wine_glass")
    plan = glfx.plan(scene, thickness="peel", peel_layers=3)
    r = Renderer()
    out = r.run(plan, 40, 32, read=["thickness[0]", "thickness-layers[0]"])
    assert out["thickness[0]"].shape == (32, 40, 2) and out["thickness-layers[0]"].shape == (3, 32, 40, 1)
    assert out["thickness[0]"][..., 0].max() > 0.1
    assert "color" not in r.last_frame.res                     # no background, no surface pass ran
    full = r.run(plan, 40, 32)                                  # default: the colour target
    assert full["color"].shape == (32, 40, 4) and "thickness[0]" in r.last_frame.res
    np.testing.assert_array_equal(full["color"][..., :3], r.render(scene, 40, 32, thickness="peel", peel_layers=3))
    with pytest.raises(glfx.GlfxError, match="no resource 'caustics\\[0\\]'"):
        r.run(plan, 8, 8, read="caustics[0]")
    with pytest.raises(ValueError, match="width"):
        r.run(plan, 0, 8)
