"""Fresnel reflectance on the GPU and in rendered images (slides "Fresnel Reflectance").

GLSL level: R in [0, 1]; R(0) = ((n1 - n2)/(n1 + n2))^2; R(90 deg) = 1; R_p vanishes at
Brewster's angle; reflectance is reciprocal; R -> 1 continuously at the critical angle;
Schlick (corrected, theta_t inside) stays within 0.04 of the exact form. The slide's forms as
printed are shown wrong; the corrected sin/tan form is 0/0 at normal incidence.
Transmitted radiance carries (n2/n1)^2 per interface and the factors cancel through a closed
object. Image level: the white furnace holds for every fresnel, shading and dispersion option.
"""
import math

import numpy as np
import pytest

import glfx
from glfx import glsl, meshes, optics
from glfx.reference import rays as oracle

INDICES = (1.333, 1.5, 2.42, 4.0)


def grid(n=2001):
    return np.linspace(0.0, 1.0, n)


@pytest.mark.parametrize("name", ["fresnel_exact", "fresnel_schlick", "fresnel_s", "fresnel_p"])
def test_reflectance_in_unit_interval_and_endpoints(gl, name):
    ci = grid()
    for n in INDICES:
        for n1, n2 in ((1.0, n), (n, 1.0)):
            R = glsl.evaluate(name, cos_i=ci, n1=n1, n2=n2)
            assert np.isfinite(R).all() and R.min() >= 0.0 and R.max() <= 1.0
            assert R[-1] == pytest.approx(((n1 - n2) / (n1 + n2)) ** 2, abs=1e-6), "R(0) = R0"
            assert R[0] == pytest.approx(1.0, abs=1e-6), "R(90 deg) = 1 (grazing, or TIR from inside)"


def test_p_polarisation_vanishes_at_brewster(gl):
    for n in INDICES:
        for n1, n2 in ((1.0, n), (n, 1.0)):
            theta_b = math.atan(n2 / n1)
            Rp = glsl.evaluate("fresnel_p", cos_i=math.cos(theta_b), n1=n1, n2=n2)
            Rs = glsl.evaluate("fresnel_s", cos_i=math.cos(theta_b), n1=n1, n2=n2)
            assert float(Rp) < 1e-6 and float(Rs) > 1e-3
            exact = glsl.evaluate("fresnel_exact", cos_i=math.cos(theta_b), n1=n1, n2=n2)
            assert float(exact) == pytest.approx(0.5 * (float(Rs) + float(Rp)), abs=1e-6)


def test_reciprocity(gl):
    ci = np.linspace(0.01, 1.0, 500)
    for n in INDICES:
        ct = np.sqrt(1.0 - (1.0 - ci ** 2) / n ** 2)           # the refracted angle, air to glass
        into = glsl.evaluate("fresnel_exact", cos_i=ci, n1=1.0, n2=n)
        back = glsl.evaluate("fresnel_exact", cos_i=ct, n1=n, n2=1.0)
        # grazing outside is near-critical inside, where float32 sqrt(k) has infinite slope
        np.testing.assert_allclose(into[ci > 0.1], back[ci > 0.1], atol=2e-5)
        np.testing.assert_allclose(into, back, atol=3e-4)     # measured 1.7e-4 for n = 4


def test_continuous_at_critical_angle(gl):
    n = 1.5
    theta_c = math.asin(1.0 / n)
    below = np.cos(theta_c - np.array([1e-1, 1e-2, 1e-3, 1e-4]))
    R = glsl.evaluate("fresnel_exact", cos_i=below, n1=n, n2=1.0)
    assert np.all(np.diff(R) > 0) and R[-1] > 0.9, "R climbs to 1 as theta -> theta_c"
    ratio = (1.0 - R[2]) / (1.0 - R[3])
    assert 2.0 < ratio < 4.0, "1 - R vanishes like sqrt(theta_c - theta) (ratio sqrt(10) per decade)"
    above = glsl.evaluate("fresnel_exact", cos_i=math.cos(theta_c + 1e-4), n1=n, n2=1.0)
    assert float(above) == 1.0


def test_schlick_error_bound_and_theta_t_inside(gl):
    ci = grid()
    exact_out = glsl.evaluate("fresnel_exact", cos_i=ci, n1=1.0, n2=1.5)
    schlick_out = glsl.evaluate("fresnel_schlick", cos_i=ci, n1=1.0, n2=1.5)
    exact_in = glsl.evaluate("fresnel_exact", cos_i=ci, n1=1.5, n2=1.0)
    schlick_in = glsl.evaluate("fresnel_schlick", cos_i=ci, n1=1.5, n2=1.0)
    assert np.abs(schlick_out - exact_out).max() < 0.04       # PHYSICS.md: 0.036 for n = 1.5
    assert np.abs(schlick_in - exact_in).max() < 0.04         # with cos(theta_t) inside
    r0 = 0.04
    with_theta_i = r0 + (1 - r0) * (1 - ci) ** 5               # the uncorrected use of theta_i inside
    assert np.abs(with_theta_i - exact_in).max() > 0.5         # 0.85 in PHYSICS.md


def test_slide_formulas_as_printed_are_wrong(gl):
    theta = np.radians(np.linspace(1.0, 40.0, 40))
    corrected = glsl.evaluate("fresnel_sin_tan", theta=theta, n=1.5)
    exact = glsl.evaluate("fresnel_exact", cos_i=np.cos(theta), n1=1.0, n2=1.5)
    np.testing.assert_allclose(corrected, exact, atol=2e-5)   # the corrected sin/tan form is Fresnel
    printed = glsl.evaluate("fresnel_sin_tan_slide", theta=theta, n=1.5)
    assert np.abs(printed - exact).max() > 0.01
    assert math.isnan(float(optics.fresnel_sin_tan(0.0, 1.5))), "the sin/tan form is 0/0 at normal incidence"
    schlick_printed = glsl.evaluate("fresnel_schlick_slide", cos_i=1.0, r0=0.04)
    assert float(schlick_printed) == pytest.approx(0.04 + 0.96 ** 5, abs=1e-6)   # 0.86, not 0.04


def test_transmitted_radiance_factors_cancel_through_closed_object(gl):
    """(n2/n1)^2 entering, (n1/n2)^2 leaving: a sphere passes (1 - R_in)(1 - R_out) of the radiance."""
    ci = np.linspace(0.0, 1.0, 400)
    for n in INDICES:
        ct = np.sqrt(1.0 - (1.0 - ci ** 2) / n ** 2)           # inside a sphere every chord meets theta_t
        enter = glsl.evaluate("transmitted_radiance_scale", cos_i=ci, n1=1.0, n2=n)
        leave = glsl.evaluate("transmitted_radiance_scale", cos_i=ct, n1=n, n2=1.0)
        fresnel_only = (1 - oracle.fresnel_exact(ci, 1.0, n)) * (1 - oracle.fresnel_exact(ct, n, 1.0))
        np.testing.assert_allclose(enter * leave, fresnel_only, atol=5e-5)
        np.testing.assert_allclose(enter, n ** 2 * (1 - oracle.fresnel_exact(ci, 1.0, n)), rtol=2e-5, atol=1e-6)
    assert float(glsl.evaluate("transmitted_radiance_scale", cos_i=0.3, n1=1.5, n2=1.0)) == 0.0   # TIR


GLASSES = {"sf11": glfx.Glass(ior="sf11"), "rgb": glfx.Glass(ior=(1.45, 1.5, 1.56)),
           "abbe": glfx.Glass(ior=1.5, abbe=20.0)}
FURNACE_OPTIONS = [(fr, sh, disp, n) for fr in ("exact", "schlick") for sh in ("fragment", "vertex")
                   for disp, n in (("none", 16), ("rgb", 16), ("spectral", 3), ("spectral", 16))]


@pytest.mark.parametrize("glass", sorted(GLASSES))
@pytest.mark.parametrize("envmap", ["procedural", "latlong"])
def test_white_furnace(gl, glass, envmap):
    """A clear glass sphere in a uniform white environment is invisible: 1.0 within 2e-3."""
    scene = glfx.Scene(camera=glfx.Camera(eye=(0.0, 0.0, 4.0), fov_y=40.0),
                       environment=glfx.Environment.procedural("white"),
                       objects=[glfx.Object(meshes.sphere(1.0, subdivisions=3), GLASSES[glass])])
    for fresnel, shading, disp, n in FURNACE_OPTIONS:
        img = glfx.render(scene, 48, 48, envmap=envmap, fresnel=fresnel, shading=shading,
                          dispersion=disp, wavelengths=n)
        err = np.abs(img - 1.0).max()
        assert err <= 2e-3, f"furnace off by {err:.3g} for {glass}, {fresnel}, {shading}, {disp} {n}"
