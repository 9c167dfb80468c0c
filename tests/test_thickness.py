"""Thickness passes and Beer-Lambert absorption (issue 4; PHYSICS.md section 5).

Every GPU thickness map is held to the float64 ray-cast oracle (``glfx.reference``) on the
same mesh, and the sphere also to the analytic chord 2 R cos(theta_i). The single-interface
glass model these renders use (``refraction="single"``) is: one Fresnel reflection at the
entry, the environment along the refracted direction, attenuated by exp(-sigma d) over the
VIEW ray's thickness d, no exit interface. In a white furnace a sphere's pixel is therefore
F(theta_i) + (1 - F(theta_i)) exp(-sigma d), and the centre pixel R0 + (1 - R0) exp(-sigma 2R).
"""
import warnings

import numpy as np
import pytest
import trimesh

import glfx
from glfx import glsl, meshes, optics
from glfx import thickness as twins
from glfx.passes.thickness import (choose_mode, raycast_thickness_map, render_with_thickness,
                                   thickness_map)
from glfx.reference import camera_rays, fresnel_exact, ray_hits, raycast_thickness, sphere_chord

W = H = 64
AMBER = dict(absorption_color=(0.6, 0.3, 0.1), absorption_depth=1.0)
EXACT = 1e-4          # GPU (float32) against the float64 oracle, world units
MODES = ("two-pass", "peel", "additive", "kbuffer")


def _scene(mesh, eye=(0.0, 0.0, 4.0), target=(0.0, 0.0, 0.0), transform=None, env=None, glass=None, fov=40.0):
    return glfx.Scene(camera=glfx.Camera(eye=eye, target=target, fov_y=fov),
                      environment=env or glfx.Environment.procedural("studio"),
                      objects=[glfx.Object(mesh, glass or glfx.Glass(**AMBER), transform)])


def _tilt(deg):
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    m = np.eye(4)
    m[1:3, 1:3] = [[c, -s], [s, c]]
    return m


def _open_box():
    """A unit box without its -Z face: seen from +Z, the back face is missing."""
    b = meshes.box()
    return trimesh.Trimesh(b.vertices, b.faces[b.face_normals[:, 2] > -0.5], process=False)


SCENES = {
    "sphere": lambda: _scene(meshes.sphere()),
    "box": lambda: _scene(meshes.box(), eye=(1.5, 1.2, 3.0)),
    "torus": lambda: _scene(meshes.torus(0.8, 0.3), transform=_tilt(15.0)),
    "wine_glass": lambda: _scene(meshes.wine_glass(), eye=(0.0, 3.0, 1.2), target=(0.0, 0.1, 0.0), fov=38.0),
}


@pytest.fixture(scope="module")
def oracle():
    cache = {}

    def get(name):
        if name not in cache:
            s = SCENES[name]()
            cache[name] = (s, raycast_thickness_map(s, 0, W, H))
        return cache[name]
    return get


# ----------------------------------------------------------------------------- the plan

def test_no_thickness_pass_when_nothing_absorbs():
    clear = [glfx.Glass(), glfx.Glass(absorption_color=(1.0, 1.0, 1.0)), glfx.Mirror()]
    for m in clear:
        p = glfx.plan(_scene(meshes.torus(), glass=m))
        assert "thickness" not in p.kinds, f"{m}: {p.names()}"
        surf = p.find("surface")[0]
        assert not any(k.startswith("THICKNESS_") for k in surf.defines)
        assert "u_thickness" not in surf.params.get("textures", {})


@pytest.mark.parametrize("name,expected", [("sphere", "two-pass"), ("box", "two-pass"),
                                           ("torus", "additive"), ("wine_glass", "additive")])
def test_auto_mode_follows_the_mesh(name, expected):
    p = glfx.plan(SCENES[name]())
    th, surf = p.find("thickness")[0], p.find("surface")[0]
    assert th.params["mode"] == expected
    assert surf.defines[f"THICKNESS_{expected.upper().replace('-', '_')}"]
    assert surf.params["textures"]["u_thickness"] == "thickness[0]"
    assert "thickness[0]" in th.writes and "thickness[0]" in surf.reads
    assert p.names().index("thickness[0]") < p.names().index("surface[0]")


def test_open_mesh_auto_peels_with_a_clear_warning():
    with pytest.warns(UserWarning, match="open .*peel.*unpaired"):
        p = glfx.plan(_scene(_open_box()))
    assert p.find("thickness")[0].params["mode"] == "peel"
    with pytest.warns(UserWarning, match="additive thickness needs a closed mesh"):
        glfx.plan(_scene(_open_box()), thickness="additive")


def test_options_choose_the_mode_and_layers():
    s = SCENES["torus"]()
    p = glfx.plan(s, thickness="peel", peel_layers=6)
    assert p.find("thickness")[0].defines == {"THICKNESS_PEEL": True, "PEEL_LAYERS": 6}
    p = glfx.plan(s, thickness="kbuffer", peel_layers=8)
    assert p.find("thickness")[0].defines["KBUFFER_K"] == 8
    with pytest.raises(ValueError, match="thickness"):
        glfx.plan(s, thickness="three-pass")
    with pytest.raises(ValueError, match="not one of"):
        choose_mode(s.objects[0], "depth")


def test_each_absorbing_object_gets_its_own_thickness():
    s = glfx.Scene(objects=[glfx.Object(meshes.sphere(0.5), glfx.Glass(**AMBER), _tilt(0.0)),
                            glfx.Object(meshes.box(0.5), glfx.Glass()),
                            glfx.Object(meshes.torus(0.5, 0.2), glfx.Glass(**AMBER))])
    p = glfx.plan(s)
    assert [t.name for t in p.find("thickness")] == ["thickness[0]", "thickness[2]"]
    assert [x.params.get("textures", {}).get("u_thickness") for x in p.find("surface")] == \
        ["thickness[0]", None, "thickness[2]"]


# ----------------------------------------------------------------------------- float64 rules

def test_pairing_rule_reproduces_the_raycast_oracle():
    """resolve_crossings (the GPU walk's twin) on the oracle's own crossings = raycast_thickness."""
    s = SCENES["wine_glass"]()
    m, cam = s.objects[0].mesh, s.camera
    dirs = camera_rays(cam.eye, cam.target, cam.up, cam.fov_y, 48, 48).reshape(-1, 3)
    ray, t, sign = ray_hits(m, np.asarray(cam.eye), dirs)
    rank = np.arange(len(ray)) - np.searchsorted(ray, ray)
    crossings = np.zeros((len(dirs), rank.max() + 1))
    crossings[ray, rank] = sign * t
    assert rank.max() + 1 >= 6, "the view should cross at least 6 surfaces somewhere"
    exact = raycast_thickness(m, np.asarray(cam.eye), dirs)
    np.testing.assert_allclose(twins.resolve_crossings(crossings), exact, atol=1e-12)
    two = twins.two_pass_thickness(np.where(crossings[:, 0] < 0, -crossings[:, 0], 0.0),
                                   np.abs(crossings).max(axis=1), 0.0)
    assert np.all(two >= exact - 1e-12) and (two - exact).max() > 0.3, "two-pass overestimates the cavity"


def test_kbuffer_keys_sort_by_distance_then_facing():
    t = np.float32([0.5, 0.5, 2.0, 1e-3])
    keys = twins.kbuffer_key(t, [False, True, True, False])
    order = np.argsort(keys)
    assert list(order) == [3, 1, 0, 2]
    np.testing.assert_allclose(twins.kbuffer_crossing(keys), [0.5, -0.5, -2.0, 1e-3], rtol=2.4e-7)
    assert twins.kbuffer_crossing(twins.KBUFFER_EMPTY) == 0.0


# ----------------------------------------------------------------------------- against the oracle

def test_sphere_every_mode_matches_oracle_and_chord(gl, oracle):
    s, ref = oracle("sphere")
    cam = s.camera
    d = camera_rays(cam.eye, cam.target, cam.up, cam.fov_y, W, H)
    b = np.linalg.norm(np.cross(d, -np.asarray(cam.eye)), axis=-1)
    chord = sphere_chord(b, 1.0)                       # 2 R cos(theta_i)
    for mode in MODES:
        r = thickness_map(s, 0, W, H, mode, 2)
        assert r.thickness.dtype == np.float32 and r.thickness.shape == (H, W)
        assert np.abs(r.thickness - ref).max() < EXACT, mode
        # the icosphere's faces lie inside the sphere: chords shorten by the sagitta (< 0.006 here)
        assert np.abs(r.thickness - chord)[b < 0.95].max() < 6e-3, mode
        assert abs(r.thickness[H // 2, W // 2] - 2.0) < 6e-3


def test_box_every_mode_is_exact(gl, oracle):
    s, ref = oracle("box")
    for mode in MODES:
        assert np.abs(thickness_map(s, 0, W, H, mode, 2).thickness - ref).max() < EXACT, mode


@pytest.mark.parametrize("name,exact_k", [("torus", 4), ("wine_glass", 8)])
def test_non_convex_two_pass_wrong_peel_converges_additive_exact(gl, oracle, name, exact_k):
    s, ref = oracle(name)
    two = thickness_map(s, 0, W, H, "two-pass").thickness
    assert np.all(two >= ref - EXACT), "two-pass can only add the air between the shells"
    assert (two - ref).max() > 0.3, "the convex assumption must visibly fail here"
    errors = [np.abs(thickness_map(s, 0, W, H, "peel", k).thickness - ref).max() for k in (1, 2, 4, 8)]
    assert all(a >= b - 1e-6 for a, b in zip(errors, errors[1:])), errors
    assert errors[0] > 0.3 and errors[[1, 2, 4, 8].index(exact_k)] < EXACT, errors
    assert np.abs(thickness_map(s, 0, W, H, "additive").thickness - ref).max() < EXACT
    kb = thickness_map(s, 0, W, H, "kbuffer", 8)
    assert np.abs(kb.thickness - ref).max() < EXACT
    assert kb.count.max() <= 8, "no pixel overflowed the k-buffer"


def test_peeled_layers_are_the_oracle_layers(gl, oracle):
    s, _ = oracle("wine_glass")
    m, cam = s.objects[0].mesh, s.camera
    dirs = camera_rays(cam.eye, cam.target, cam.up, cam.fov_y, W, H)
    ray, t, sign = ray_hits(m, np.asarray(cam.eye), dirs.reshape(-1, 3))
    rank = np.arange(len(ray)) - np.searchsorted(ray, ray)
    exp_t = np.full((8, H * W), np.nan)
    exp_s = np.zeros((8, H * W), np.int8)
    keep = rank < 8
    exp_t[rank[keep], ray[keep]] = t[keep]
    exp_s[rank[keep], ray[keep]] = sign[keep]
    for mode in ("peel", "kbuffer"):
        r = thickness_map(s, 0, W, H, mode, 8)
        assert r.layers.shape == (8, H, W)
        got_t, got_s = r.layers.reshape(8, -1), r.facing.reshape(8, -1)
        np.testing.assert_array_equal(np.isnan(got_t), np.isnan(exp_t), err_msg=mode)
        both = ~np.isnan(exp_t)
        assert np.abs(got_t[both] - exp_t[both]).max() < EXACT, mode
        np.testing.assert_array_equal(got_s, exp_s, err_msg=mode)
    two = thickness_map(s, 0, W, H, "two-pass")
    assert two.layers.shape == (2, H, W) and np.all(two.facing[0][two.count > 0] == -1)


# ----------------------------------------------------------------------------- hard cases

def test_zero_thickness_gives_exactly_the_clear_glass(gl):
    """peel_layers=1 finds no leaving layer, so d = 0 everywhere and T = 1 exactly."""
    s_abs, s_clear = _scene(meshes.sphere()), _scene(meshes.sphere(), glass=glfx.Glass())
    assert thickness_map(s_abs, 0, W, H, "peel", 1).thickness.max() == 0.0
    np.testing.assert_array_equal(glfx.render(s_abs, W, H, thickness="peel", peel_layers=1),
                                  glfx.render(s_clear, W, H))


def test_small_negative_thickness_is_clamped(gl):
    assert float(glsl.evaluate("two_pass_thickness", t_front=3.0, t_back=np.float32(3.0) - 2.4e-7,
                               start_inside=0.0)) == 0.0
    T = glsl.evaluate("beer_lambert", sigma=np.array([1.0, 5.0, 50.0]), d=-1e-7)
    np.testing.assert_array_equal(T, [1.0, 1.0, 1.0])
    assert float(glsl.evaluate("additive_thickness", acc=np.array([-1e-7, 0.0]), t_ref=4.0,
                               start_inside=0.0)) == 0.0


def test_missing_back_face_open_mesh_defined_result(gl):
    s = _scene(_open_box(), eye=(0.0, 0.3, 3.0))
    cam = s.camera
    dirs = camera_rays(cam.eye, cam.target, cam.up, cam.fov_y, W, H).reshape(-1, 3)
    ray, _, _ = ray_hits(s.objects[0].mesh, np.asarray(cam.eye), dirs)
    only_front = (np.bincount(ray, minlength=W * H) == 1).reshape(H, W)
    assert only_front.sum() > 100, "rays leaving through the missing face"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        maps = {mode: thickness_map(s, 0, W, H, mode, 4).thickness for mode in MODES}
        with pytest.warns(UserWarning, match="open"):
            img = glfx.render(s, W, H)
    for mode, d in maps.items():
        assert np.all(np.isfinite(d)) and d.min() >= 0.0, mode
        assert np.all(d[only_front] == 0.0), f"{mode}: an unpaired entering layer must add nothing"
        np.testing.assert_allclose(d, maps["peel"], atol=EXACT, err_msg=mode)
    assert maps["peel"].max() > 0.5, "rays leaving through the bottom face are paired and counted"
    assert np.all(np.isfinite(img))


@pytest.mark.parametrize("mesh,eye,target", [
    (meshes.sphere(), (0.1, 0.0, 0.3), (0.0, 0.0, -1.0)),
    (meshes.torus(0.8, 0.3), (0.8, 0.05, 0.0), (0.8, 0.05, -1.0)),
], ids=["sphere", "torus"])
def test_camera_inside_counts_from_the_eye(gl, mesh, eye, target):
    s = _scene(mesh, eye=eye, target=target, fov=60.0)
    ref = raycast_thickness_map(s, 0, W, H)
    assert ref.min() > 0.0, "every ray starts inside"
    for mode in MODES:
        r = thickness_map(s, 0, W, H, mode, 4)
        assert r.start_inside, mode
        assert np.abs(r.thickness - ref).max() < EXACT, mode
    img = glfx.render(s, W, H)
    assert np.all(np.isfinite(img)) and img.max() > 0.0


def test_mirrored_transform_keeps_faces_straight(gl):
    flip = np.diag([-1.0, 1.0, 1.0, 1.0]) @ _tilt(50.0)
    s = _scene(meshes.wine_glass(), eye=(0.4, 1.5, 3.5), transform=flip)
    ref = raycast_thickness_map(s, 0, W, H)
    for mode in ("peel", "additive", "kbuffer"):
        err = np.abs(thickness_map(s, 0, W, H, mode, 8).thickness - ref)
        # two pixels here sit on a stem edge where rasteriser and ray caster pick different triangles
        assert np.mean(err < EXACT) > 0.999 and err.max() < 2e-3, mode
    two = thickness_map(s, 0, W, H, "two-pass").thickness
    assert np.all(two >= ref - EXACT) and two.max() > 0.5, "front and back faces found, not swapped"


def test_huge_sigma_d_no_nan_no_denormal(gl):
    glass = glfx.Glass(absorption_color=(1e-4, 1e-4, 1e-4), absorption_depth=1e-3)   # sigma*d ~ 2e4
    s = _scene(meshes.sphere(), env=glfx.Environment.procedural("white"), glass=glass)
    img = glfx.render(s, 65, 65, envmap="procedural")
    tiny = np.finfo(np.float32).tiny
    assert np.all(np.isfinite(img)) and not np.any((img != 0) & (np.abs(img) < tiny))
    R0 = optics.fresnel_r0(1.0, 1.5)
    np.testing.assert_allclose(img[32, 32], R0, atol=1e-6)     # only the reflection is left


def test_colour_one_is_exactly_transparent(gl):
    clear = glfx.render(_scene(meshes.torus(), glass=glfx.Glass()), W, H)
    white = glfx.render(_scene(meshes.torus(), glass=glfx.Glass(absorption_color=(1.0, 1.0, 1.0))), W, H)
    np.testing.assert_array_equal(white, clear)
    green = glfx.render(_scene(meshes.torus(), glass=glfx.Glass(absorption_color=(1.0, 0.5, 1.0))), W, H)
    np.testing.assert_array_equal(green[..., [0, 2]], clear[..., [0, 2]])
    assert (clear[..., 1] - green[..., 1]).max() > 0.05


def test_black_colour_is_clamped_with_a_warning(gl):
    with pytest.warns(UserWarning, match="1e-4"):
        glass = glfx.Glass(absorption_color=(0.0, 0.0, 0.0), absorption_depth=0.5)
    np.testing.assert_allclose(glass.sigma(), -np.log(1e-4) / 0.5)
    with pytest.warns(UserWarning, match="1e-4"):
        glfx.Glass(absorption_color="#000000")
    s = _scene(meshes.sphere(), env=glfx.Environment.procedural("white"), glass=glass)
    img = glfx.render(s, 65, 65, envmap="procedural")
    assert np.all(np.isfinite(img))
    np.testing.assert_allclose(img[32, 32], optics.fresnel_r0(1.0, 1.5), atol=1e-6)
    with pytest.raises(ValueError, match="<= 1"):
        glfx.Glass(absorption_color=(1.2, 0.5, 0.5))
    with pytest.raises(ValueError, match="absorption_depth"):
        glfx.Glass(absorption_color=(0.5, 0.5, 0.5), absorption_depth=0.0)


# ----------------------------------------------------------------------------- with Fresnel and refraction

def test_furnace_with_absorption_single_interface_model(gl):
    s = _scene(meshes.sphere(), env=glfx.Environment.procedural("white"))
    n = 65
    img = glfx.render(s, n, n, envmap="procedural")
    d = raycast_thickness_map(s, 0, n, n)
    cam = s.camera
    rays = camera_rays(cam.eye, cam.target, cam.up, cam.fov_y, n, n)
    b = np.linalg.norm(np.cross(rays, -np.asarray(cam.eye)), axis=-1)
    F = fresnel_exact(np.sqrt(np.maximum(1.0 - b * b, 0.0)), 1.0, 1.5)[..., None]
    sigma = optics.absorption_sigma(np.array(AMBER["absorption_color"]), 1.0)
    model = F + (1.0 - F) * np.exp(-sigma * d[..., None])
    inner = b < 0.8     # nearer the rim the mesh's interpolated normals differ from the sphere's
    assert np.abs(img - model)[inner].max() < 1e-3
    R0 = optics.fresnel_r0(1.0, 1.5)
    np.testing.assert_allclose(img[n // 2, n // 2], R0 + (1 - R0) * np.exp(-sigma * 2.0), atol=2e-3)
    np.testing.assert_allclose(img[b > 1.02], 1.0, atol=1e-6)   # the white environment itself


def test_absorption_only_removes_light_and_oracle_render_agrees(gl, oracle):
    s, ref = oracle("wine_glass")
    clear = glfx.Scene(camera=s.camera, environment=s.environment,
                       objects=[glfx.Object(s.objects[0].mesh, glfx.Glass())])
    img = glfx.render(s, W, H, thickness="additive")
    assert np.all(img <= glfx.render(clear, W, H) + 1e-6)
    exact = render_with_thickness(s, {0: ref}, W, H)
    assert np.abs(img - exact).max() < 1e-4
    two = glfx.render(s, W, H, thickness="two-pass")
    assert np.abs(two - exact).max() > 0.05, "the convex assumption darkens the bowl visibly"
    with pytest.raises(ValueError, match="do not absorb"):
        render_with_thickness(clear, {0: ref}, W, H)


# ----------------------------------------------------------------------------- bench and tour

def test_ladders_build_and_measure(gl):
    from glfx.ladders import absorption, thickness as lad
    for build in (lad.build_thickness, absorption.build_transmittance):
        ref, rungs = build(32, 32, True)
        assert ref.shape == (32, 32, 3) and np.all(np.isfinite(ref))
        names = [r.name for r in rungs]
        assert "two-pass" in names and "additive" in names and any("k-buffer" in n for n in names)
        for r in rungs:
            img = r.render() if r.render else glfx.render(r.scene, 32, 32, **r.options)
            assert img.shape == ref.shape and np.all(np.isfinite(img)), r.name


def test_lesson_figures_render(gl):
    from glfx import tour
    from glfx.figures import absorption, thickness
    assert absorption.LESSON == thickness.LESSON
    figs = [f for f in tour.FIGURES.values() if f.lesson == thickness.LESSON]
    assert len(figs) >= 5
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for f in figs:
        out = f.make()
        if hasattr(out, "savefig"):
            assert out.axes, f.key
            plt.close(out)
        else:
            assert out.ndim == 3 and np.all(np.isfinite(out)) and out.max() > 0, f.key
