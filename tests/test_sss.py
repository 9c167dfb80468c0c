"""Subsurface scattering (PHYSICS.md section 8): the Translucent material, the ``sss`` rungs and
their oracles. The GLSL chunks' twins are walked by tests/test_twins.py (``glfx.sss`` and
``glfx.twin_specs.sss``); here are the physics and image-level checks."""
import math

import numpy as np
import pytest
import trimesh

import glfx
from glfx import glsl, meshes, metrics, optics, sss
from glfx.reference import sss as ref
from glfx.passes.sss import light_path_map, local_thickness

W = 64
SPHERE = meshes.sphere(1.0, 4)
BLACK = glfx.Environment.latlong(np.zeros((8, 16, 3), np.float32))
CAMERA = glfx.Camera(eye=(0.0, 0.0, 4.0), fov_y=36.0)
BACK = glfx.Light(direction=(0.0, 0.0, 1.0), color=(4.0, 4.0, 4.0))           # from behind, toward the camera
SIDE_BACK = glfx.Light(direction=(-0.8, -0.25, 0.55), color=(4.0, 4.0, 4.0))
FRONT = glfx.Light(direction=(-0.6, -0.2, -0.77), color=(3.0, 3.0, 3.0))
MAP_MODES = [("depth-map", {"sss_attenuation": "extinction"}), ("depth-map", {"sss_attenuation": "dipole"}),
             ("dipole", {})]


def scene(material=None, lights=(BACK,), mesh=SPHERE):
    return glfx.Scene(camera=CAMERA, environment=BLACK, objects=[glfx.Object(mesh, material or glfx.Translucent())],
                      lights=list(lights))


def render(s, mode, **opts):
    return glfx.render(s, W, W, sss=mode, **opts)


def regions():
    """Pixels of the exact sphere: the thin rim (N.V in 0.15..0.5) and the thick centre (N.V > 0.9)."""
    mask, _, N, V = ref.sphere_pixels(CAMERA, W, W)
    nv = np.sum(N * V, -1)
    return mask & (nv > 0.15) & (nv < 0.5), mask & (nv > 0.9)


def luminance(img):
    return img @ np.array([0.2126, 0.7152, 0.0722])


# ----------------------------------------------------------------------------- the material

def test_slide_albedo_erratum_scattering_over_extinction():
    m = glfx.Translucent(sigma_a=0.05, sigma_s=8.0)
    np.testing.assert_allclose(m.single_scattering_albedo, 8.0 / 8.05)
    slide = 0.05 / 8.0                        # "ratio of absorption to scattering": not an albedo
    assert abs(m.single_scattering_albedo[0] - slide) > 0.9
    g = glfx.Translucent(sigma_a=0.05, sigma_s=8.0, g=0.5)
    np.testing.assert_allclose(g.reduced_albedo, 4.0 / 4.05)
    np.testing.assert_allclose(g.sigma_s_prime, 4.0)


def test_derived_albedo_is_the_dipole_slab_colour():
    m = glfx.Translucent()
    want = (1 - optics.fresnel_r0(1.0, 1.3)) ** 2 * optics.dipole_total_reflectance(m.reduced_albedo, 1.3)
    np.testing.assert_allclose(m.albedo, want)
    assert m.albedo[0] > m.albedo[1] > m.albedo[2]          # red absorbs least
    assert glfx.Translucent(albedo=(0.2, 0.3, 0.4)).albedo == (0.2, 0.3, 0.4)


@pytest.mark.parametrize("kwargs,match", [
    (dict(sigma_s=0.0), "must scatter|sigma_s must be > 0"),
    (dict(sigma_a=-1.0), "sigma_a"),
    (dict(sigma_a=(1.0, 2.0)), "3 numbers"),
    (dict(sigma_s="x"), "sigma_s"),
    (dict(g=1.0), "g must"),
    (dict(ior=0.9), "ior"),
    (dict(ior=3.5), "ior"),
    (dict(wrap=1.5), "wrap"),
    (dict(scatter_width=0.0), "scatter_width"),
    (dict(power=0.0), "power"),
    (dict(scale=-1.0), "scale"),
    (dict(albedo=(1.2, 0.0, 0.0)), "albedo"),
    (dict(sigma_a=float("nan")), "finite"),
])
def test_bad_material_is_a_clear_error(kwargs, match):
    with pytest.raises(ValueError, match=match):
        glfx.Translucent(**kwargs)


# ----------------------------------------------------------------------------- the planner

def test_a_translucent_object_needs_a_light():
    with pytest.raises(ValueError, match="lights"):
        glfx.plan(scene(lights=()))


@pytest.mark.parametrize("mode,extra", [("wrap", []), ("frostbite", ["local-thickness"]),
                                        ("depth-map", ["light-map"]), ("dipole", ["light-map"])])
def test_passes_per_rung(mode, extra):
    p = glfx.plan(scene(lights=(BACK, FRONT)), sss=mode)
    assert p.kinds == ["envmap", "background"] + extra + ["surface"]
    d = p.find("surface")[0].defines
    assert d["MATERIAL_TRANSLUCENT"] and d[f"SSS_{mode.upper().replace('-', '_')}"] and d["NUM_LIGHTS"] == 2
    assert ("SSS_MAP_SIZE" in d) == (mode in ("depth-map", "dipole"))


def test_the_light_depth_pass_only_for_depth_map():
    for mode in ("wrap", "frostbite", "depth-map", "dipole"):
        names = glfx.plan(scene(), sss=mode).names()
        assert ("light-depth[0]" in names) == (mode == "depth-map"), (mode, names)
        assert ("irradiance-map[0]" in names) == (mode == "dipole"), (mode, names)


def test_unknown_sss_mode_is_an_error():
    with pytest.raises(ValueError, match="sss"):
        glfx.plan(scene(), sss="texture-space")


# ----------------------------------------------------------------------------- formulas

def test_wrap_zero_is_lambert(gl):
    c = np.linspace(-1.0, 1.0, 201, dtype=np.float32)
    np.testing.assert_array_equal(optics.wrap_diffuse(c, 0.0), np.maximum(c, 0.0))
    np.testing.assert_allclose(glsl.evaluate("wrap_diffuse", n_dot_l=c, w=0.0), np.maximum(c, 0.0), atol=1e-7)


@pytest.mark.parametrize("w", [0.0, 0.3, 1.0])
def test_wrap_energy_and_hills_normalisation(w):
    mu = np.linspace(-1.0, 1.0, 200001)
    integral = lambda f: 2 * math.pi * np.trapezoid(f, mu)                      # over the sphere, d omega
    assert integral(optics.wrap_diffuse(mu, w)) == pytest.approx(math.pi * (1 + w), rel=1e-6)
    assert integral(sss.wrap_diffuse_normalised(mu, w)) == pytest.approx(math.pi, rel=1e-6)


def test_scatter_band_sits_at_the_terminator():
    D = np.linspace(0.0, 1.0, 1001)
    band = sss.scatter_band(D, 0.3)
    assert band[0] == 0.0 and D[np.argmax(band)] == pytest.approx(0.3) and band.max() == pytest.approx(1.0)
    assert np.all(band[D >= 0.6] == 0.0)


@pytest.mark.parametrize("sa,ssp,eta", [(0.05, 8.0, 1.3), (0.0014, 0.70, 1.3), (1.0, 1.0, 1.0), (0.01, 3.0, 2.0)])
def test_dipole_closed_form_total_equals_the_integral(sa, ssp, eta):
    co = sss.dipole_coefficients(np.full(3, sa), np.full(3, ssp), eta)
    r = np.concatenate([[0.0], np.geomspace(1e-6, 400.0 / max(co["sigma_tr"][0], 0.05), 40001)])
    rd = optics.dipole_rd(r, sa, ssp, eta)
    np.testing.assert_allclose(sss.dipole_profile(r, co["sigma_tr"], co["z_r"], co["z_v"], co["alpha_prime"])[:, 0],
                               rd, rtol=1e-12)
    total = np.trapezoid(rd * 2 * math.pi * r, r)
    closed = optics.dipole_total_reflectance(optics.reduced_albedo(sa, ssp), eta)
    assert total == pytest.approx(float(closed), rel=1e-5)
    part = np.array([np.trapezoid((rd * 2 * math.pi * r)[: k + 1], r[: k + 1]) for k in (5000, 20000, 30000)])
    cum = sss.dipole_cumulative(r[[5000, 20000, 30000]], co["sigma_tr"], co["z_r"], co["z_v"], co["alpha_prime"])[:, 0]
    np.testing.assert_allclose(cum, part, rtol=1e-5, atol=1e-12)


def test_monte_carlo_slab_conserves_energy_without_absorption():
    mc = ref.random_walk_slab(0.0, 4.0, g=0.3, eta=1.3, n_paths=3000, thickness=0.5, seed=3)
    out = mc["R_single"] + mc["R_multiple"] + mc["T"]
    assert out == pytest.approx(1.0 - mc["R_specular"], abs=0.02)
    assert mc["T"] > 0.1 and mc["R_multiple"] > 0.1


def test_dipole_total_against_the_monte_carlo_slab():
    # Measured here: the dipole's total matches the random walk's whole diffuse reflectance
    # (single + multiple scattering) within ~4% over the albedos of the lessons.
    mc = ref.random_walk_slab(0.2, 8.0, g=0.0, eta=1.3, n_paths=6000, seed=1)
    dipole = float(optics.dipole_total_reflectance(optics.reduced_albedo(0.2, 8.0), 1.3))
    assert mc["R_single"] + mc["R_multiple"] == pytest.approx(dipole, rel=0.04)
    assert mc["R_multiple"] < dipole


def test_no_nan_without_absorption_and_at_r_zero(gl):
    r = np.array([0.0, 1e-30, 1e-6, 1e-3, 1.0], np.float32)
    for value in (glsl.evaluate("dipole_rd", r=r, sigma_a=0.0, sigma_s_prime=1.0, eta=1.3),
                  optics.dipole_rd(r, 0.0, 1.0, 1.3)):
        assert np.all(np.isfinite(value)) and np.all(value > 0)
    co = {k: v.astype(np.float32) for k, v in sss.dipole_coefficients(np.zeros(3), np.ones(3), 1.3).items()}
    for fn in ("dipole_profile", "dipole_cumulative"):
        out = glsl.evaluate(fn, r=r, **co)
        assert np.all(np.isfinite(out)), fn
    clear = glfx.Translucent(sigma_a=0.0, sigma_s=5.0)
    for mode, opts in MAP_MODES + [("frostbite", {}), ("wrap", {})]:
        img = render(scene(clear, lights=(SIDE_BACK,)), mode, **opts)     # the renderer refuses NaN
        assert img.max() > 0.05, mode


# ----------------------------------------------------------------------------- thickness

def test_depth_map_path_is_the_sphere_chord(gl):
    from glfx.passes.sss import texel_size
    s = scene(lights=(glfx.Light(direction=(-1.0, 0.0, 0.0)),))          # lit from +x
    r = light_path_map(s, 0, W, W, sss_map_size=64)
    P, path = r["position"][r["mask"]], r["path"][r["mask"]]
    radius = np.linalg.norm(P, axis=1)
    chord = np.maximum(np.sqrt(np.maximum(radius ** 2 - P[:, 1] ** 2 - P[:, 2] ** 2, 0.0)) - P[:, 0], 0.0)
    texel = texel_size(s.objects[0], 64)
    back = (P[:, 0] < -0.3) & (np.hypot(P[:, 1], P[:, 2]) < 0.8)         # entry away from grazing
    assert back.sum() > 150 and path.max() > 1.8
    assert np.max(np.abs(path[back] - chord[back])) < texel
    assert np.median(np.abs(path[P[:, 0] > 0.3])) < texel                # lit side: about 0


def test_local_thickness_gpu_matches_trimesh_and_the_sphere(gl):
    ctx = glfx.context.default()
    sphere = trimesh.graph.smooth_shade(SPHERE, angle=np.radians(30))
    lt = local_thickness(ctx, sphere)
    assert np.all(np.abs(lt - ref.SPHERE_LOCAL_THICKNESS) < 3e-3)       # 4R/3, less the icosphere's sag
    torus = trimesh.graph.smooth_shade(meshes.torus(0.7, 0.3, 48, 24), angle=np.radians(30))
    idx = np.arange(0, len(torus.vertices), 97)
    cpu = ref.local_thickness_raycast(torus, idx, ref.cosine_directions(16))
    np.testing.assert_allclose(local_thickness(ctx, torus, rays=16)[idx], cpu, atol=1e-4)
    assert 0.3 < cpu.min() and cpu.max() < 0.7


# ----------------------------------------------------------------------------- images

def _interior(mask, px=2):
    """``mask`` less ``px`` pixels along its border (the silhouettes of mesh and exact sphere differ)."""
    m = mask.copy()
    for _ in range(px):
        m[1:-1, 1:-1] &= m[:-2, 1:-1] & m[2:, 1:-1] & m[1:-1, :-2] & m[1:-1, 2:]
        m[[0, -1]], m[:, [0, -1]] = False, False
    return m


@pytest.mark.parametrize("mode,oracle", [("wrap", ref.wrap_sphere_image), ("frostbite", ref.frostbite_sphere_image)])
def test_cheap_rungs_match_their_float64_twins(gl, mode, oracle):
    m = glfx.Translucent(ambient=0.2)
    for light in (FRONT, SIDE_BACK):
        img = render(scene(m, lights=(light,)), mode)
        want = oracle(CAMERA, W, W, m, [light])
        inner = _interior(ref.sphere_pixels(CAMERA, W, W)[0])
        err = np.abs(img - want)[inner]
        assert err.max() < 0.02 * want.max() + 2e-3, (mode, light, err.max())


@pytest.mark.parametrize("light", [FRONT, SIDE_BACK], ids=["front", "side-back"])
def test_dipole_rung_matches_the_dipole_reference(gl, light):
    m = glfx.Translucent()
    want = ref.dipole_sphere_image(CAMERA, W, W, m, [light])
    img = render(scene(m, lights=(light,)), "dipole")
    assert metrics.relative_rmse(img, want) < 0.06
    assert metrics.ssim(img, want) > 0.98
    cheap = render(scene(m, lights=(light,)), "wrap")
    assert metrics.relative_rmse(cheap, want) > 2 * metrics.relative_rmse(img, want)   # the ladder is ordered


@pytest.mark.parametrize("mode,opts,least", [m + (t,) for m, t in zip(MAP_MODES, (1e-5, 1e-3, 1e-3))],
                         ids=["depth-extinction", "depth-dipole", "dipole"])
def test_back_lit_sphere_glows_through_its_thin_edges(gl, mode, opts, least):
    # exp(-sigma_t s) (Green as printed) lets only a faint rim through: the unscattered beam
    rim, centre = regions()
    lum = luminance(render(scene(), mode, **opts))
    assert lum[rim].mean() > 2.0 * lum[centre].mean() and lum[rim].mean() > least, (lum[rim].mean(), lum[centre].mean())


@pytest.mark.parametrize("mode,opts", MAP_MODES + [("frostbite", {})],
                         ids=["depth-extinction", "depth-dipole", "dipole", "frostbite"])
def test_translucency_grows_as_sigma_t_falls(gl, mode, opts):
    mask = ref.sphere_pixels(CAMERA, W, W)[0]
    means = []
    for k in (2.0, 1.0, 0.5):                  # sigma_t scaled by k; the albedos stay the same
        m = glfx.Translucent(sigma_a=tuple(k * a for a in (0.05, 0.2, 0.6)), sigma_s=8.0 * k)
        means.append(luminance(render(scene(m), mode, **opts))[mask].mean())
    assert means[0] < means[1] < means[2], means


@pytest.mark.parametrize("mode", ["wrap", "depth-map", "dipole"])
def test_lights_add_up(gl, mode):
    a = render(scene(lights=(SIDE_BACK,)), mode)
    b = render(scene(lights=(FRONT,)), mode)
    both = render(scene(lights=(SIDE_BACK, FRONT)), mode)
    np.testing.assert_allclose(both, a + b, atol=2e-5 * max(1.0, float(both.max())))


def test_sss_beside_glass_renders_in_its_cube_map(gl):
    s = glfx.Scene(camera=CAMERA, environment=BLACK, lights=[SIDE_BACK],
                   objects=[glfx.Object(meshes.sphere(0.5, 3), glfx.Glass(), glfx.scenes.translate(-0.7, 0, 0)),
                            glfx.Object(meshes.sphere(0.5, 3), glfx.Translucent(), glfx.scenes.translate(0.7, 0, 0))])
    img = glfx.render(s, 32, 32, sss="dipole", cube_size=16)
    assert img[:, 16:].max() > 0.01 and img[:, :16].max() > 0.0
