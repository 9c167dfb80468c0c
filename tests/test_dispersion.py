"""Chromatic dispersion end to end (slide "Fresnel With Chromatic Dispersion"; PHYSICS.md section 4).

Catalogue glasses reproduce their n_d and V_d; ``Glass(ior=(r, g, b))`` (the slide's per-channel
eta) and ``Glass(ior=1.5, abbe=V)`` (glTF KHR_materials_dispersion) render each channel exactly
as a single-index glass of that channel's index; the spectral path with a constant index
reproduces the one-index image (neutrality); spectral images converge as N grows; per-vertex
dispersion agrees with per-fragment whatever the order of the indices; bad input is rejected
with a clear message.
"""
import numpy as np
import pytest

import glfx
from glfx import meshes, metrics, optics
from glfx.passes.dispersion import dispersion_samples

# n_d and V_d: PHYSICS.md section 4 (N-BK7, fused silica, N-SF11) and the catalogue's sources
CATALOGUE = {"bk7": (1.51680, 64.17), "fused_silica": (1.45846, 67.8), "sf11": (1.78472, 25.68),
             "water": (1.3334, 55.8), "diamond": (2.4175, 55.3)}
LINES = np.array([optics.LAMBDA_D_NM, optics.LAMBDA_F_NM, optics.LAMBDA_C_NM])


class ConstantButDispersive(glfx.Glass):
    """A glass of constant index forced down the dispersive (rgb, spectral) code paths."""

    @property
    def dispersive(self):
        return True


def sphere_scene(material, subdivisions=4, environment="studio"):
    return glfx.Scene(camera=glfx.Camera(eye=(0.0, 0.0, 4.0), fov_y=40.0),
                      environment=glfx.Environment.procedural(environment),
                      objects=[glfx.Object(meshes.sphere(1.0, subdivisions=subdivisions), material)])


def render(scene, **options):
    return glfx.render(scene, 64, 64, envmap="procedural", **options)


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_catalogue_glass_reproduces_nd_and_vd(name):
    nd, vd = CATALOGUE[name]
    n_d, n_f, n_c = glfx.Glass(ior=name).ior_at(LINES)
    assert n_d == pytest.approx(nd, abs=1e-4)
    assert (n_d - 1) / (n_f - n_c) == pytest.approx(vd, rel=2e-3)


def test_abbe_glass_reproduces_nd_and_vd():
    for nd, vd in ((1.5, 40.0), (1.7, 25.0), (2.4, 55.0)):
        n_d, n_f, n_c = glfx.Glass(ior=nd, abbe=vd).ior_at(LINES)
        assert n_d == pytest.approx(nd, abs=1e-5)
        assert (n_d - 1) / (n_f - n_c) == pytest.approx(vd, rel=1e-4)


@pytest.mark.parametrize("glass", [glfx.Glass(ior=(1.45, 1.5, 1.56)), glfx.Glass(ior=1.5, abbe=20.0),
                                   glfx.Glass(ior="sf11")], ids=["rgb-triple", "abbe", "sf11"])
def test_rgb_dispersion_is_three_single_index_renders(gl, glass):
    """Each channel of dispersion="rgb" is exactly that channel of a glass with its own index."""
    n_rgb = glass.ior_channels()
    if isinstance(glass.ior, tuple):
        assert n_rgb == glass.ior
    else:
        np.testing.assert_allclose(n_rgb, glass.ior_at(optics.rgb_wavelengths()), rtol=1e-12)
    img = render(sphere_scene(glass), dispersion="rgb")
    for c, n in enumerate(n_rgb):
        single = render(sphere_scene(glfx.Glass(ior=float(n))))
        np.testing.assert_allclose(img[..., c], single[..., c], rtol=1e-6, atol=1e-7)
    assert np.abs(img - render(sphere_scene(glfx.Glass(ior=float(n_rgb[1]))))).max() > 0.05, "fringes appear"


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
def test_spectral_with_constant_index_is_neutral(gl, shading):
    plain = render(sphere_scene(glfx.Glass(ior=1.5)), shading=shading)
    forced = sphere_scene(ConstantButDispersive(ior=1.5))
    for options in ({"dispersion": "rgb"}, {"dispersion": "spectral", "wavelengths": 3},
                    {"dispersion": "spectral", "wavelengths": 16}, {"dispersion": "spectral", "wavelengths": 61}):
        img = render(forced, shading=shading, **options)
        # the only difference is float32 rounding of weights that sum to 1
        assert (np.abs(img - plain) / np.maximum(plain, 1.0)).max() < 1e-5, options


@pytest.mark.parametrize("n", [1, 2, 3, 5, 16, 64, 256])
def test_spectral_weights_keep_white_white(n):
    mode, ior, w = dispersion_samples(glfx.Glass(ior="bk7"), {"dispersion": "spectral", "wavelengths": n})
    assert mode == "spectral" and len(ior) == len(w) == n
    assert np.all(w >= 0.0)
    np.testing.assert_allclose(w.sum(axis=0), 1.0, atol=1e-12)


def test_spectral_converges_with_wavelengths(gl):
    scene = sphere_scene(glfx.Glass(ior="sf11"))
    reference = render(scene, dispersion="spectral", wavelengths=64)
    errors = [metrics.rmse(render(scene, dispersion="spectral", wavelengths=n), reference) for n in (4, 8, 16, 32)]
    assert all(a > b for a, b in zip(errors, errors[1:])), f"error must fall with N: {errors}"
    assert errors[-1] < errors[0] / 20
    single = metrics.rmse(render(scene, dispersion="none"), reference)
    rgb = metrics.rmse(render(scene, dispersion="rgb"), reference)
    assert single > rgb > errors[-1], "single eta < rgb < many wavelengths"


@pytest.mark.parametrize("glass", [glfx.Glass(ior="sf11"), glfx.Glass(ior=(1.5, 1.62, 1.5))],
                         ids=["sf11", "non-monotonic-rgb"])
def test_vertex_dispersion_agrees_with_fragment(gl, glass):
    scene = sphere_scene(glass, subdivisions=5)
    for options in ({"dispersion": "rgb"}, {"dispersion": "spectral", "wavelengths": 8}):
        a = render(scene, **options)
        b = render(scene, shading="vertex", **options)
        assert metrics.ssim(a, b) > 0.995 and metrics.rmse(a, b) < 0.01, options


@pytest.mark.parametrize("kwargs,match", [
    ({"ior": 0.0}, "ior"), ({"ior": -1.5}, "ior"), ({"ior": float("nan")}, "ior"), ({"ior": float("inf")}, "ior"),
    ({"ior": True}, "ior"), ({"ior": None}, "ior"),
    ({"ior": (1.5, 0.0, 1.6)}, "ior"), ({"ior": (1.5, float("nan"), 1.6)}, "ior"), ({"ior": (1.5, 1.6)}, "3 values"),
    ({"ior": "unobtainium"}, "known glasses: bk7, diamond, fused_silica, sf11, water"),
    ({"ior": 1.5, "abbe": 0.0}, "abbe"), ({"ior": 1.5, "abbe": -20.0}, "abbe"),
    ({"ior": 1.5, "abbe": float("nan")}, "abbe"), ({"ior": "bk7", "abbe": 40.0}, "abbe"),
    ({"ior": 0.8, "abbe": 30.0}, "ior >= 1"),
])
def test_bad_glass_is_a_clear_error(kwargs, match):
    with pytest.raises(ValueError, match=match):
        glfx.Glass(**kwargs)


@pytest.mark.parametrize("wavelengths", [0, -3, 257, 10 ** 6, 2.5])
def test_bad_wavelength_count_is_a_clear_error(wavelengths):
    scene = sphere_scene(glfx.Glass(ior="bk7"), subdivisions=1)
    with pytest.raises(ValueError, match="wavelengths"):
        glfx.plan(scene, dispersion="spectral", wavelengths=wavelengths)


def test_unknown_dispersion_mode_is_a_clear_error():
    with pytest.raises(ValueError, match="dispersion.*none.*rgb.*spectral"):
        glfx.plan(sphere_scene(glfx.Glass(ior="bk7"), subdivisions=1), dispersion="prismatic")
