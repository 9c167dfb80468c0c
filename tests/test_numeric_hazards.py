"""Float32 hazards the issue found, GLSL against its float64 twin over hard inputs.

- ``fresnel_exact`` (and s, p, Schlick, the radiance scale) at huge and tiny index ratios: the
  old ``eta * eta`` overflowed, ``inf * 0`` gave NaN and ``clamp`` hid it as 0; now ior 1e20 is
  R = 1 in both languages;
- ``beer_lambert(sigma=0, d=inf)``: no medium transmits everything along any path (T = 1),
  defined so in GLSL and in the twin (it was 0 in GLSL, 1 in the twin);
- ``dipole_rd`` with no medium (sigma_a = sigma_s' = 0) or a very thin one: 0 or finite,
  never NaN.
"""
import numpy as np
import pytest

from glfx import glsl, optics

F32_MAX = float(np.finfo(np.float32).max)
F32_TINY = float(np.finfo(np.float32).tiny)

FRESNEL_HARD = [  # (label, cos_i, n1, n2)
    ("air to ior 1e20, normal incidence", 1.0, 1.0, 1e20),
    ("air to ior 1e20, 60 deg", 0.5, 1.0, 1e20),
    ("air to ior 1e20, grazing", 0.0, 1.0, 1e20),
    ("ior 1e20 to air, normal incidence", 1.0, 1e20, 1.0),
    ("ior 1e20 to air, 60 deg (TIR)", 0.5, 1e20, 1.0),
    ("ior 1e38 to 1e-38, normal incidence", 1.0, 1e38, 1e-38),
    ("ior 1e-38 to 1e38, 30 deg", 0.8660254, 1e-38, 1e38),
    ("both indices float32 max (matched)", 0.3, F32_MAX, F32_MAX),
    ("both indices tiny (matched)", 0.3, F32_TINY, F32_TINY),
    ("tiny indices, ratio 5 (not matched)", 0.7, 1e-7, 5e-7),
    ("ior 3.4e38 to 1, normal incidence", 1.0, F32_MAX, 1.0),
    ("air to glass, 45 deg (ordinary)", 0.70710678, 1.0, 1.5),
]


def _cols(rows):
    return {k: np.array([r[i + 1] for r in rows], np.float64) for i, k in enumerate(("cos_i", "n1", "n2"))}


@pytest.mark.parametrize("name", ["fresnel_exact", "fresnel_s", "fresnel_p", "fresnel_schlick"])
def test_fresnel_forms_are_finite_and_match_their_twins_at_extreme_indices(gl, name):
    x = _cols(FRESNEL_HARD)
    g = glsl.evaluate(name, **x).astype(np.float64)
    t = getattr(optics, name)(**{k: v.astype(np.float32).astype(np.float64) for k, v in x.items()})
    assert np.isfinite(g).all() and np.isfinite(t).all()
    assert np.all((g >= 0) & (g <= 1)), g
    bad = np.abs(g - t) > 2e-5
    assert not bad.any(), [(FRESNEL_HARD[i][0], g[i], t[i]) for i in np.flatnonzero(bad)]


def test_fresnel_at_ior_1e20_is_a_perfect_mirror(gl):
    """The issue's case: R must be 1 (it was 0: eta^2 overflowed to inf, inf * 0 = NaN, clamp -> 0)."""
    for cos_i, n1, n2 in [(1.0, 1e20, 1.0), (0.5, 1.0, 1e20), (1.0, 1.0, 1e20), (0.0, 1.0, 1e20)]:
        g = float(glsl.evaluate("fresnel_exact", cos_i=cos_i, n1=n1, n2=n2))
        t = float(optics.fresnel_exact(cos_i, n1, n2))
        assert g == pytest.approx(1.0, abs=1e-6) and t == pytest.approx(1.0, abs=1e-12), (cos_i, n1, n2, g, t)


def test_transmitted_radiance_scale_stays_finite_for_huge_ratios(gl):
    """Up to index ratios whose square float32 can hold (the 1e38/1e-38 rows' scale is 1e76)."""
    x = _cols(FRESNEL_HARD[:5] + FRESNEL_HARD[-1:])
    g = glsl.evaluate("transmitted_radiance_scale", **x).astype(np.float64)
    t = optics.transmitted_radiance_scale(**{k: v.astype(np.float32).astype(np.float64) for k, v in x.items()})
    assert np.isfinite(g).all() and np.isfinite(t).all()
    np.testing.assert_allclose(g, t, rtol=2e-5, atol=2e-5)
    # air to ior 1e20 at 60 deg: (1 - R) (n2/n1)^2 = 4 n2/n1 ci ct / (ci + ...)^2 ~ 2e20, not NaN
    assert g[1] > 1e19


BEER_HARD = [  # (label, sigma, d)
    ("no medium, infinite path (T = 1)", (0.0, 0.0, 0.0), np.inf),
    ("no medium, float32-max path", (0.0, 0.0, 0.0), F32_MAX),
    ("one channel clear, infinite path", (0.0, 1.0, 1e-30), np.inf),
    ("absorbing, infinite path (T = exp(-80))", (1.0, 2.0, 3.0), np.inf),
    ("tiny sigma, huge path", (1e-30, 1e-35, 1e-38), 1e30),
    ("minus infinite path (clamped to 0)", (1.0, 2.0, 3.0), -np.inf),
    ("sigma*d overflows float32", (1e30, 1e30, 1e30), 1e30),
]


def test_beer_lambert_no_medium_transmits_everything_in_both_languages(gl):
    sigma = np.array([r[1] for r in BEER_HARD], np.float32).astype(np.float64)
    d = np.array([r[2] for r in BEER_HARD], np.float32).astype(np.float64)
    g = glsl.evaluate("beer_lambert", sigma=sigma, d=d).astype(np.float64)
    t = optics.beer_lambert(sigma, d)
    assert np.isfinite(g).all()
    np.testing.assert_array_equal(g[0], [1, 1, 1])          # exp(-0 * inf) := 1: no medium
    np.testing.assert_array_equal(t[0], [1, 1, 1])
    bad = np.abs(g - t) > 1e-6
    assert not bad.any(), [(BEER_HARD[i][0], g[i], t[i]) for i in np.flatnonzero(bad.any(-1))]


DIPOLE_HARD = [  # (label, r, sigma_a, sigma_s', eta)
    ("no medium (sigma = 0): 0", 0.5, 0.0, 0.0, 1.3),
    ("no medium at r = 0: 0", 0.0, 0.0, 0.0, 1.3),
    ("thin medium sigma_t' = 1e-30", 0.5, 1e-31, 9e-31, 1.3),
    ("thin medium, no absorption", 0.5, 0.0, 1e-30, 1.3),
    ("dense medium sigma_t' = 1e6 at r = 1e-6", 1e-6, 1e5, 9e5, 1.3),
    ("far away: r sigma_t' = 1e19", 1e19, 0.1, 0.9, 1.3),
    ("ordinary skin-like", 0.3, 0.03, 1.5, 1.4),
]


def test_dipole_rd_is_finite_without_a_medium_and_matches_its_twin(gl):
    cols = {k: np.array([r[i + 1] for r in DIPOLE_HARD], np.float32).astype(np.float64)
            for i, k in enumerate(("r", "sigma_a", "sigma_s_prime", "eta"))}
    g = glsl.evaluate("dipole_rd", **cols).astype(np.float64)
    t = optics.dipole_rd(**cols)
    assert np.isfinite(g).all() and np.isfinite(t).all(), g
    assert g[0] == 0.0 and g[1] == 0.0 and t[0] == 0.0 and t[1] == 0.0
    np.testing.assert_allclose(g, t, rtol=1e-4, atol=1e-30)
