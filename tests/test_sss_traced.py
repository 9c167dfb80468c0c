"""sss="traced": the volumetric random walk against float64 references (PHYSICS.md section 8).

- index-matched half space (ior = 1): Chandrasekhar's exact H-function reflection, three albedos at once;
- a semi-infinite slab behind a Fresnel boundary (ior = 1.3): the float64 walk of glfx.reference.sss;
- the dipole in its regime (high albedo, thick): Jensen's radiance on a flat, front-lit slab;
- determinism and progressive frames.
"""
import math

import numpy as np
import pytest

import glfx
from glfx.meshes import box
from glfx.reference.sss import chandrasekhar_h, half_space_radiance, slab_radiance


def slab_scene(material, view_deg, light_deg, depth=15.0):
    """The top face (y = 0) of a 30 x depth x 30 box, seen from view_deg and lit from light_deg off its normal."""
    v, li = math.radians(view_deg), math.radians(light_deg)
    black = glfx.Environment.latlong(np.zeros((8, 16, 3), np.float32), name="black")
    cam = glfx.Camera(eye=(3 * math.sin(v), 3 * math.cos(v), 0.0), target=(0, 0, 0), fov_y=4.0)
    m = np.eye(4)
    m[1, 3] = -depth / 2
    return glfx.Scene(camera=cam, environment=black, objects=[glfx.Object(box((30.0, depth, 30.0)), material, transform=m)],
                      lights=[glfx.Light(direction=(math.sin(li), -math.cos(li), 0.0), color=(1.0, 1.0, 1.0))])


def test_chandrasekhar_h_known_values():
    # Chandrasekhar 1960, table: H(1) = 2.9078 (conservative), H(0) = 1 for every albedo
    assert chandrasekhar_h(np.array([1.0]), 1.0)[0] == pytest.approx(2.9078, abs=2e-3)
    assert chandrasekhar_h(np.array([0.0]), 0.7)[0] == pytest.approx(1.0, abs=1e-12)
    # single scattering limit: the half space's radiance is a mu0 / (4 pi (mu + mu0))
    assert half_space_radiance(0.5, 0.8, 1e-4) == pytest.approx(1e-4 * 0.8 / (4 * math.pi * 1.3), rel=1e-4)


def test_half_space_index_matched_against_chandrasekhar(gl):
    a = np.array([0.5, 0.8, 0.95])
    mat = glfx.Translucent(sigma_a=tuple(10.0 * (1 - a) / a), sigma_s=10.0, g=0.0, ior=1.0)
    img = glfx.render(slab_scene(mat, 30.0, -20.0), 8, 8, sss="traced", sss_samples=48)
    assert img.min() > 0.0                                              # every pixel sees the medium
    got = img.reshape(-1, 3).mean(0)
    ref = np.array([half_space_radiance(math.cos(math.radians(30)), math.cos(math.radians(20)), x) for x in a])
    np.testing.assert_allclose(got, ref, rtol=0.05)      # 3072 paths: about 2 % noise per channel


def test_fresnel_slab_against_the_float64_walk(gl):
    mat = glfx.Translucent(sigma_a=(0.5, 1.0, 2.0), sigma_s=10.0, g=0.5, ior=1.3)
    img = glfx.render(slab_scene(mat, 1.0, 1.0), 8, 8, sss="traced", sss_samples=32)
    got = img.reshape(-1, 3).mean(0)
    ref = np.array([slab_radiance(sa, 10.0, 0.5, 1.3, mu_edges=(0.97, 1.0), n_paths=6000, seed=3)["reflected"][0]
                    for sa in (0.5, 1.0, 2.0)])
    np.testing.assert_allclose(got, ref, rtol=0.08)


def test_traced_is_deterministic_and_frames_are_independent(gl):
    mat = glfx.Translucent(sigma_a=(0.5, 1.0, 2.0), sigma_s=10.0, g=0.0, ior=1.3)
    sc = slab_scene(mat, 30.0, 10.0)
    a = glfx.render(sc, 6, 6, sss="traced", sss_samples=2, sss_seed=0)
    b = glfx.render(sc, 6, 6, sss="traced", sss_samples=2, sss_seed=0)
    c = glfx.render(sc, 6, 6, sss="traced", sss_samples=2, sss_seed=1)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c) and a.min() > 0 and c.min() > 0


def test_traced_plan_binds_the_bvh_and_says_why():
    sc = slab_scene(glfx.Translucent(), 30.0, 0.0)
    text = glfx.plan(sc, sss="traced", sss_samples=4).explain()
    assert "sss-trace-scene[0]" in text and "4 paths per pixel" in text
    with pytest.raises(ValueError, match="sss_samples"):
        glfx.plan(sc, sss="traced", sss_samples=0)


def test_dipole_where_it_holds(gl):
    """High albedo (alpha' ~ 0.99), thick, front lit and seen head on: Jensen's (1 - F)^2 P(inf) / pi."""
    from glfx import optics
    m = glfx.Translucent(sigma_a=(0.01, 0.02, 0.05), sigma_s=5.0, g=0.0, ior=1.3)
    img = glfx.render(slab_scene(m, 1.0, 1.0), 8, 8, sss="traced", sss_samples=16)
    ft = 1.0 - optics.fresnel_exact(1.0, 1.0, 1.3)
    dipole = ft * ft * optics.dipole_total_reflectance(m.reduced_albedo, 1.3) / math.pi
    np.testing.assert_allclose(img.reshape(-1, 3).mean(0), dipole, rtol=0.12)    # measured 1.04-1.07


def test_single_scattering_through_a_curved_boundary(gl, monkeypatch):
    """One collision per path on a sphere (ior 1.3, g = 0.5) against float64 quadrature on the exact sphere,
    whose light connection solves the refraction exactly (glfx.reference.sss.sphere_light_connection)."""
    import glfx.passes.sss as sss_pass
    from glfx.ladders.sss import CAMERA, ladder_scene
    from glfx.reference.sss import sphere_pixels, sphere_single_scatter_image
    m = glfx.Translucent(sigma_a=(6.0, 8.0, 12.0), sigma_s=3.0, g=0.5, ior=1.3)
    light = glfx.Light(direction=(-0.8, -0.25, 0.55), color=(4.0, 4.0, 4.0))
    want = sphere_single_scatter_image(CAMERA, 20, 20, m, light, steps=120)
    monkeypatch.setattr(sss_pass, "TRACED_MAX_EVENTS", 1)
    img = glfx.render(ladder_scene(m, lights=(light,)), 20, 20, sss="traced", sss_samples=32)
    inner = sphere_pixels(CAMERA, 20, 20, radius=0.93)[0]               # away from the mesh's silhouette
    got, ref_sum = img[inner].sum(0), want[inner].sum(0)
    np.testing.assert_allclose(got / ref_sum, 1.0, atol=0.08)           # measured 1.01/1.03/1.06 (6400 paths)


@pytest.mark.parametrize("mode", ["wrap", "frostbite", "depth-map"])
def test_no_sparkle_on_the_unlit_silhouette(gl, mode):
    """A normal interpolated just past the silhouette (N.V slightly < 0) is tilted back into view, not negated:
    negating it flipped N.L from about -1 to +1 and lit pixels on the silhouette of the sphere's unlit side."""
    from glfx.ladders.sss import ladder_scene
    m = glfx.Translucent(wrap=0.0, scatter_color=(0.0, 0.0, 0.0), scale=0.0)
    light = glfx.Light(direction=(1.0, 0.0, 0.25), color=(4.0, 4.0, 4.0))   # from the left, a little behind
    img = glfx.render(ladder_scene(m, lights=(light,), subdivisions=2), 64, 64, sss=mode)
    lum = img.sum(-1)
    assert lum[:, :28].max() > 0.1                                           # the lit left side is drawn
    assert lum[:, 40:].max() < 1e-3 * lum.max(), np.argwhere(lum[:, 40:] > 1e-3 * lum.max())[:5]


def test_no_crease_at_the_depth_map_terminator(gl):
    """Lit from the side, the depth map's radiance along the equator does not dip to zero where N.L = 0."""
    from glfx.ladders.sss import ladder_scene
    img = glfx.render(ladder_scene(lights=(glfx.Light(direction=(-1.0, 0.0, 0.0), color=(4.0, 4.0, 4.0)),)), 64, 64,
                      sss="depth-map", sss_attenuation="dipole")
    row = img[32, :, 0]
    inside = np.flatnonzero(row > 0)
    mid = (inside[0] + inside[-1]) // 2                        # the terminator is the sphere's centre line
    assert row[mid] > 0.5 * row[mid - 4]                      # no dark crease: the lit side falls off smoothly


def test_progressive_frames_average_independent_seeds(gl):
    from glfx.passes.sss import progressive
    sc = slab_scene(glfx.Translucent(sigma_a=(0.5, 1.0, 2.0), sigma_s=10.0, ior=1.3), 30.0, 10.0)
    frames = [img for _, img in progressive(sc, 6, 6, frames=3, sss_samples=2)]
    singles = [glfx.render(sc, 6, 6, sss="traced", sss_samples=2, sss_seed=k) for k in range(3)]
    np.testing.assert_allclose(frames[-1], np.mean(singles, axis=0), rtol=1e-6)
    assert not np.array_equal(frames[0], frames[-1])
