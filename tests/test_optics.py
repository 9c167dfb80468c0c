"""Tests of the float64 optics twins and the glass catalogue (pure numpy, no GL).

The expected values come from PHYSICS.md (sections 1-5, 8, 10) and from identities
(Snell, reciprocity, closed-form integrals) checked against independent numerics.
"""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from glfx import glasses, optics as o, twin_specs

RNG_SEED = 20240601
UP = np.array([0.0, 1.0, 0.0])


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def incident(theta):
    """Incident directions (toward the surface) at angles theta (radians) from N = +Y."""
    theta = np.asarray(theta, dtype=np.float64)
    return np.stack([np.sin(theta), -np.cos(theta), np.zeros_like(theta)], axis=-1)


@pytest.fixture
def rng():
    return np.random.default_rng(RNG_SEED)


def random_refraction(rng, n=20000):
    """Random unit I and N on the incident side, eta in [0.25, 4]."""
    I = unit(rng.normal(size=(n, 3)))
    N = unit(rng.normal(size=(n, 3)))
    N = np.where((np.sum(N * I, -1) > 0)[:, None], -N, N)
    eta = np.exp(rng.uniform(np.log(0.25), np.log(4.0), n))
    return I, N, eta


def sin_between(a, b):
    return np.linalg.norm(np.cross(unit(a), unit(b)), axis=-1)


# ----------------------------------------------------------------------------
# refraction direction
# ----------------------------------------------------------------------------

def test_refract_snell_coplanar_unit(rng):
    I, N, eta = random_refraction(rng)
    t = o.refract(I, N, eta)
    ok = np.any(t != 0.0, axis=-1)
    assert ok.mean() > 0.5
    I, N, eta, t = I[ok], N[ok], eta[ok], t[ok]
    snell = np.abs(eta * sin_between(I, N) - sin_between(t, N))
    assert snell.max() < 1e-12
    coplanar = np.abs(np.sum(t * np.cross(I, N), -1))
    assert coplanar.max() < 1e-12
    assert np.abs(np.linalg.norm(t, axis=-1) - 1.0).max() < 1e-12
    assert np.all(np.sum(t * N, -1) <= 0.0)  # transmitted to the far side


def test_refract_tir_is_exact_zero_vector(rng):
    I, N, eta = random_refraction(rng)
    cos_i = -np.sum(N * I, -1)
    total_internal_reflection = 1.0 - eta ** 2 * (1.0 - cos_i ** 2) < 0.0
    assert total_internal_reflection.sum() > 100
    t = o.refract(I, N, eta)
    assert np.array_equal(t[total_internal_reflection], np.zeros((total_internal_reflection.sum(), 3)))
    assert np.all(np.any(t[~total_internal_reflection] != 0.0, axis=-1))


def test_refract_known_angle():
    # Mitsuba-style known value: 60 deg in air into n = 1.5 refracts to 35.26 deg
    t = o.refract(incident(math.radians(60.0)), UP, 1 / 1.5)
    theta_t = math.degrees(math.atan2(t[0], -t[1]))
    assert theta_t == pytest.approx(math.degrees(math.asin(math.sin(math.radians(60)) / 1.5)), abs=1e-12)
    assert theta_t == pytest.approx(35.2644, abs=1e-4)


def test_refract_eta_one():
    I = incident(np.radians([0.0, 30.0, 80.0]))
    assert np.allclose(o.refract(I, UP, 1.0), I, atol=1e-15, rtol=0)
    # N facing away from I: GLSL's refract turns into reflect
    assert np.allclose(o.refract(I, -UP, 1.0), o.reflect(I, -UP), atol=1e-15, rtol=0)
    assert not np.allclose(o.refract(I[1:], -UP, 1.0), I[1:])


def test_refract_grazing():
    eta = 1 / 1.5
    t = o.refract(np.array([1.0, 0.0, 0.0]), UP, eta)  # exactly grazing from air
    assert np.all(np.isfinite(t))
    assert np.linalg.norm(t) == pytest.approx(1.0, abs=1e-15)
    assert t[0] == pytest.approx(eta, abs=1e-15)  # sin(theta_t) = eta: the critical angle
    assert np.array_equal(o.refract(np.array([1.0, 0.0, 0.0]), UP, 1.5), np.zeros(3))


def test_refract_validates_eta():
    for bad in (0.0, -1.5, np.nan, np.inf):
        with pytest.raises(ValueError, match="eta"):
            o.refract(incident(0.3), UP, bad)
    with pytest.raises(ValueError, match="3-vector"):
        o.refract(np.zeros(2), UP, 1.5)


def test_reflect_and_faceforward():
    I = incident(math.radians(30.0))
    r = o.reflect(I, UP)
    assert np.allclose(r, [I[0], -I[1], 0.0], atol=1e-15)
    assert np.array_equal(o.faceforward(UP, I, UP), UP)
    assert np.array_equal(o.faceforward(UP, I, -UP), -UP)
    # dot(Nref, I) == 0 is not < 0, so GLSL returns -N
    assert np.array_equal(o.faceforward(UP, np.array([1.0, 0.0, 0.0]), UP), -UP)


def test_bec97_corrected_equals_refract(rng):
    I, N, eta = random_refraction(rng)
    assert np.abs(o.refract_bec97(-I, N, eta) - o.refract(I, N, eta)).max() < 1e-12


def test_bec97_slide_is_not_unit_and_wrong():
    n = 1 / 1.5
    theta = np.radians(np.linspace(0.0, 90.0, 181))
    L = -incident(theta)
    t_slide = o.refract_bec97_slide(L, UP, n)
    t = o.refract(-L, UP, n)
    length = np.linalg.norm(t_slide, axis=-1)
    # |t| = n sqrt(1 + (1 - n^2) sin^2 theta): 0.667 at normal incidence, 0.832 at grazing
    assert np.allclose(length, n * np.sqrt(1 + (1 - n * n) * np.sin(theta) ** 2), atol=1e-12)
    assert length.min() == pytest.approx(n) and length.max() == pytest.approx(n * math.sqrt(2 - n * n))
    mid = (theta >= np.radians(41.0)) & (theta <= np.radians(62.0))  # PHYSICS.md: 0.74-0.80
    assert np.all((length[mid] >= 0.74) & (length[mid] <= 0.80))
    # the direction is wrong too: it violates Snell's law away from normal incidence
    snell = np.abs(n * np.sin(theta) - sin_between(t_slide, -UP))
    assert snell[theta > np.radians(20.0)].min() > 0.05
    angle = np.degrees(np.arccos(np.clip(np.sum(unit(t_slide) * t, -1), -1, 1)))
    assert angle[90] > 10.0  # 45 degrees of incidence: more than 10 degrees off


# ----------------------------------------------------------------------------
# Fresnel
# ----------------------------------------------------------------------------

@pytest.mark.parametrize("n2, r0", [(1.5, 0.040), (1.333, 0.020), (2.417, 0.172)])
def test_fresnel_normal_incidence_is_r0(n2, r0):
    assert o.fresnel_exact(1.0, 1.0, n2) == pytest.approx(o.fresnel_r0(1.0, n2), abs=1e-15)
    assert o.fresnel_exact(1.0, n2, 1.0) == pytest.approx(o.fresnel_r0(1.0, n2), abs=1e-15)
    assert o.fresnel_schlick(1.0, 1.0, n2) == pytest.approx(o.fresnel_r0(1.0, n2), abs=1e-15)
    assert round(float(o.fresnel_r0(1.0, n2)), 3) == r0
    assert o.fresnel_r0(1.5, 1.333) == pytest.approx(0.0035, abs=5e-5)


def test_fresnel_grazing_is_one():
    for f in (o.fresnel_exact, o.fresnel_s, o.fresnel_p, o.fresnel_schlick):
        assert f(0.0, 1.0, 1.5) == pytest.approx(1.0, abs=1e-15)


def test_fresnel_brewster():
    theta_b = o.brewster_angle(1.0, 1.5)
    assert math.degrees(theta_b) == pytest.approx(56.31, abs=0.01)
    assert o.fresnel_p(np.cos(theta_b), 1.0, 1.5) < 1e-30
    assert o.fresnel_s(np.cos(theta_b), 1.0, 1.5) > 0.1
    inside = o.brewster_angle(1.5, 1.0)
    assert o.fresnel_p(np.cos(inside), 1.5, 1.0) < 1e-30


def test_fresnel_exact_is_mean_of_s_and_p(rng):
    c = rng.random(5000)
    n1, n2 = rng.uniform(1.0, 4.0, (2, 5000))
    both = 0.5 * (o.fresnel_s(c, n1, n2) + o.fresnel_p(c, n1, n2))
    assert np.abs(o.fresnel_exact(c, n1, n2) - both).max() < 1e-15


def test_fresnel_reciprocity(rng):
    n1, n2 = rng.uniform(1.0, 2.5, (2, 5000))
    theta_i = rng.uniform(0.0, np.pi / 2, 5000)
    sin_t = n1 / n2 * np.sin(theta_i)
    ok = sin_t < 1.0
    cos_t = np.sqrt(1.0 - sin_t[ok] ** 2)
    forward = o.fresnel_exact(np.cos(theta_i[ok]), n1[ok], n2[ok])
    backward = o.fresnel_exact(cos_t, n2[ok], n1[ok])
    assert np.abs(forward - backward).max() < 1e-12


def test_fresnel_continuous_at_critical_angle():
    theta_c = o.critical_angle(1.5, 1.0)
    assert math.degrees(theta_c) == pytest.approx(41.81, abs=0.01)
    assert math.degrees(o.critical_angle(1.333, 1.0)) == pytest.approx(48.6, abs=0.05)
    eps = np.array([1e-2, 1e-4, 1e-6, 1e-8, 1e-10])
    below = o.fresnel_exact(np.cos(theta_c - eps), 1.5, 1.0)
    assert np.all(np.diff(below) > 0.0)  # rises monotonically toward the critical angle
    assert below[-1] > 1.0 - 1e-3
    assert np.all(o.fresnel_exact(np.cos(theta_c + eps), 1.5, 1.0) == 1.0)
    schlick = o.fresnel_schlick(np.cos(theta_c - eps), 1.5, 1.0)
    assert schlick[-1] > 1.0 - 1e-3
    assert np.all(o.fresnel_schlick(np.cos(theta_c + eps), 1.5, 1.0) == 1.0)


def test_critical_angle_absent_when_entering_denser_medium():
    assert np.isnan(o.critical_angle(1.0, 1.5))
    assert np.isnan(o.critical_angle(1.5, 1.5))


def test_fresnel_index_matched_is_zero_everywhere():
    c = np.array([0.0, 1e-300, 0.5, 1.0])
    for f in (o.fresnel_exact, o.fresnel_s, o.fresnel_p, o.fresnel_schlick):
        r = f(c, 1.5, 1.5)
        assert np.array_equal(r, np.zeros(4))


def test_fresnel_clamps_cosine():
    assert o.fresnel_exact(1.0 + 1e-12, 1.0, 1.5) == o.fresnel_exact(1.0, 1.0, 1.5)
    assert o.fresnel_exact(-0.3, 1.0, 1.5) == 1.0


def test_fresnel_validates_indices():
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(ValueError, match="n1"):
            o.fresnel_exact(0.5, bad, 1.5)
        with pytest.raises(ValueError, match="n2"):
            o.fresnel_schlick(0.5, 1.0, bad)


@pytest.mark.parametrize("n1, n2", [(1.0, 1.5), (1.5, 1.0)])
def test_schlick_error_bound(n1, n2):
    c = np.cos(np.linspace(0.0, np.pi / 2, 20001))
    err = np.abs(o.fresnel_schlick(c, n1, n2) - o.fresnel_exact(c, n1, n2))
    assert err.max() <= 0.037
    assert err.max() > 0.03  # the bound is tight: PHYSICS.md reports 0.036


def test_schlick_inside_must_use_theta_t():
    # with theta_i instead of theta_t the error from inside reaches ~0.85 (PHYSICS.md section 3)
    c = np.cos(np.linspace(0.0, np.pi / 2, 20001))
    naive = o.fresnel_schlick(c, 1.0, 1.5)  # the outside formula evaluated at theta_i
    assert np.abs(naive - o.fresnel_exact(c, 1.5, 1.0)).max() > 0.8


def test_slide_schlick_is_wrong():
    c = np.cos(np.linspace(0.0, np.pi / 2, 1001))
    r0 = o.fresnel_r0(1.0, 1.5)
    slide = o.fresnel_schlick_slide(c, r0)
    assert slide[0] == pytest.approx(0.04 + 0.96 ** 5)  # 0.855 at normal incidence
    assert np.abs(slide - o.fresnel_exact(c, 1.0, 1.5)).max() > 0.5


def test_sin_tan_corrected_matches_exact_and_is_nan_at_zero():
    theta = np.linspace(1e-3, np.pi / 2 - 1e-6, 5001)
    for n in (1.333, 1.5, 2.42, 4.0):
        ref = o.fresnel_exact(np.cos(theta), 1.0, n)
        assert np.abs(o.fresnel_sin_tan(theta, n) - ref).max() < 1e-10
    inside = np.linspace(1e-3, o.critical_angle(1.5, 1.0) - 1e-6, 2001)
    from_inside = o.fresnel_exact(np.cos(inside), 1.5, 1.0)
    assert np.abs(o.fresnel_sin_tan(inside, 1 / 1.5) - from_inside).max() < 1e-10
    assert np.isnan(o.fresnel_sin_tan(0.0, 1.5))
    assert np.isnan(o.fresnel_sin_tan(np.radians(60.0), 1 / 1.5))  # beyond the critical angle


def test_sin_tan_slide_is_wrong():
    theta = np.radians([10.0, 30.0, 45.0, 60.0])
    slide = o.fresnel_sin_tan_slide(theta, 1.5)
    exact = o.fresnel_exact(np.cos(theta), 1.0, 1.5)
    assert np.all(np.abs(slide - exact) > 0.01)
    assert np.isnan(o.fresnel_sin_tan_slide(0.0, 1.5))
    assert np.isnan(o.fresnel_sin_tan_slide(np.radians(89.0), 1.5))  # theta/n > 1


def test_transmitted_radiance_scale():
    c = np.cos(np.radians(30.0))
    R = o.fresnel_exact(c, 1.0, 1.5)
    assert o.transmitted_radiance_scale(c, 1.0, 1.5) == pytest.approx((1 - R) * 2.25, abs=1e-15)
    # through a closed object the n^2 factors cancel, leaving (1 - R_in)(1 - R_out)
    cos_t = math.sqrt(1 - (math.sin(math.radians(30.0)) / 1.5) ** 2)
    through = o.transmitted_radiance_scale(c, 1.0, 1.5) * o.transmitted_radiance_scale(cos_t, 1.5, 1.0)
    assert through == pytest.approx((1 - R) ** 2, abs=1e-14)
    assert o.transmitted_radiance_scale(0.2, 1.5, 1.0) == 0.0  # TIR


@settings(max_examples=300, deadline=None)
@given(st.floats(-2.0, 2.0), st.floats(0.05, 10.0), st.floats(0.05, 10.0))
def test_fresnel_bounded_and_finite(c, n1, n2):
    for f in (o.fresnel_exact, o.fresnel_s, o.fresnel_p, o.fresnel_schlick):
        r = float(f(c, n1, n2))
        assert 0.0 <= r <= 1.0


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6), st.floats(0.1, 10.0))
def test_refract_never_nan(v, eta):
    I, N = np.array(v[:3]), np.array(v[3:])
    for t in (o.refract(I, N, eta), o.refract_bec97(-I, N, eta), o.refract_bec97_slide(-I, N, eta)):
        assert np.all(np.isfinite(t))


# ----------------------------------------------------------------------------
# dispersion and colour
# ----------------------------------------------------------------------------

def test_ior_from_abbe_matches_khr_definition():
    # KHR_materials_dispersion: n = n_d + (n_d - 1)/V (523655/l^2 - 1.5168), l in nm.
    # Measured residuals of its rounded constants at the Fraunhofer lines 587.5618,
    # 486.1327, 656.2725 nm: n(d) - n_d = 3.43e-5 (n_d - 1)/V, V recovered to 1.55e-5
    # relative (1.7e-7 with the rounded lines 486.13 and 656.27 the constants came from).
    for nd, V in [(1.5, 20.0), (1.5168, 64.17), (2.42, 55.0), (1.333, 55.8)]:
        n = lambda lam: float(o.ior_from_abbe(lam, nd, V))
        assert abs(n(o.LAMBDA_D_NM) - nd) < 3.5e-5 * (nd - 1) / V
        assert abs(n(o.LAMBDA_D_NM) - nd) < 1e-6
        V_back = (nd - 1) / (n(o.LAMBDA_F_NM) - n(o.LAMBDA_C_NM))
        assert abs(V_back - V) / V < 1.6e-5
        V_rounded = (nd - 1) / (n(486.13) - n(656.27))
        assert abs(V_rounded - V) / V < 2e-7
    assert o.ior_from_abbe(550.0, 1.5, np.inf) == 1.5
    assert o.ior_from_abbe(2500.0, 1.01, 0.1) == 1.0  # clamped at 1
    assert o.abbe_from_gltf_dispersion(1.0) == 20.0
    assert o.abbe_from_gltf_dispersion(0.0) == np.inf


def test_sellmeier_and_cauchy_helpers():
    b = glasses.GLASSES["bk7"]
    n = o.sellmeier_ior(0.5875618, *b.sellmeier_b, *b.sellmeier_c)
    assert n == pytest.approx(1.51680, abs=1e-5)
    with pytest.raises(ValueError, match="pole"):
        o.sellmeier_ior(np.sqrt(b.sellmeier_c[0]), *b.sellmeier_b, *b.sellmeier_c)
    assert o.cauchy_ior(0.5, 1.5, 0.004) == pytest.approx(1.516)
    assert o.abbe_number(1.5, 1.51, 1.50) == pytest.approx(50.0)
    assert o.abbe_number(1.5, 1.5, 1.5) == np.inf


def test_cie_wyman_shape():
    xyz = o.cie_xyz_wyman(np.arange(380.0, 781.0))
    assert xyz.shape == (401, 3)
    lam = np.arange(380.0, 781.0)
    assert 550 <= lam[np.argmax(xyz[:, 1])] <= 560  # ybar peaks near 555 nm
    assert xyz[:, 1].max() == pytest.approx(1.0, abs=0.01)
    assert 595 <= lam[np.argmax(xyz[:, 0])] <= 605
    assert 440 <= lam[np.argmax(xyz[:, 2])] <= 450


@pytest.mark.parametrize("N", [1, 2, 3, 7, 16, 64, 256])
def test_spectral_weights_keep_white_white(N):
    lam = o.spectral_wavelengths(N)
    w = o.spectral_weights(lam)
    assert w.shape == (N, 3)
    assert np.all(w >= 0.0)
    assert np.allclose(w.sum(axis=0), 1.0, atol=1e-12)


def test_spectral_weights_colours():
    w = o.spectral_weights(o.spectral_wavelengths(16))
    lam = o.spectral_wavelengths(16)
    assert lam[np.argmax(w[:, 0])] > 580 and lam[np.argmax(w[:, 2])] < 480


def test_spectral_wavelengths():
    assert np.array_equal(o.spectral_wavelengths(1), [550.0])
    assert np.allclose(o.spectral_wavelengths(4), [430.0, 530.0, 630.0, 730.0])
    lam = o.spectral_wavelengths(256)
    assert lam[0] > 380.0 and lam[-1] < 780.0 and np.all(np.diff(lam) > 0)
    for bad in (0, 257, -3, 2.5, True, "8"):
        with pytest.raises(ValueError, match="N"):
            o.spectral_wavelengths(bad)
    assert np.array_equal(o.rgb_wavelengths(), [650.0, 550.0, 450.0])


def test_srgb_round_trip_and_hex():
    c = np.linspace(0.0, 1.0, 1001)
    assert np.abs(o.linear_to_srgb(o.srgb_to_linear(c)) - c).max() < 1e-12
    assert o.srgb_to_linear(0.5) == pytest.approx(0.21404, abs=1e-5)
    assert np.array_equal(o.hex_to_linear("#ffffff"), [1.0, 1.0, 1.0])
    assert np.array_equal(o.hex_to_linear("000"), [0.0, 0.0, 0.0])
    rgb = o.hex_to_linear("#FFB070")
    assert np.allclose(rgb, o.srgb_to_linear(np.array([255, 176, 112]) / 255.0))
    for bad in ("#ffb07", "#ggb070", "ffb0700", "", "# ffb070"):
        with pytest.raises(ValueError, match="hex colour"):
            o.hex_to_linear(bad)
    with pytest.raises(TypeError):
        o.hex_to_linear(0xFFB070)


# ----------------------------------------------------------------------------
# absorption
# ----------------------------------------------------------------------------

def test_absorption_round_trip():
    color = o.hex_to_linear("#ffb070")
    sigma = o.absorption_sigma(color, 2.0)
    assert np.allclose(o.beer_lambert(sigma, 2.0), color, atol=1e-15, rtol=1e-13)
    # T(d) = T_ref^(d/d_ref)
    assert np.allclose(o.beer_lambert(sigma, 5.0), color ** 2.5, rtol=1e-12)


def test_absorption_hard_cases():
    sigma = o.absorption_sigma([1.0, 1.0, 1.0], 1.0)
    assert np.array_equal(sigma, [0.0, 0.0, 0.0]) and not np.any(np.signbit(sigma))
    assert np.array_equal(o.beer_lambert(sigma, 3.0), [1.0, 1.0, 1.0])
    with pytest.warns(UserWarning, match="clamped"):
        black = o.absorption_sigma([0.0, 0.5, 1.0], 1.0)
    assert np.all(np.isfinite(black)) and black[0] == pytest.approx(-math.log(1e-4))
    assert o.beer_lambert(black, 0.0)[0] == 1.0  # no inf * 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        o.absorption_sigma([1e-4, 0.5, 1.0], 1.0)  # exactly at the clamp: no warning
    for bad in ([1.2, 0.5, 0.5], [-0.1, 0.5, 0.5], [np.nan, 0.5, 0.5]):
        with pytest.raises(ValueError, match="colour"):
            o.absorption_sigma(bad, 1.0)
    for depth in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="depth"):
            o.absorption_sigma([0.5, 0.5, 0.5], depth)
    per_pixel = o.absorption_sigma([0.5, 0.25, 1.0], np.array([1.0, 2.0]))
    assert per_pixel.shape == (2, 3)


def test_beer_lambert_hard_cases():
    sigma = np.array([1.0, 2.0, 3.0])
    assert np.array_equal(o.beer_lambert(sigma, 0.0), [1.0, 1.0, 1.0])
    assert np.array_equal(o.beer_lambert(sigma, -0.2), [1.0, 1.0, 1.0])
    assert np.array_equal(o.beer_lambert(np.zeros(3), np.inf), [1.0, 1.0, 1.0])
    huge = o.beer_lambert(np.full(3, 1e300), 1e300)
    assert np.allclose(huge, math.exp(-80.0), rtol=1e-15, atol=0)
    assert np.all(huge > np.finfo(np.float32).tiny)  # tiny but a normal float32, not NaN
    d = np.array([0.0, 1.0, 2.0])
    assert o.beer_lambert(sigma, d).shape == (3, 3)
    assert np.allclose(o.beer_lambert(sigma, d)[2], np.exp(-2 * sigma))
    for bad in (-1.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="sigma"):
            o.beer_lambert(np.array([bad, 1.0, 1.0]), 1.0)


# ----------------------------------------------------------------------------
# subsurface
# ----------------------------------------------------------------------------

def internal_diffuse_reflectance(eta):
    """Cosine-weighted hemispherical mean of Fresnel reflectance seen from inside."""
    c_crit = math.sqrt(1 - 1 / eta ** 2)
    return quad(lambda c: float(o.fresnel_exact(c, eta, 1.0)) * 2 * c, 0.0, 1.0,
                points=[c_crit], limit=200)[0]


def test_jensen_fdr_sanity():
    assert abs(float(o.jensen_fdr(1.0))) < 2e-3  # no interface, no internal reflection
    eta = np.linspace(1.0, 3.0, 201)
    f = o.jensen_fdr(eta)
    assert np.all(np.diff(f) > 0.0) and np.all((f > -0.01) & (f < 1.0))
    assert float(o.jensen_fdr(1.3)) == pytest.approx(0.445, abs=1e-3)
    for e in (1.1, 1.3, 1.5, 2.0):
        assert abs(float(o.jensen_fdr(e)) - internal_diffuse_reflectance(e)) < 2e-3
    with pytest.raises(ValueError, match="eta"):
        o.jensen_fdr(0.5)


@pytest.mark.parametrize("sigma_a, sigma_s_prime, eta", [
    (0.1, 1.0, 1.3), (0.0014, 0.7, 1.3), (0.5, 2.0, 1.5), (0.0, 1.0, 1.0), (1.0, 0.5, 2.0)])
def test_dipole_closed_form_equals_integral(sigma_a, sigma_s_prime, eta):
    alpha = float(o.reduced_albedo(sigma_a, sigma_s_prime))
    closed = float(o.dipole_total_reflectance(alpha, eta))
    f = lambda r: float(o.dipole_rd(r, sigma_a, sigma_s_prime, eta)) * 2 * math.pi * r
    z = 1.0 / (sigma_a + sigma_s_prime)
    numeric = sum(quad(f, a, b, limit=400, epsabs=0, epsrel=1e-10)[0]
                  for a, b in [(0.0, z), (z, 10 * z), (10 * z, 1e3 * z), (1e3 * z, np.inf)])
    assert numeric == pytest.approx(closed, rel=1e-5)


def test_dipole_hard_cases():
    assert np.isfinite(o.dipole_rd(0.0, 0.1, 1.0, 1.3))
    assert o.dipole_rd(0.5, 0.1, 0.0, 1.3) == 0.0  # alpha' = 0
    assert o.dipole_total_reflectance(0.0, 1.3) == 0.0
    assert o.dipole_total_reflectance(1.0, 1.3) == 1.0  # no absorption: everything comes back
    assert 0.0 < o.dipole_total_reflectance(0.9, 1.3) < 1.0
    with pytest.raises(ValueError, match="sigma_a"):
        o.dipole_rd(0.5, -0.1, 1.0, 1.3)
    assert o.dipole_rd(0.5, 0.0, 0.0, 1.3) == 0.0   # no medium: nothing scatters back (GLSL: 0 too)
    assert o.scattering_albedo(1.0, 3.0) == pytest.approx(0.75)  # scattering over extinction


def test_wrap_diffuse():
    ndl = np.linspace(-1.0, 1.0, 201)
    assert np.array_equal(o.wrap_diffuse(ndl, 0.0), np.maximum(ndl, 0.0))
    assert o.wrap_diffuse(-0.3, 0.3) == 0.0 and o.wrap_diffuse(1.0, 0.7) == 1.0
    assert o.wrap_diffuse(-0.5, 1.0) == pytest.approx(0.25)
    with pytest.raises(ValueError, match="w"):
        o.wrap_diffuse(0.5, 1.5)


# ----------------------------------------------------------------------------
# glass catalogue
# ----------------------------------------------------------------------------

@pytest.mark.parametrize("name, nd, vd", [
    ("bk7", 1.51680, 64.17), ("fused_silica", 1.45846, 67.8), ("sf11", 1.78472, 25.68)])
def test_catalogue_matches_physics_table(name, nd, vd):
    assert abs(glasses.n_d(name) - nd) < 1e-4
    assert abs(glasses.abbe(name) - vd) < 0.05


def test_catalogue_diamond_and_water():
    assert glasses.n_d("diamond") == pytest.approx(2.417, abs=1e-3)
    assert glasses.abbe("diamond") == pytest.approx(55.0, abs=1.0)
    assert glasses.n_d("water") == pytest.approx(1.333, abs=1e-3)
    assert glasses.abbe("water") == pytest.approx(55.8, abs=0.5)
    assert glasses.n_d("N-BK7") == glasses.n_d("bk7")


@pytest.mark.parametrize("name, A, B", [
    ("bk7", 1.5046, 0.00420), ("fused_silica", 1.4482, 0.00354), ("sf11", 1.7384, 0.0160)])
def test_cauchy_fits_match_physics_table(name, A, B):
    a, b = glasses.cauchy_fit(name)
    assert a == pytest.approx(A, abs=1e-4) and b == pytest.approx(B, abs=2e-5)


def test_cauchy_fit_error_bk7():
    lam = np.linspace(380.0, 780.0, 401)
    a, b = glasses.cauchy_fit("bk7")
    err = np.abs(o.cauchy_ior(lam * 1e-3, a, b) - glasses.glass_ior("bk7", lam))
    assert err.max() < 4e-4  # PHYSICS.md: about 3e-4


def test_glass_ior_shapes_and_dispersion():
    assert isinstance(glasses.glass_ior("bk7", 550.0), np.float64)
    lam = o.spectral_wavelengths(16)
    for name in glasses.GLASSES:
        n = glasses.glass_ior(name, lam)
        assert n.shape == (16,) and n.dtype == np.float64
        assert np.all(np.diff(n) < 0)  # normal dispersion: n falls with wavelength
    assert glasses.glass_ior(1.5, 550.0) == 1.5
    assert glasses.glass_ior(glasses.lookup("sf11"), 587.5618) == pytest.approx(1.78472, abs=1e-4)


def test_unknown_glass_lists_known_names():
    with pytest.raises(ValueError) as info:
        glasses.lookup("unobtainium")
    msg = str(info.value)
    assert msg == ("unknown glass 'unobtainium'; known glasses: "
                   "bk7, diamond, fused_silica, sf11, water")
    with pytest.raises(ValueError, match="known glasses"):
        glasses.glass_ior("crown", 550.0)


def test_wavelength_guard():
    for lam in (299.0, 2501.0, np.nan):
        with pytest.raises(ValueError, match="wavelength"):
            glasses.glass_ior("bk7", lam)
    with pytest.raises(ValueError, match="micrometres"):
        glasses.glass_ior("bk7", 0.55)
    with pytest.raises(ValueError, match="water"):
        glasses.glass_ior("water", 1500.0)


# ----------------------------------------------------------------------------
# cross-language registry
# ----------------------------------------------------------------------------

EXPECTED_TWINS = {"reflect", "refract", "faceforward", "refract_bec97", "refract_bec97_slide",
                  "fresnel_exact", "fresnel_schlick", "fresnel_s", "fresnel_p", "beer_lambert",
                  "wrap_diffuse", "dipole_rd",
                  # issue 3: the slide's teaching forms and the radiance scale
                  "fresnel_sin_tan", "fresnel_sin_tan_slide", "fresnel_schlick_slide", "transmitted_radiance_scale",
                  "absorption_sigma",  # issue 4: optics/beer_lambert.glsl
                  "jensen_fdr"}        # issue 10: the twins of every optics/ chunk are reachable as glfx.optics.<name>


SPECS = {n: s for n, (_, s) in twin_specs.registry().items() if n in o.__all__}


def test_twin_specs_are_complete():
    assert set(SPECS) == EXPECTED_TWINS
    for name in ("reflect", "refract", "faceforward"):
        assert SPECS[name]["chunk"] is None
    for name, spec in SPECS.items():
        assert set(spec) == {"sample", "hard", "hard_labels", "atol", "rtol", "chunk"}
        assert 0 < spec["atol"] <= 1e-4 and 0 <= spec["rtol"] <= 1e-4
        assert spec["chunk"] is None or spec["chunk"].startswith("optics/")


@pytest.mark.parametrize("name", sorted(EXPECTED_TWINS))
def test_twin_specs_run(name, rng):
    spec = SPECS[name]
    f = getattr(o, name)
    argnames = f.__code__.co_varnames[:f.__code__.co_argcount]
    for arrays in (spec["sample"](rng, 512), spec["hard"]()):
        assert tuple(arrays) == argnames  # same names, same order as the function
        rows = {a.shape[0] for a in arrays.values()}
        assert len(rows) == 1
        for a in arrays.values():
            assert a.dtype == np.float64 and a.ndim in (1, 2) and (a.ndim == 1 or a.shape[1] == 3)
            assert np.array_equal(a.astype(np.float32).astype(np.float64), a)  # float32 grid
        out = f(**arrays)
        assert out.shape[0] == rows.pop() and np.all(np.isfinite(out))
    assert len(spec["hard_labels"]) == len(next(iter(spec["hard"]().values())))


def test_twin_samples_avoid_the_critical_band(rng):
    s = SPECS["refract"]["sample"](rng, 20000)
    k = 1.0 - s["eta"] ** 2 * (1.0 - np.sum(s["N"] * s["I"], -1) ** 2)
    assert np.all(np.abs(k) >= 0.9 * twin_specs.K_MARGIN)
    assert np.any(k < 0) and np.any(k > 0)  # both TIR and transmission are sampled
    f = SPECS["fresnel_exact"]["sample"](rng, 20000)
    matched = f["n1"] == f["n2"]
    assert np.any(matched) and np.all(np.abs(f["n1"] - f["n2"])[~matched] >= 0.9 * twin_specs.MATCH_MARGIN)
