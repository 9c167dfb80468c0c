"""glfx's rasterised depth and normals against pyrender's OffscreenRenderer (an outside renderer).

pyrender draws into a 4x multisampled framebuffer: its colours (here: world normals encoded as
vertex colours, drawn unlit) are averaged over 4 samples around the pixel centre, but its depth
is ONE of those samples (a depth blit cannot average), up to about 0.4 px from the centre. So
depth is compared within the change of depth over 0.6 px (from glfx's own depth gradient) plus
a small float margin; normals within 8-bit quantisation and curvature. Measured at 128x96:
depth excess over the gradient allowance <= 8e-4 (sphere 7e-5), normal error <= 0.022 on smooth
surfaces. Only interior pixels are compared: silhouettes and creases differ by MSAA coverage.
"""
import numpy as np
import pytest
import scipy.ndimage as ndi

import glfx
from glfx import scenes
from glfx.compat_pyrender import render_depth_normals
from glfx.passes.gbuffer import render_gbuffer
from glfx.renderer import GpuMesh, default_renderer

W, H = 128, 96


def shaded_mesh(obj):
    """The mesh exactly as glfx draws it (split at creases), so both renderers get the same normals."""
    with glfx.context.use():
        gm = GpuMesh(default_renderer().ctx, obj.mesh)
        m = gm.shaded
        gm.release()
    return m


def smooth_interior(g, d_pyrender):
    both = g["mask"] & (d_pyrender > 0)
    inner = ndi.binary_erosion(both, iterations=1, border_value=0)
    n = g["normal"]
    jump = np.zeros(inner.shape)
    for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
        d = np.linalg.norm(n - np.roll(n, (dy, dx), (0, 1)), axis=-1)
        jump = np.maximum(jump, np.maximum(d, np.roll(d, (-dy, -dx), (0, 1))))
    return inner & (jump < 0.25)


@pytest.mark.parametrize("name", ["sphere", "torus", "mirror_diffuse"])
def test_depth_and_normals_match_pyrender(gl, name):
    scene = scenes.builtin(name)
    obj = scene.objects[-1]                      # torus: rotated; mirror_diffuse: the translated box
    scene.objects = [obj]
    g = render_gbuffer(scene, W, H)
    near, far = scene.clip_planes()
    depth, normal = render_depth_normals(shaded_mesh(obj), scene.camera, W, H, obj.transform, znear=near, zfar=far)
    # after pyrender has drawn (its own EGL context), glfx still renders the same buffers
    again = render_gbuffer(scene, W, H)
    np.testing.assert_array_equal(again["depth"], g["depth"])

    covered, theirs = g["mask"], depth > 0
    assert covered.sum() > 500
    edge = ndi.binary_dilation(covered, iterations=1) & ~ndi.binary_erosion(covered, iterations=1)
    assert not np.any((covered != theirs) & ~edge), "coverage differs away from the silhouette"

    m = smooth_interior(g, depth)
    assert m.sum() > 0.5 * covered.sum()
    gy, gx = np.gradient(g["depth"].astype(np.float64))
    allowance = 0.6 * np.hypot(gx, gy) + 2e-3
    excess = np.abs(g["depth"] - depth) - allowance
    assert excess[m].max() <= 0, f"depth differs by up to {excess[m].max():.3g} beyond the MSAA allowance"
    err = np.linalg.norm(g["normal"] - normal, axis=-1)[m]
    assert err.max() < 0.04, err.max()
    assert np.median(err) < 0.01


def test_glfx_renders_normally_after_pyrender(gl):
    scene = scenes.builtin("sphere")
    before = glfx.render(scene, 32, 32)
    render_depth_normals(scene.objects[0].mesh, scene.camera, 32, 32)
    np.testing.assert_array_equal(glfx.render(scene, 32, 32), before)
