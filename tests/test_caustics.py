"""Water caustics (glfx.caustics; PHYSICS.md section 7; slides "Caustics", "Water Caustics").

Measured on Mesa llvmpipe (64 x 64 floor, 1 m patch, the pool surface, sun at the zenith,
photons M = 1024 per side, grid 128, box filter 5, t = 0.37 s); the floors leave about 2x margin:

=================================  =========  ==========  =============================
mesh vs photons (box 5)            rel. err.  SSIM (-1EV) floor asserted
=================================  =========  ==========  =============================
geometry, depth 1 (folds)          0.0124     0.9990      rel <= 0.025, SSIM >= 0.995
geometry, depth 0.5                0.0043     0.9998      rel <= 0.01, SSIM >= 0.999
derivatives, depth 0.5             0.0051     0.9997      rel <= 0.01, SSIM >= 0.998
derivatives, depth 1               0.0993     0.9677      (shown: > 3x geometry's error)
=================================  =========  ==========  =============================

(A 35 degree sun: geometry 0.0165 / 0.0065, derivatives 0.21 / 0.031 at depths 1 / 0.5.)

Energy, sum E A_bin against E0 A mean((1 - F)(-l . N~)) (sigma = 0, periodic patch), zenith and
35 degree sun: geometry 4e-6 (depth 1) and 9e-5 (depth 2, many folds); photons 2e-4 (M = 512);
derivatives 2e-4 and 8e-3 at depth 0.5. Asserted: 1e-3, 1e-3 and 2e-2.
"""
import math

import numpy as np
import pytest

import glfx
from glfx import caustics as C
from glfx import glsl, metrics, optics

POOL = C.WaterSurface.pool(1.0)
T = 0.37
SUN_35 = (math.sin(math.radians(35)) * math.cos(math.radians(20)), -math.cos(math.radians(35)),
          math.sin(math.radians(35)) * math.sin(math.radians(20)))
LIGHTS = {"zenith": glfx.Light(), "sun 35 deg": glfx.Light(direction=SUN_35, color=(1.0, 0.9, 0.8))}


def tilted(tilt_deg, azimuth_deg):
    """Unit vectors tilted from +Y by tilt degrees, toward the azimuth (from +X to +Z)."""
    t, a = np.radians(tilt_deg), np.radians(azimuth_deg)
    return np.stack([np.sin(t) * np.cos(a), np.cos(t), np.sin(t) * np.sin(a)], axis=-1)


def rel_error(a, b):
    return float(np.abs(np.asarray(a, float) - b).mean() / np.mean(b))


@pytest.fixture(scope="module")
def photons_64():
    """Float64 photon references at 64 x 64, t = T, box 5, keyed by depth."""
    return {d: C.WaterCaustics(POOL, d, method="photons", photons=1024).render(64, 64, time=T, box=5)
            for d in (0.5, 1.0)}


# ----------------------------------------------------------------------------- flat water

def _flat_expected(light, sigma, depth, ior=C.N_WATER):
    l = np.asarray(light.direction)
    ci = -l[1]
    ct = math.sqrt(1 - (1 - ci * ci) / ior ** 2)
    F = float(optics.fresnel_exact(ci, 1.0, ior))
    return np.asarray(light.color) * (1 - F) * ci * np.exp(-np.asarray(sigma) * depth / ct)


@pytest.mark.parametrize("light", LIGHTS, ids=list(LIGHTS))
@pytest.mark.parametrize("method,area", [("mesh", "geometry"), ("mesh", "derivatives"), ("photons", "geometry"),
                                         ("gsc", "geometry")])
def test_flat_surface_gives_uniform_field(gl, method, area, light):
    L = LIGHTS[light]
    wc = C.WaterCaustics(C.WaterSurface.flat(), 1.0, light=L, method=method, area=area, photons=512)
    img = wc.render(64, 64)
    mean = img.mean(axis=(0, 1))
    spread = img.std(axis=(0, 1)) / mean
    if method == "gsc":   # sees the sun straight up everywhere, whatever the light's direction
        np.testing.assert_allclose(img, np.broadcast_to(L.color, img.shape), rtol=1e-6)
        return
    np.testing.assert_allclose(mean, _flat_expected(L, C.WATER_SIGMA, 1.0), rtol=2e-4 if method == "mesh" else 2e-2)
    # photons: jittered strata match the bins exactly only for a vertical sun (8 x 8 per bin)
    tol = 1e-4 if method == "mesh" else 1e-3 if light == "zenith" else 0.08
    assert spread.max() < tol, f"{method}: flat water is not uniform (relative spread {spread})"


def test_index_matched_water_gives_uniform_field(gl):
    """ior = 1: nothing bends, nothing reflects, so even a wavy surface leaves the sun uniform."""
    img = C.WaterCaustics(POOL, 1.0, ior=1.0, sigma=0.0).render(64, 64)
    np.testing.assert_allclose(img, 1.0, rtol=1e-4)


# ----------------------------------------------------------------------------- energy

def _energy_error(wc, size=64):
    return float(np.max(np.abs(C.floor_flux(wc.render(size, size, time=T), wc.size)
                               / wc.transmitted_flux(time=T) - 1.0)))


@pytest.mark.parametrize("light", LIGHTS, ids=list(LIGHTS))
@pytest.mark.parametrize("method,area,depth,tol", [("mesh", "geometry", 1.0, 1e-3), ("mesh", "geometry", 2.0, 1e-3),
                                                   ("mesh", "derivatives", 0.5, 2e-2),
                                                   ("photons", "geometry", 1.0, 1e-3)])
def test_energy_on_a_periodic_patch(gl, method, area, depth, tol, light):
    """sum E A_bin = E0 A mean((1 - F)(-l . N~)) with sigma = 0: E0 A mean(1 - F) at the zenith."""
    wc = C.WaterCaustics(POOL, depth, light=LIGHTS[light], method=method, area=area, sigma=0.0, photons=512)
    assert wc.periodic
    err = _energy_error(wc)
    assert err < tol, f"{method}/{area} at depth {depth}: floor flux off by {err:.3g} (tolerance {tol})"


def test_zenith_energy_is_e0_a_mean_one_minus_fresnel(gl):
    wc = C.WaterCaustics(POOL, 1.0, sigma=0.0)
    n = 256
    u = (np.arange(n) + 0.5) / n - 0.5
    x, z = np.meshgrid(u, u)
    N = POOL.normal(x, z, T)
    mean_T = np.mean(1 - optics.fresnel_exact(N[..., 1], 1.0, C.N_WATER))
    np.testing.assert_allclose(wc.transmitted_flux(time=T), mean_T, rtol=1e-9)
    np.testing.assert_allclose(C.floor_flux(wc.render(64, 64, time=T), 1.0), mean_T, rtol=1e-3)


# ----------------------------------------------------------------------------- mesh vs photons

@pytest.mark.parametrize("area,depth,rel_max,ssim_min", [("geometry", 1.0, 0.025, 0.995),
                                                         ("geometry", 0.5, 0.01, 0.999),
                                                         ("derivatives", 0.5, 0.01, 0.998)])
def test_mesh_matches_photon_histogram(gl, photons_64, area, depth, rel_max, ssim_min):
    """Same box filter (5 px) on both; also checks the time uniform against the twin's t."""
    ref = photons_64[depth]
    img = C.WaterCaustics(POOL, depth, method="mesh", area=area).render(64, 64, time=T, box=5)
    rel, s = rel_error(img, ref), metrics.ssim(img, ref, exposure=-1.0)
    assert rel <= rel_max and s >= ssim_min, f"{area}, depth {depth}: relative error {rel:.4f}, SSIM {s:.4f}"


@pytest.fixture(scope="module")
def photons_64_raw():
    """Unfiltered float64 photon references at 64 x 64 (256 photons a pixel), keyed by depth."""
    return {d: C.WaterCaustics(POOL, d, method="photons", photons=1024).render(64, 64, time=T) for d in (0.5, 1.0)}


@pytest.mark.parametrize("depth,grid,ssim_min,rel_max", [(1.0, 64, 0.99, 0.03), (0.5, 64, 0.99, 0.02),
                                                         (1.0, 32, 0.96, 0.10), (0.5, 32, 0.96, 0.06)])
def test_no_moire_at_the_default_grid(gl, photons_64_raw, depth, grid, ssim_min, rel_max):
    """Unfiltered, grid = map size (the default's ratio, 128 on 128): landing triangles about a
    pixel in size, where pixel-centre sampling with 2 x 2 splats drew rings of dark dots (SSIM
    0.915 / 0.944, mean error 0.12 / 0.042 at depth 1 / 0.5; grid 32: 0.889 / 0.879). The exact
    triangle-pixel footprint (caustics/pixel_coverage.glsl) leaves the mesh's own error."""
    ref = photons_64_raw[depth]
    img = C.WaterCaustics(POOL, depth, grid=grid).render(64, 64, time=T)
    s, rel = metrics.ssim(img, ref, exposure=-1.0), rel_error(img, ref)
    assert s >= ssim_min and rel <= rel_max, f"depth {depth}, grid {grid}: SSIM {s:.4f}, mean error {rel:.4f}"


def test_point_sampled_derivatives_are_noisy_at_cusps(gl, photons_64):
    """With folds (depth 1) a cusp sliver can cover a pixel centre and carry A0/A1 ~ 1e2..1e4:
    the derivative rung is then several times worse than the exact-footprint geometry rung."""
    ref = photons_64[1.0]
    errs = {a: rel_error(C.WaterCaustics(POOL, 1.0, area=a).render(64, 64, time=T, box=5), ref) for a in C.AREAS}
    assert errs["derivatives"] > 3 * errs["geometry"], errs


def test_geometry_and_derivative_ratios_agree_inside_large_triangles(gl):
    """Triangles larger than a pixel (grid 16 on 128 px, shallow floor): the same A0/A1 both ways
    inside a triangle; a pixel across triangle edges is the exact area-weighted mean of the
    triangles it straddles (box-filtered), where point sampling takes the one under its centre,
    so it lies within the point-sampled values of its 3 x 3 neighbourhood; the flux is the same."""
    d, g = (C.WaterCaustics(POOL, 0.3, grid=16, area=a).render(128, 128)[..., 0].astype(np.float64)
            for a in ("derivatives", "geometry"))
    assert abs(g.mean() / d.mean() - 1.0) < 1e-3
    assert np.median(np.abs(g - d)) < 1e-4 * d.max()                 # most pixels lie inside one triangle
    p = np.pad(d, 1, mode="edge")
    win = np.stack([p[i:i + 128, j:j + 128] for i in range(3) for j in range(3)])
    slack = 1e-3 * d.max()
    assert np.all(g >= win.min(0) - slack) and np.all(g <= win.max(0) + slack)


# ----------------------------------------------------------------------------- cusps and folds

@pytest.mark.parametrize("area", C.AREAS)
def test_no_nan_or_inf_at_cusps(gl, area):
    """Depth 2: a fifth of the floor lies inside folds; a 1-D wave focused exactly on the floor
    collapses whole strips of triangles to zero area."""
    wc = C.WaterCaustics(POOL, 2.0, area=area)
    img, sheets = wc.render(64, 64), wc.sheet_count(64, 64)
    assert np.isfinite(img).all() and img.min() >= 0
    assert sheets.max() >= 3 and np.all(sheets % 2 == 1), "folds expected: an odd number of sheets everywhere"
    k, A = 2 * np.pi / 0.25, 2e-3
    focal = C.N_WATER / ((C.N_WATER - 1) * A * k * k)         # paraxial focus under a crest
    line = C.WaterCaustics(C.WaterSurface([A], [0.25], [0.0], phases=[np.pi / 2]), focal, area=area, sigma=0.0)
    img = line.render(64, 64)
    assert np.isfinite(img).all() and img.max() <= line.max_ratio
    if area == "geometry":    # exact footprints keep the collapsed strips' flux; point samples mostly miss them
        assert img.max() > 3 * img.mean(), "the focus line should be bright"


def test_cusp_clamp_bounds_the_ratio(gl):
    """Each sheet's A0/A1 stops at max_ratio (the weight is <= 1 for a sun at the zenith), so a
    pixel is at most max_ratio times its number of sheets."""
    wc = C.WaterCaustics(POOL, 2.0, area="derivatives", max_ratio=5.0, sigma=0.0)
    img, sheets = wc.render(64, 64)[..., 0], wc.sheet_count(64, 64)
    assert np.all(img <= 5.0 * sheets * (1 + 1e-5)) and img.max() > 4.0
    assert math.isclose(C.etendue_limit(), (1.333 / math.sin(math.radians(0.265))) ** 2)


# ----------------------------------------------------------------------------- GSC

def test_gsc_is_not_energy_conserving(gl):
    """GSC answers "does this floor point see the sun?", not "how much flux lands here": its
    total is far below what enters the water and changes with the wave height, which the
    physical total does not."""
    totals = {}
    for scale in (0.5, 1.0):
        s = C.WaterSurface.pool(1.0, scale=scale)
        gsc = C.WaterCaustics(s, 1.0, method="gsc")
        mesh = C.WaterCaustics(s, 1.0, method="mesh", sigma=0.0)
        totals[scale] = (C.floor_flux(gsc.render(64, 64), 1.0)[0], C.floor_flux(mesh.render(64, 64), 1.0)[0],
                         mesh.transmitted_flux()[0])
    for scale, (g, m, e) in totals.items():
        assert abs(m / e - 1) < 1e-3
        assert abs(g / e - 1) > 0.5, f"scale {scale}: GSC total {g:.3f} vs {e:.3f} entering"
    assert totals[0.5][0] > 1.5 * totals[1.0][0], "GSC's total should fall as the waves grow"
    assert abs(totals[0.5][1] / totals[1.0][1] - 1) < 0.01


def test_gsc_uses_no_focusing_and_no_horizontal_travel(gl):
    """The floor depth does not change GSC's picture at all; the sun's direction does (issue 15:
    the slide fixes the sun at the zenith; the reverse ray now follows the sun's in-water ray)."""
    a = C.WaterCaustics(POOL, 0.5, method="gsc").render(48, 48)
    b = C.WaterCaustics(POOL, 3.0, method="gsc").render(48, 48)
    np.testing.assert_allclose(b, a, rtol=1e-6, atol=1e-7)
    sun = LIGHTS["sun 35 deg"]
    c = C.WaterCaustics(POOL, 0.5, method="gsc", light=sun).render(48, 48) / np.asarray(sun.color)
    assert 0.5 < c.mean() / a.mean() < 2.0, (c.mean(), a.mean())      # still lit: flat water sees the sun
    assert np.abs(c - a).mean() > 0.1 * a.mean()                        # but another picture


# ----------------------------------------------------------------------------- total internal reflection

def test_light_entering_water_cannot_undergo_tir(gl):
    """eta = 1/1.333 < 1: k = 1 - eta^2 (1 - cos^2) >= 1 - eta^2 > 0 for every lit facet."""
    rng = np.random.default_rng(7)
    n = 4096
    N = tilted(rng.uniform(0, 89.9, n), rng.uniform(0, 360, n))
    L = tilted(rng.uniform(0, 89.9, n), rng.uniform(0, 360, n)) * np.array([1.0, -1.0, 1.0])
    lit = np.sum(N * L, -1) < 0
    T = optics.refract(L[lit], N[lit], np.full(lit.sum(), 1 / C.N_WATER))
    assert np.all(np.linalg.norm(T, axis=-1) > 0.999), "refract returned the TIR zero vector"
    S = np.zeros((lit.sum(), 3))
    hit = glsl.evaluate("refract_to_floor", S=S, N=N[lit], light_dir=L[lit], eta=np.full(lit.sum(), 1 / C.N_WATER),
                        floor_y=np.full(lit.sum(), -1.0))
    w = glsl.evaluate("caustic_weight", light_dir=L[lit], N=N[lit], n_water=np.full(lit.sum(), C.N_WATER),
                      sigma=np.zeros((lit.sum(), 3)), path=np.ones(lit.sum()))
    assert np.isfinite(hit).all() and np.all(hit[:, 1] == -1.0)
    assert np.all(w > 0), "a lit facet transmits some light"


def test_gsc_reverse_ray_can_undergo_tir():
    """Water to air (eta = 1.333) is totally reflected beyond 48.6 degrees of tilt: no sun."""
    crit = math.degrees(optics.critical_angle(C.N_WATER, 1.0))
    assert abs(crit - 48.6) < 0.05
    angles = C.gsc_angle(tilted(np.array([crit - 0.5, crit + 0.5]), np.zeros(2)), C.N_WATER, (0.0, 1.0, 0.0))
    assert angles[0] < math.pi / 2 - 0.1 and angles[1] == C.GSC_NO_SUN


# ----------------------------------------------------------------------------- the surface

def test_surface_periodicity_and_twins():
    assert POOL.is_periodic(1.0) and not POOL.is_periodic(0.7)
    odd = C.WaterSurface([0.003, 0.002], [0.31, 0.23], [10.0, 75.0])
    assert not odd.is_periodic(1.0)
    x, z = np.meshgrid(np.linspace(-0.5, 0.5, 9), np.linspace(-0.5, 0.5, 9))
    np.testing.assert_allclose(POOL.height(x + 1.0, z - 2.0, T), POOL.height(x, z, T), atol=1e-12)
    eps = 1e-6      # the gradient is the height's derivative
    g = POOL.gradient(x, z, T)
    np.testing.assert_allclose((POOL.height(x + eps, z, T) - POOL.height(x - eps, z, T)) / (2 * eps), g[..., 0],
                               atol=1e-7)
    assert np.allclose(np.linalg.norm(POOL.normal(x, z, T), axis=-1), 1.0)


def test_non_periodic_surface_matches_photons(gl):
    """Wavelengths that do not tile the patch: both methods launch light from the whole region
    that can reach it (:meth:`WaterCaustics.reach`), so the edges are right too."""
    odd = C.WaterSurface([0.004, 0.003, 0.002], [0.31, 0.23, 0.17], [10.0, 75.0, 140.0], phases=[0.0, 1.0, 2.0])
    mesh = C.WaterCaustics(odd, 0.8, sigma=0.0)
    assert not mesh.periodic
    ref = C.WaterCaustics(odd, 0.8, sigma=0.0, method="photons", photons=512).render(48, 48, box=5)
    img = mesh.render(48, 48, box=5)
    assert rel_error(img, ref) < 0.03
    edges = np.r_[img[:3].ravel(), img[-3:].ravel(), img[:, :3].ravel(), img[:, -3:].ravel()]
    assert edges.mean() > 0.8, "light from outside the patch must land near its edges"


# ----------------------------------------------------------------------------- API, plans, compositing

def test_plans_name_their_passes():
    """The facade's passes are the pool scene's caustics passes, planned like every other effect."""
    names = {m: [p.name for p in C.WaterCaustics(POOL, 1.0, method=m).plan()] for m in C.METHODS}
    assert names == {"gsc": ["caustics-sun[1]", "caustics[1]"], "mesh": ["caustics[1]"],
                     "photons": ["caustics[1]"]}
    kinds = {m: [p.kind for p in C.WaterCaustics(POOL, 1.0, method=m).plan()] for m in C.METHODS}
    assert kinds == {"gsc": ["caustics-sun", "caustics-gsc"], "mesh": ["caustics-mesh"],
                     "photons": ["caustics-photons"]}
    geo = C.WaterCaustics(POOL, 1.0, area="geometry").plan()[0]
    assert geo.defines.get("CAUSTIC_AREA_GEOMETRY") and "caustics_mesh.geom" in geo.params["program"][-1]
    assert "no focusing" in C.WaterCaustics(POOL, 1.0, method="gsc").plan()[1].reason
    assert "photons" in C.WaterCaustics(POOL, 1.0, method="photons").plan()[0].reason


def test_a_pool_scene_plans_its_caustics():
    """glfx.plan explains a caustics scene pass by pass: the floor inside the water gets a caustic
    map and reads it; without a light, or out of the water, it gets none."""
    pool = glfx.scenes.builtin("pool")
    p = glfx.plan(pool)
    assert "caustics[1]" in p.names() and p.passes[p.names().index("caustics[1]")].kind == "caustics-mesh"
    floor = [q for q in p.find("surface") if q.object == 1][0]
    assert floor.defines.get("USE_CAUSTICS") and "caustics[1]" in floor.reads
    assert floor.params["textures"]["u_caustics"] == "caustics[1]"
    text = p.explain()
    assert "caustics[1]" in text and "wave grid" in text
    assert "caustics-sun[1]" in glfx.plan(pool, caustics="gsc").names()
    dark = glfx.Scene(camera=pool.camera, environment=pool.environment, objects=pool.objects)   # no light
    assert not any(n.startswith("caustics") for n in glfx.plan(dark).names())
    assert any("caustics='gsc' changes nothing" in n for n in glfx.plan(glfx.scenes.builtin("sphere"), caustics="gsc").notes)


def test_pool_floor_render_is_lit_by_its_caustic_map(gl):
    """The receiver's surface pass adds albedo / pi x E from the same map the facade reads:
    a camera under clear water looking down at the floor, against the map sampled in numpy."""
    wc = C.WaterCaustics(POOL, 1.0, sigma=0.0)
    cam = glfx.Camera(eye=(0.05, -0.55, 0.0), target=(0.05, -1.0, 0.0), up=(0.0, 0.0, -1.0), fov_y=40.0)
    scene = wc.scene(camera=cam)
    scene = glfx.Scene(camera=cam, environment=glfx.Environment.procedural("white"), objects=scene.objects,
                       lights=scene.lights)
    size, W = 128, 48
    img = glfx.render(scene, W, W, envmap="procedural", dynamic_cube="off", caustics_map_size=size)
    from glfx.passes.gbuffer import render_gbuffer
    gb = render_gbuffer(scene, W, W)
    E = wc.render(size, size)
    x0, z0, L = wc.patch
    u, v = (gb["position"][..., 0] - x0) / L, (gb["position"][..., 2] - z0) / L
    floor = gb["mask"] & (np.abs(gb["position"][..., 1] + 1.0) < 1e-4) & (u > 0.05) & (u < 0.95) & (v > 0.05) & (v < 0.95)
    assert floor.sum() > 0.8 * W * W                      # the camera sees the floor
    albedo = np.asarray(scene.objects[1].material.color)
    want = albedo * (1.0 + C.patch_bilinear(E.astype(np.float64), u, v) / np.pi)
    err = np.abs(img[floor] - want[floor]) / want[floor]
    assert np.percentile(err, 99) < 0.02, float(np.percentile(err, 99))
    caustic = img[floor][:, 1] - albedo[1]
    assert caustic.max() > 3.0 * np.median(caustic) > 0.0   # bright lines: the map is really there


def test_floor_image_lights_the_tiles(gl):
    flat = C.WaterCaustics(C.WaterSurface.flat(), 1.0, sigma=0.0)
    cam = glfx.Camera(eye=(0.0, -0.5, 0.0), target=(0.0, -1.0, 0.0), up=(0.0, 0.0, -1.0), fov_y=30.0)
    img = flat.floor_image(32, 32, camera=cam, ambient=0.1, albedo=np.full((4, 4, 3), 0.5))
    expect = 0.5 / np.pi * (_flat_expected(glfx.Light(), 0.0, 1.0) + 0.1)
    np.testing.assert_allclose(img, np.broadcast_to(expect, img.shape), rtol=1e-4)
    wavy = C.WaterCaustics(POOL, 1.0).floor_image(64, 48)
    assert wavy.shape == (48, 64, 3) and np.isfinite(wavy).all() and wavy.max() > 3 * np.median(wavy)
    with pytest.raises(ValueError, match="under the water"):
        flat.floor_image(8, 8, camera=glfx.Camera(eye=(0, 1, 1), target=(0, -1, 0)))


@pytest.mark.parametrize("kwargs,match", [
    (dict(grid=1), "grid"), (dict(grid=2.5), "grid"), (dict(depth=0.0), "depth"), (dict(depth=-1.0), "depth"),
    (dict(depth=0.005), "largest height"), (dict(ior=0.0), "ior"), (dict(ior=-1.3), "ior"), (dict(ior=0.9), "ior"),
    (dict(ior=float("nan")), "ior"), (dict(sigma=-0.1), "sigma"), (dict(sigma=(1, 2)), "sigma"),
    (dict(method="caustic"), "method"), (dict(area="pixels"), "area"), (dict(size=0.0), "size"),
    (dict(photons=1), "photons"), (dict(max_ratio=0.0), "max_ratio"), (dict(sun_radius=3.0), "sun_radius"),
    (dict(light=glfx.Light(direction=(0, 1, 0))), "downward"), (dict(light=glfx.Light(direction=(1, -0.01, 0))),
                                                                 "downward"),
])
def test_bad_input_is_a_clear_value_error(kwargs, match):
    args = dict(surface=POOL, depth=1.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        C.WaterCaustics(**args)


def test_bad_render_and_surface_input():
    wc = C.WaterCaustics(POOL, 1.0)
    for bad in (dict(width=0, height=8), dict(width=8, height=8.0), dict(width=8, height=8, time=float("inf")),
                dict(width=8, height=8, box=2)):
        with pytest.raises(ValueError):
            wc.render(**bad)
    with pytest.raises(ValueError, match="method='mesh'"):
        C.WaterCaustics(POOL, 1.0, method="gsc").sheet_count(8, 8)
    with pytest.raises(TypeError):
        C.WaterCaustics("waves", 1.0)
    for bad, match in ((lambda: C.WaterSurface([0.01], [0.0], [0.0]), "wavelengths"),
                       (lambda: C.WaterSurface([-0.01], [1.0], [0.0]), "amplitudes"),
                       (lambda: C.WaterSurface([0.01, 0.01], [1.0], [0.0, 0.0]), "one per wave"),
                       (lambda: C.WaterSurface([0.01], [1.0], [(0.0, 0.0)]), "non-zero"),
                       (lambda: C.WaterSurface.tiled(1.0, [(0, 0)], [0.01]), "not a wave")):
        with pytest.raises(ValueError, match=match):
            bad()


def _grout_brute(x, w, half, n=200_001):
    """Coverage of [x - w/2, x + w/2] by the lines |t - k| < half: the midpoint rule over n points."""
    t = x + w * ((np.arange(n) + 0.5) / n - 0.5)
    return float((np.abs(t - np.round(t)) < half).mean())


def test_grout_coverage_is_the_box_filtered_line_pattern(rng):
    """glfx.caustics.pool.grout_coverage (the analytic "filtered grid") against the midpoint rule
    over 200001 points of each footprint: random x and widths from 1e-3 to 50 tiles, and the hard
    cases: footprint 0 (a point sample), footprint >> a tile (the lines' average 2 half), a point
    exactly on a line's edge or centre, far from the origin and negative. Tolerance 2e-5 (the
    midpoint rule's error: two edges per tile crossed, 1/n each, relative to the width)."""
    from glfx.caustics.pool import GROUT_HALF_WIDTH as half, grout_coverage
    x = rng.uniform(-20, 20, 200)
    w = 10 ** rng.uniform(-3, 1.7, 200)
    got = grout_coverage(x, w)
    want = np.array([_grout_brute(a, b, half) for a, b in zip(x, w)])
    tol = 2e-5 + 4.0 / 200_001 * (1 + w)
    assert np.all(np.abs(got - want) <= tol), np.abs(got - want).max()
    # footprint 0: the point sample (a point on a line's edge is tile, its centre grout)
    assert list(grout_coverage(np.array([0.0, half, -half, half - 1e-9, 0.5, 3.0, -7.0 + half]), 0.0)) == \
        [1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0]
    # footprint >> a tile: the average of the lines, whatever x (1000 whole tiles: exact)
    assert np.allclose(grout_coverage(rng.uniform(-5, 5, 50), 1000.0), 2 * half, rtol=0, atol=1e-12)
    assert np.allclose(grout_coverage(rng.uniform(-5, 5, 50), 1e6 + 0.37), 2 * half, atol=1e-6)
    # a footprint one line wide, centred on a line, sees only grout; centred on its edge, half
    assert grout_coverage(0.0, 2 * half) == pytest.approx(1.0, abs=1e-12)
    assert grout_coverage(half, 2 * half) == pytest.approx(0.5, abs=1e-12)
    assert grout_coverage(1e6 + half, 2 * half) == pytest.approx(0.5, abs=1e-9)
    c = grout_coverage(x, 10 ** rng.uniform(-12, 3, 200))
    assert np.all(np.isfinite(c)) and c.min() >= 0 and c.max() <= 1


def test_pool_tiles_point_sampled_are_the_old_tiles_and_far_ones_their_average(rng):
    from glfx.caustics.pool import GROUT_ALBEDO, TILE_ALBEDO, pool_tiles
    u, v = rng.random(5000), rng.random(5000)
    fu, fv = np.mod(u * 8, 1.0), np.mod(v * 8, 1.0)
    grout = (np.minimum(fu, 1 - fu) < 0.03) | (np.minimum(fv, 1 - fv) < 0.03)
    assert np.allclose(pool_tiles(u, v), np.where(grout[..., None], GROUT_ALBEDO, TILE_ALBEDO), atol=1e-15)
    g = 1 - (1 - 0.06) ** 2                          # lines along u and v: their union's share
    far = pool_tiles(u, v, footprint=np.full((5000, 2), 100.0))
    assert np.allclose(far, np.asarray(TILE_ALBEDO) + g * (np.asarray(GROUT_ALBEDO) - TILE_ALBEDO), atol=1e-12)


def test_patch_mipmapped_is_bilinear_up_close_and_the_mean_far_away(rng):
    from glfx.caustics.pool import patch_bilinear, patch_mipmapped
    img = rng.random((16, 16, 3))
    u, v = rng.random(300), rng.random(300)
    du, dv = np.zeros((300, 2)), np.zeros((300, 2))
    du[:, 0], dv[:, 1] = 0.5 / 16, 0.5 / 16         # half a texel along x and y: level 0, one tap
    assert np.allclose(patch_mipmapped(img, u, v, du, dv), patch_bilinear(img, u, v), atol=1e-12)
    assert np.allclose(patch_mipmapped(img, u, v, 40 * du, 40 * dv), img.mean(axis=(0, 1)), atol=1e-12)
    # a footprint 8 texels long and 1 wide: 8 taps along it, level 0, so the mean of 8 bilinear taps
    du[:, 0], dv[:, 1] = 8 / 16, 1 / 16
    taps = np.mean([patch_bilinear(img, u + ((i + 0.5) / 8 - 0.5) * 0.5, v) for i in range(8)], axis=0)
    assert np.allclose(patch_mipmapped(img, u, v, du, dv), taps, atol=1e-12)


def test_pool_floor_at_the_horizon_does_not_alias(gl):
    """Issue 12: floor_image's far rows (the top quarter, where a pixel covers many tiles) against
    a 16 x 16 point-sampled reference: mean |error| / mean below 0.12 with 2 x 2 samples and below
    0.15 with one sample per pixel, filtered over each sample's footprint (grout box filtered,
    caustic map mipmapped, anisotropic). The point-sampled 2 x 2 image (the old floor_image) is
    off by about 0.4 there: the tiles and caustics shimmered. Measured: filtered 2x2 0.067,
    1x1 0.095, old 2x2 0.386 (point-sampled 1x1 0.49); near rows 0.006 (old 0.026)."""
    wc = C.WaterCaustics(POOL, 1.0, grid=128)
    w, h = 160, 100
    ref = wc.floor_image(w, h, samples=16, filtered=False)
    far = slice(0, 24)

    def err(img):
        return float(np.abs(img[far] - ref[far]).mean() / ref[far].mean())

    old = err(wc.floor_image(w, h, samples=2, filtered=False))
    two, one = err(wc.floor_image(w, h)), err(wc.floor_image(w, h, samples=1))
    assert two < 0.12 and one < 0.15 and old > 3 * two, (two, one, old)
    near = slice(60, 100)                            # up close the filters change little
    assert np.abs(wc.floor_image(w, h)[near] - ref[near]).mean() / ref[near].mean() < 0.03
