"""Mitsuba 3 as a peer: the conversion's conventions, the new scenes, and the bench's ``--peers``.

The first half needs no Mitsuba: texel directions, a float64 twin of Mitsuba's envmap lookup
(written from ``src/emitters/envmap.cpp``) that must reproduce glfx's environment through the
derived half turn, the material mapping, the meshes, and the messages when Mitsuba is missing.
The second half renders with Mitsuba in a child process; it skips where Mitsuba is not
installed, and FAILS instead under ``GLFX_REQUIRE_PEERS=1`` (as ``.ci/run`` sets once it has
installed Mitsuba and libLLVM), so a broken peer cannot pass silently.
"""
import math
import os

import numpy as np
import pytest

import glfx
from glfx import envmap as envmaps, meshes, metrics, scenes
from glfx.peers import compare, convert, install


# ----------------------------------------------------------------------------- no Mitsuba needed

def mitsuba_envmap_lookup(img, d, rotate_deg):
    """Float64 twin of Mitsuba 3's envmap eval (envmap.cpp): ``v = R^-1 d``,
    ``uv = (atan2(v.x, -v.z) / 2pi, acos(v.y) / pi)``, shifted by half a texel, wrapped, scaled
    by ``(W, H - 1)`` over the map with its first column repeated at the end, bilinear."""
    h, w = img.shape[:2]
    data = np.concatenate([img, img[:, :1]], 1)
    a = math.radians(rotate_deg)
    rot = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    v = d @ rot          # R^T d = R^-1 d (rows)
    u = np.arctan2(v[..., 0], -v[..., 2]) / (2 * np.pi) - 0.5 / w
    u -= np.floor(u)
    x, y = u * w, np.arccos(np.clip(v[..., 1], -1, 1)) / np.pi * (h - 1)
    px, py = np.minimum(x.astype(int), w - 1), np.minimum(y.astype(int), h - 2)
    fx, fy = (x - px)[..., None], (y - py)[..., None]
    top = data[py, px] * (1 - fx) + data[py, px + 1] * fx
    bot = data[py + 1, px] * (1 - fx) + data[py + 1, px + 1] * fx
    return top * (1 - fy) + bot * fy


def test_texel_directions_are_mitsubas_rows_and_glfx_columns():
    d = convert.texel_directions(5)
    assert d.shape == (5, 10, 3)
    np.testing.assert_allclose(d[0, :, 1], 1.0, atol=1e-12)       # row 0: straight up
    np.testing.assert_allclose(d[-1, :, 1], -1.0, atol=1e-12)     # last row: straight down
    uv = envmaps.latlong_uv(d[2])                                 # the equator row
    np.testing.assert_allclose(uv[:, 0], (np.arange(10) + 0.5) / 10, atol=1e-12)
    np.testing.assert_allclose(uv[:, 1], 0.5, atol=1e-12)


def test_half_turn_makes_mitsubas_envmap_read_glfx_latlong(rng):
    env = glfx.Environment.procedural("studio")
    img = convert.bake_environment(env, 512).astype(np.float64)
    d = rng.normal(size=(4000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d = d[np.abs(d[:, 1]) > 0.2]                    # away from the horizon's fine checkers
    truth = envmaps.env_studio(d)
    got = mitsuba_envmap_lookup(img, d, convert.ENV_TO_WORLD_DEG)
    tm = metrics.tonemap
    assert np.sqrt(np.mean((tm(got) - tm(truth)) ** 2)) < 4e-3     # 512 rows: the bake's resolution
    wrong = mitsuba_envmap_lookup(img, d, 0.0)      # without the half turn: the panels swap sides
    assert np.sqrt(np.mean((tm(wrong) - tm(truth)) ** 2)) > 5e-2


def test_bake_of_a_latlong_map_follows_glfx_bilinear_lookup(rng):
    src = rng.uniform(0, 2, size=(16, 32, 3))
    env = glfx.Environment.latlong(src)
    img = convert.bake_environment(env, 8)
    np.testing.assert_allclose(img, envmaps.latlong_bilinear(src, convert.texel_directions(8)), rtol=1e-6)


def test_materials_map_to_mitsuba_plugins():
    m = meshes.sphere(0.5, 2)
    clear, amber = glfx.Glass(ior=1.5), glfx.Glass(ior=1.6, absorption_color=(0.5, 0.8, 1.0), absorption_depth=0.25)
    objs = [glfx.Object(m, clear), glfx.Object(m, amber), glfx.Object(m, glfx.Mirror((0.9, 0.8, 0.7))),
            glfx.Object(m, glfx.Diffuse((0.2, 0.4, 0.6))),
            glfx.Object(m, glfx.Translucent(sigma_a=(0.1, 0.2, 0.3), sigma_s=(4.0, 5.0, 6.0), g=0.4, ior=1.3))]
    d = convert.describe(glfx.Scene(objects=objs))
    assert d[0]["bsdf"] == {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0} and d[0]["medium"] is None
    assert d[1]["bsdf"]["int_ior"] == pytest.approx(1.6)
    st, albedo, g = d[1]["medium"]
    np.testing.assert_allclose(st, -np.log([0.5, 0.8, 1.0]) / 0.25, rtol=1e-12)   # sigma = -ln(colour)/depth
    np.testing.assert_array_equal(albedo, 0.0)
    assert d[2]["bsdf"]["type"] == "conductor" and d[2]["bsdf"]["material"] == "none"
    assert d[2]["bsdf"]["specular_reflectance"]["value"] == [0.9, 0.8, 0.7]
    assert d[3]["bsdf"]["type"] == "twosided" and d[3]["bsdf"]["bsdf"]["reflectance"]["value"] == [0.2, 0.4, 0.6]
    st, albedo, g = d[4]["medium"]
    np.testing.assert_allclose(st, [4.1, 5.2, 6.3])
    np.testing.assert_allclose(albedo, np.array([4.0, 5.0, 6.0]) / [4.1, 5.2, 6.3])
    assert g == 0.4 and d[4]["bsdf"]["int_ior"] == 1.3
    rough = convert.describe(glfx.Scene(objects=objs), roughness=0.02)      # lit by lights only
    assert rough[4]["bsdf"]["type"] == "roughdielectric" and rough[4]["bsdf"]["alpha"] == 0.02
    assert rough[0]["bsdf"]["type"] == "dielectric"                         # glass stays smooth


def test_nested_object_takes_the_surrounding_index_and_medium():
    outer = glfx.Object(meshes.sphere(1.0, 2), glfx.Glass(ior=1.5, absorption_color=(0.9, 0.9, 0.5)))
    inner = glfx.Object(meshes.sphere(0.4, 2), glfx.Glass(ior=1.33))
    inner.inside = outer                      # CONVENTIONS.md: Object(..., inside=other)
    d = convert.describe(glfx.Scene(objects=[outer, inner]))
    assert d[1]["bsdf"]["ext_ior"] == 1.5 and d[1]["outside"] == 0
    assert d[0]["bsdf"]["ext_ior"] == 1.0 and d[0]["outside"] is None
    stray = glfx.Object(meshes.sphere(0.2, 1), glfx.Glass())
    stray.inside = glfx.Object(meshes.sphere(), glfx.Glass())
    with pytest.raises(ValueError, match="not in this scene"):
        convert.describe(glfx.Scene(objects=[stray]))


def test_dispersive_glass_takes_one_index_per_channel():
    prism = scenes.builtin("prism")
    glass = prism.objects[0].material
    assert convert.dispersive(prism)
    iors = [convert.describe(prism, channel=c)[0]["bsdf"]["int_ior"] for c in (0, 1, 2)]
    assert iors == pytest.approx(list(glass.ior_channels()))
    assert iors[0] < iors[1] < iors[2]                                # normal dispersion: blue bends most
    assert convert.describe(prism)[0]["bsdf"]["int_ior"] == pytest.approx(glass.ior_d)


def test_unknown_material_is_named():
    class Glow(glfx.materials.Material):
        pass
    with pytest.raises(ValueError, match="no Mitsuba equivalent for material Glow"):
        convert.describe(glfx.Scene(objects=[glfx.Object(meshes.sphere(), Glow())]))


def test_world_mesh_applies_transform_and_keeps_outward_winding():
    t = np.diag([-2.0, 1.0, 1.0, 1.0])              # a mirroring transform
    t[:3, 3] = (1, 2, 3)
    v, n, f = convert.world_mesh(glfx.Object(meshes.sphere(1.0, 2), glfx.Glass(), t))
    tri = v[f]
    outward = np.einsum("ij,ij->i", np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), tri.mean(1) - (1, 2, 3))
    assert np.all(outward > 0)
    assert np.all(np.einsum("ij,ij->i", n, v - (1, 2, 3)) > 0)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)


def test_trefoil_tube_is_a_closed_38k_triangle_tube():
    m = meshes.trefoil()
    assert len(m.faces) == 38400 and m.is_watertight and m.volume > 0
    t = np.linspace(0, 2 * np.pi, 20001)
    c, _ = meshes._trefoil_curve(t)
    length = np.sum(np.linalg.norm(np.diff(c, axis=0), axis=1)) / 3.0
    assert m.volume == pytest.approx(np.pi * 0.15 ** 2 * length, rel=0.02)    # a tube: pi r^2 L
    n = np.asarray(m.vertex_normals)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-9)
    with pytest.raises(ValueError, match="cuts itself"):
        meshes.trefoil(tube=0.3)


def test_capsule_volume_and_normals():
    m = meshes.capsule(radius=0.3, height=0.9)
    assert m.is_watertight
    assert m.volume == pytest.approx(np.pi * 0.09 * 0.9 + 4 / 3 * np.pi * 0.027, rel=0.01)
    v, n = np.asarray(m.vertices), np.asarray(m.vertex_normals)
    assert np.all(np.einsum("ij,ij->i", n, v) > 0)
    assert meshes.capsule(radius=0.5, height=0.0).is_watertight


@pytest.mark.parametrize("name", ["knot", "knot_absorbing", "sphere_capsule"])
def test_new_scenes_draw_their_glass(gl, name):
    scene = scenes.builtin(name)
    img = glfx.render(scene, 64, 48, envmap="procedural")
    bg = glfx.render(glfx.Scene(camera=scene.camera, objects=[]), 64, 48, envmap="procedural")
    assert np.mean(np.any(np.abs(img - bg) > 0.02, axis=-1)) > 0.1


def test_time_to_ssim_interpolates_in_log_log():
    assert compare.time_to_ssim([10, 20, 40], [0.9, 0.96, 0.99], 0.96) == pytest.approx(20)
    t = compare.time_to_ssim([10, 20, 40], [0.9, 0.96, 0.99], 0.98)
    assert 20 < t < 40
    assert compare.time_to_ssim([10, 20], [0.9, 0.95], 0.98) is None
    assert compare.time_to_ssim([10, 20], [0.99, 0.995], 0.98) == 10


def test_fingerprint_follows_what_the_image_depends_on():
    a, b = scenes.builtin("sphere"), scenes.builtin("sphere")
    assert compare.fingerprint(a, 32, 24) == compare.fingerprint(b, 32, 24)
    b.objects[0].material = glfx.Glass(ior=1.6)
    assert compare.fingerprint(a, 32, 24) != compare.fingerprint(b, 32, 24)
    assert compare.fingerprint(a, 32, 24) != compare.fingerprint(a, 32, 24, spp=8)


def test_missing_mitsuba_says_how_to_install(monkeypatch):
    import importlib.util
    from glfx.peers import mitsuba
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "mitsuba" else real(n, *a))
    with pytest.raises(install.PeerUnavailable, match=r'pip install "glfx\[peers\]"'):
        mitsuba.check_available()


def test_missing_libllvm_says_how_to_get_it(monkeypatch, tmp_path, capsys):
    from glfx import cli
    from glfx.peers import mitsuba
    monkeypatch.setattr(mitsuba.importlib.util, "find_spec", lambda n, *a: object())
    monkeypatch.setattr(mitsuba, "find_libllvm", lambda: (None, [("/usr/lib/libLLVM-15.so", 15)]))
    with pytest.raises(install.PeerUnavailable, match="(?s)libLLVM >= 16.*glfx peers setup"):
        mitsuba.check_available()
    assert cli.main(["bench", "envmap", "--peers", "--quick", "--width", "8", "--height", "8", "--frames", "1",
                     "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "libLLVM >= 16" in err and "glfx peers setup" in err and "DRJIT_LIBLLVM_PATH" in err


def test_libllvm_versions_are_read_from_file_names():
    assert install._llvm_major("/x/libLLVM.so.19.1") == 19
    assert install._llvm_major("/usr/lib/x86_64-linux-gnu/libLLVM-15.so.1") == 15
    assert install._llvm_major("/usr/lib/llvm-17/lib/libLLVM-17.so") == 17


# ----------------------------------------------------------------------------- with Mitsuba

@pytest.fixture(scope="module")
def mitsuba_ready():
    p = install.probe()
    if not p["ok"]:
        if os.environ.get("GLFX_REQUIRE_PEERS") == "1":
            pytest.fail(f"GLFX_REQUIRE_PEERS=1 but Mitsuba cannot run: {p['problem']}")
        pytest.skip(f"Mitsuba peer not available: {p['problem']}")
    return p


BACKGROUND_CAMERAS = [
    (glfx.Camera(eye=(0, 0, 4), fov_y=40), 64, 48),                                      # the default view
    (glfx.Camera(eye=(0.3, 0.5, 4.0), target=(1, 0.8, 0), fov_y=50), 96, 40),             # wide, off axis
    (glfx.Camera(eye=(0, 0, 0), target=(0.35, 0.8, -0.5), fov_y=60), 48, 64),            # up at the sun, portrait
    (glfx.Camera(eye=(0, 0.5, 0), target=(0.1, -1, -0.3), up=(0, 0, -1), fov_y=70), 64, 48),  # down
]


@pytest.mark.parametrize("k", range(len(BACKGROUND_CAMERAS)))
def test_background_matches_glfx_above_50_db(gl, mitsuba_ready, k):
    from glfx import peers
    cam, w, h = BACKGROUND_CAMERAS[k]
    scene = glfx.Scene(camera=cam, objects=[])
    got = peers.render(scene, w, h, spp=1)
    want = glfx.render(scene, w, h, envmap="procedural")     # glfx's exact background
    assert got.shape == want.shape
    psnr = metrics.psnr(got, want)
    assert psnr > 50.0, f"camera {k}: PSNR {psnr:.1f} dB"
    flipped = metrics.psnr(got[::-1], want) if k != 3 else metrics.psnr(got[:, ::-1], want)
    assert flipped < 35.0, "the check would not see a flipped image"


def test_glass_sphere_matches_traced_within_mitsubas_noise(gl, mitsuba_ready):
    from glfx import peers
    w, h, spp = 64, 48, 128
    scene = scenes.glass_sphere()
    r = peers.sweep(scene, w, h, [spp, spp], [1, 2], warmup=False)
    a, b = r.images
    floor = metrics.ssim(a, b)                                  # seed to seed
    traced = glfx.render(scene, w, h, envmap="procedural", refraction="traced", trace_depth=16)
    agree = min(metrics.ssim(a, traced), metrics.ssim(b, traced))
    assert agree >= floor - 0.005, f"SSIM to traced {agree:.4f}, Mitsuba's own floor {floor:.4f}"
    single = glfx.render(scene, w, h, envmap="procedural", refraction="single")
    assert metrics.ssim(a, single) < agree - 0.01             # the check can tell a worse rung apart
    on = r.coverage > 0
    assert on.mean() > 0.2
    mean = (a + b) / 2
    ratio = mean[on].sum(0) / traced[on].sum(0)                # energy over the sphere, per channel
    np.testing.assert_allclose(ratio, 1.0, atol=0.02)


def test_bench_peers_measures_curve_and_reference_in_one_run(gl, mitsuba_ready, tmp_path, monkeypatch):
    from glfx import bench
    monkeypatch.setattr(compare, "cache_dir", lambda: tmp_path / "cache")     # references only
    monkeypatch.setattr(compare, "cache_dirs", lambda: [tmp_path / "cache"])
    scene = scenes.glass_sphere(subdivisions=2)
    rows = bench.run(["refraction"], width=32, height=24, frames=1, quick=True, out_dir=tmp_path / "out",
                     progress=False, scene=scene, peers={"budget": 4, "reference_spp": 16, "rounds": 1})
    (p,) = rows.peers
    assert p.curve.spp == [1, 2, 4] and all(t > 0 for t in p.curve.ms)
    assert p.curve.ssim[0] < p.curve.ssim[-1] <= 1.0
    assert 0.5 < p.reference.floor_ssim < 1.0 and not p.reference.cached
    assert all(0 < r["ssim_mitsuba"] <= 1 for r in rows)
    assert set(p.rung_ms) == {r["rung"] for r in rows} and all(t > 0 for t in p.rung_ms.values())
    md = (tmp_path / "out" / "bench.md").read_text()
    assert "Peers: Mitsuba 3" in md and "noise floor" in md
    assert (tmp_path / "out" / "peers.png").read_bytes()[:4] == b"\x89PNG"
    from glfx import figure_layout
    fig = compare.plot_figure(rows)                   # rungs by number, Mitsuba by spp: no label on another
    assert not [q for q in figure_layout.overlaps(fig) if "text" in q.split(" overlaps ")[0]]
    again = compare.reference(scene, 32, 24, 16)
    assert again.cached and np.array_equal(again.image, p.reference.image)


@pytest.mark.parametrize("lights", ["directional", "disc"])
def test_light_gives_lambert_irradiance(mitsuba_ready, lights):
    """Units: a diffuse sphere lit only by a Light (irradiance = colour), as Mitsuba's
    directional emitter or as the 2-degree disc glass and media need, is
    albedo / pi * E * cos(theta) at every pixel-centre hit, and the background is put back."""
    from glfx import peers
    from glfx.reference.rays import camera_rays
    w, h = 40, 30
    light = glfx.Light(direction=(-0.5, -0.6, -0.62), color=(2.0, 1.5, 1.0))
    albedo = np.array([0.8, 0.6, 0.4])
    scene = glfx.Scene(camera=glfx.Camera(eye=(0, 0, 3.5), fov_y=40), lights=[light],
                       objects=[glfx.Object(meshes.sphere(1.0, 6), glfx.Diffuse(tuple(albedo)))])
    got = peers.render(scene, w, h, spp=4 if lights == "directional" else 256, lighting="lights", lights=lights)
    d = camera_rays(scene.camera.eye, scene.camera.target, scene.camera.up, scene.camera.fov_y, w, h)
    o = np.asarray(scene.camera.eye)
    b = d @ o
    disc = b * b - (o @ o - 1.0)
    t = -b - np.sqrt(np.maximum(disc, 0))
    n = o + t[..., None] * d
    cos = np.maximum(0.0, -(n @ np.asarray(light.direction)))
    want = albedo / np.pi * np.asarray(light.color) * cos[..., None]
    inner = disc > 0.05                                       # away from the silhouette
    lit = inner & (cos > 0.05)
    assert lit.sum() > 100
    rtol = 0.02 if lights == "directional" else 0.05              # the disc: noise of 256 samples
    np.testing.assert_allclose(got[lit], want[lit], rtol=rtol, atol=2e-3)
    assert np.mean(got[lit]) == pytest.approx(np.mean(want[lit]), rel=0.01)
    dark = inner & (cos == 0) & (-(n @ np.asarray(light.direction)) < -0.1)
    np.testing.assert_allclose(got[dark], 0.0, atol=1e-6)           # the environment does not light it
    miss = disc < -0.05
    np.testing.assert_allclose(got[miss], envmaps.env_studio(d[miss]), rtol=1e-6)


def test_cli_peers_status_and_render(mitsuba_ready, tmp_path, capsys):
    from glfx import cli
    assert cli.main(["peers", "status"]) == 0
    assert "ready" in capsys.readouterr().out
    out = tmp_path / "s.npy"
    assert cli.main(["peers", "render", "sphere", "--width", "16", "--height", "12", "--spp", "2",
                     "--out", str(out)]) == 0
    img = np.load(out)
    assert img.shape == (12, 16, 3) and np.isfinite(img).all() and img.max() > 0.1
    assert cli.main(["peers", "render"]) == 2                      # no scene: a usage error


def test_direction_map_background_gives_each_pixels_ray(mitsuba_ready):
    """conformance.py's check, on Mitsuba's side: a lat-long map whose texels store their own
    direction, seen by Mitsuba's camera, decodes at every pixel to glfx's pixel-centre ray."""
    from glfx import peers
    w, h = 60, 36
    uv = np.stack(np.meshgrid((np.arange(256) + 0.5) / 256, (np.arange(128) + 0.5) / 128), -1)
    env = glfx.Environment.latlong(((envmaps.latlong_dir(uv) + 1) / 2).astype(np.float32))
    for cam in (glfx.Camera(eye=(0.3, 0.2, 0.1), target=(1.0, 0.6, 0.4), fov_y=75.0),
                glfx.Camera(eye=(0, 0, 0), target=(0.2, -1.0, 0.1), fov_y=90.0)):
        img = peers.render(glfx.Scene(camera=cam, environment=env, objects=[]), w, h, spp=1, env_height=1024)
        got = img.astype(np.float64) * 2 - 1
        got /= np.linalg.norm(got, axis=-1, keepdims=True)
        ang = np.degrees(np.arccos(np.clip(np.sum(got * cam.rays(w, h), -1), -1, 1)))
        assert np.percentile(ang, 99) < 1.0 and ang.max() < 3.0, (np.percentile(ang, 99), ang.max())
