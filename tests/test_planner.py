"""glfx.plan: which passes and defines a scene and options call for; scene files; ``glfx plan``."""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

import glfx
from glfx import cli, renderer, scenefile, scenes
from glfx.planner import OPTIONS

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "scenes"
TRANSMISSION = ("REFRACTION_", "FRESNEL_", "DISPERSION_", "THICKNESS_", "USE_ABSORPTION", "NUM_SAMPLES")
HAS_THICKNESS = importlib.util.find_spec("glfx.passes.thickness") is not None


def surface(plan, i=0):
    (p,) = [p for p in plan.passes if p.name == f"surface[{i}]"]
    return p


def glass_scene(material, mesh=None):
    return glfx.Scene(objects=[glfx.Object(mesh or glfx.meshes.sphere(1.0, 2), material)])


def test_empty_scene_is_environment_and_background_only():
    p = glfx.plan(scenes.builtin("empty"))
    assert p.kinds == ["envmap", "background"]
    # a procedural environment evaluated exactly needs no map at all
    assert glfx.plan(scenes.builtin("empty"), envmap="procedural").kinds == ["background"]


def test_a_latlong_scene_uploads_its_map_and_a_cube_option_converts_it():
    env = glfx.Environment.latlong(np.ones((8, 16, 3), np.float32))
    s = glfx.Scene(environment=env)
    assert "upload" in glfx.plan(s).passes[0].reason
    p = glfx.plan(s, envmap="cube", cube_size=32)
    assert p.passes[0].params["target"] == "cube" and "convert" in p.passes[0].reason
    assert p.find("background")[0].defines.get("ENVMAP_TYPE_CUBE")


def test_opaque_objects_get_no_transmission_defines_or_passes():
    p = glfx.plan(scenes.builtin("mirror_diffuse"))
    for i, kind in ((0, "MATERIAL_MIRROR"), (1, "MATERIAL_DIFFUSE")):
        d = surface(p, i).defines
        assert d.get(kind)
        assert not [k for k in d if k.startswith(TRANSMISSION)], d
    assert not p.find("thickness")


def test_clear_glass_has_no_thickness_or_absorption():
    p = glfx.plan(glass_scene(glfx.Glass(ior=1.5)))
    assert p.kinds == ["envmap", "background", "surface"]
    d = surface(p).defines
    assert d["MATERIAL_GLASS"] and d["REFRACTION_SINGLE"] and d["FRESNEL_EXACT"]
    assert "USE_ABSORPTION" not in d
    assert not [k for k in d if k.startswith("THICKNESS_")]
    # a clear glass with absorption_color (1, 1, 1) does not absorb either
    d = surface(glfx.plan(glass_scene(glfx.Glass(absorption_color=(1, 1, 1))))).defines
    assert "USE_ABSORPTION" not in d


def test_absorbing_glass_adds_absorption_and_thickness():
    p = glfx.plan(scenes.builtin("wine_glass"))
    d = surface(p).defines
    assert d["USE_ABSORPTION"]
    np.testing.assert_allclose(surface(p).params["u_sigma"],
                               -np.log([0.85, 0.12, 0.18]) / 0.5)
    if HAS_THICKNESS:
        (t,) = p.find("thickness")
        assert p.passes.index(t) < p.passes.index(surface(p))
        assert t.writes[0] == "thickness[0]" and "thickness[0]" in surface(p).reads
        assert [k for k in d if k.startswith("THICKNESS_")]


def test_thickness_option_picks_the_mode():
    if not HAS_THICKNESS:
        pytest.skip("no thickness passes registered")
    s = scenes.builtin("torus")
    for mode in ("two-pass", "peel", "additive"):
        (t,) = glfx.plan(s, thickness=mode).find("thickness")
        assert t.defines.get(f"THICKNESS_{mode.upper().replace('-', '_')}")


def test_fresnel_and_shading_options_choose_defines():
    s = glass_scene(glfx.Glass())
    d = surface(glfx.plan(s, fresnel="schlick", shading="vertex")).defines
    assert d["FRESNEL_SCHLICK"] and d["SHADING_VERTEX"]
    assert "FRESNEL_EXACT" not in d and "SHADING_FRAGMENT" not in d


@pytest.mark.parametrize("ior", ["sf11", (1.50, 1.52, 1.54)])
def test_dispersive_glass_follows_the_dispersion_option(ior):
    s = glass_scene(glfx.Glass(ior=ior))
    d = surface(glfx.plan(s)).defines                              # default: rgb
    assert d["DISPERSION_RGB"] and d["NUM_SAMPLES"] == 3
    sp = surface(glfx.plan(s, dispersion="spectral", wavelengths=8))
    assert sp.defines["DISPERSION_SPECTRAL"] and sp.defines["NUM_SAMPLES"] == 8
    assert len(sp.params["u_ior_inside"]) == 8 and sp.params["u_sample_weight"].shape == (8, 3)
    # the weights of the spectral samples add up to white
    np.testing.assert_allclose(sp.params["u_sample_weight"].sum(0), 1.0, atol=1e-5)
    assert surface(glfx.plan(s, dispersion="none")).defines["NUM_SAMPLES"] == 1


def test_abbe_number_makes_a_glass_dispersive():
    d = surface(glfx.plan(glass_scene(glfx.Glass(ior=1.5, abbe=30.0)), dispersion="spectral", wavelengths=5)).defines
    assert d["DISPERSION_SPECTRAL"] and d["NUM_SAMPLES"] == 5


def test_dispersion_a_glass_does_not_have_costs_nothing():
    d = surface(glfx.plan(glass_scene(glfx.Glass(ior=1.5)), dispersion="spectral", wavelengths=32)).defines
    assert d["DISPERSION_NONE"] and d["NUM_SAMPLES"] == 1


@pytest.mark.parametrize("options,match", [
    ({"refraction": "magic"}, "refraction='magic' is not one of"),
    ({"wavelengths": 0}, "outside"),
    ({"wavelengths": 2.5}, "must be an integer"),
    ({"wavelengths": True}, "must be an? int"),          # a bool is not a sample count
    ({"cube_size": False}, "must be an? int"),
    ({"peel_layers": "many"}, "must be an? int"),
    ({"no_such_option": 1}, "unknown render option"),
])
def test_invalid_options_are_clear_errors(options, match):
    with pytest.raises(ValueError, match=match):
        glfx.plan(scenes.builtin("sphere"), **options)


def test_plan_needs_a_scene():
    with pytest.raises(TypeError, match="needs a glfx.Scene"):
        glfx.plan("sphere")


def test_every_option_has_a_valid_default():
    for o in OPTIONS.values():
        assert o.check(o.default) == o.default


def test_plan_notes_options_the_scene_gives_no_work_to():
    mirror = glfx.Scene(objects=[glfx.Object(glfx.meshes.sphere(1.0, 2), glfx.Mirror())])
    p = glfx.plan(mirror, refraction="traced", envmap="cube")
    assert [n.split("=")[0] for n in p.notes] == ["option refraction"]   # envmap is used
    assert "note: option refraction='traced' changes nothing here" in p.explain()
    clear = glfx.Scene(objects=[glfx.Object(glfx.meshes.sphere(1.0, 2), glfx.Glass(1.5))])
    assert any("thickness" in n for n in glfx.plan(clear, thickness="peel").notes)   # nothing absorbs
    coloured = glfx.Scene(objects=[glfx.Object(glfx.meshes.sphere(1.0, 2), glfx.Glass(1.5, absorption_color=(0.5, 0.6, 0.7)))])
    assert glfx.plan(coloured, thickness="peel", peel_layers=3).notes == []
    assert glfx.plan(coloured).notes == []                                            # defaults are never noted


def test_explain_names_each_pass_and_why():
    p = glfx.plan(scenes.builtin("wine_glass"), fresnel="schlick")
    text = p.explain()
    assert f"{len(p.passes)} pass(es)" in text and "1 object(s)" in text
    assert "fresnel='schlick'" in text
    for q in p.passes:
        assert q.name in text and q.reason in text
    assert "USE_ABSORPTION" in text


def test_render_runs_exactly_the_plan(gl, monkeypatch):
    ran = []
    for kind, fn in list(renderer.EXECUTORS.items()):
        monkeypatch.setitem(renderer.EXECUTORS, kind, lambda frame, p, fn=fn: (ran.append(p.name), fn(frame, p)))
    s = scenes.builtin("wine_glass")
    img = glfx.render(s, 32, 32)
    assert ran == glfx.plan(s).names()
    assert img.shape == (32, 32, 3) and np.isfinite(img).all()


# ----------------------------------------------------------------------------- scene files

@pytest.mark.parametrize("name", scenes.names())
def test_example_scene_files_match_the_builtins(name):
    scene, options = scenefile.load_scene(EXAMPLES / f"{name}.toml")
    b = scenes.builtin(name)
    assert glfx.plan(scene).explain() == glfx.plan(b).explain()
    assert len(scene.objects) == len(b.objects)
    for x, y in zip(scene.objects, b.objects):
        np.testing.assert_allclose(x.transform, y.transform, atol=1e-12)
        np.testing.assert_allclose(x.mesh.vertices, y.mesh.vertices)
    glfx.plan(scene, **options)  # the file's options are valid


def test_scene_file_round_trip(tmp_path):
    scene, options = scenefile.load_scene(EXAMPLES / "mirror_diffuse.toml")
    scenefile.save_scene(scene, tmp_path / "copy.toml", options={"fresnel": "schlick", **options})
    again, opts2 = scenefile.load_scene(tmp_path / "copy.toml")
    assert opts2 == {"fresnel": "schlick"}
    assert glfx.plan(again, **opts2).explain() == glfx.plan(scene, fresnel="schlick").explain()
    assert "mesh = \"sphere\"" in (tmp_path / "copy.toml").read_text()   # built-ins are written by name


def test_round_trip_of_arrays_meshes_and_materials(tmp_path):
    env = glfx.Environment.latlong(np.random.default_rng(1).random((8, 16, 3)).astype(np.float32))
    mesh = glfx.meshes.torus(0.7, 0.2, 24, 12)          # not made by name: written as PLY
    t = np.eye(4)
    t[:3, 3] = (0.1, 0.2, 0.3)
    mats = [glfx.Glass(ior="bk7", absorption_color="#ffb070", absorption_depth=0.3),
            glfx.Glass(ior=(1.5, 1.52, 1.55)), glfx.Glass(ior=1.6, abbe=40.0)]
    s = glfx.Scene(camera=glfx.Camera(eye=(1, 2, 3), fov_y=33.0), environment=env,
                   objects=[glfx.Object(mesh, m, t) for m in mats])
    path = scenefile.save_scene(s, tmp_path / "s.toml", {"dispersion": "spectral", "wavelengths": 7})
    again, opts = scenefile.load_scene(path)
    np.testing.assert_array_equal(again.environment.data, env.data)
    assert again.camera.eye == (1.0, 2.0, 3.0) and again.camera.fov_y == 33.0
    for a, b in zip(again.objects, s.objects):
        np.testing.assert_allclose(a.mesh.vertices, b.mesh.vertices, atol=1e-6)
        np.testing.assert_allclose(a.transform, b.transform)
        np.testing.assert_allclose(a.material.ior_channels(), b.material.ior_channels())
        np.testing.assert_allclose(a.material.sigma(), b.material.sigma())
    assert glfx.plan(again, **opts).explain() == glfx.plan(s, **opts).explain()


def test_round_trip_of_lights_and_translucent_materials(tmp_path):
    from glfx.materials import Translucent
    mat = Translucent(sigma_a=(0.1, 0.3, 0.9), sigma_s=6.0, wrap=0.3, name="wax")
    s = glfx.Scene(objects=[glfx.Object(glfx.meshes.sphere(1.0, 2), mat)],
                   lights=[glfx.Light((0.3, -1.0, 0.2), (2.0, 1.9, 1.7))])
    again, opts = scenefile.load_scene(scenefile.save_scene(s, tmp_path / "t.toml", {"sss": "wrap"}))
    assert opts == {"sss": "wrap"}
    np.testing.assert_allclose(again.lights[0].direction, s.lights[0].direction)
    assert again.lights[0].color == (2.0, 1.9, 1.7)
    m2 = again.objects[0].material
    assert isinstance(m2, Translucent) and m2.name == "wax"
    for k in scenefile.TRANSLUCENT_KEYS:
        np.testing.assert_allclose(getattr(m2, k), getattr(mat, k))
    assert glfx.plan(again, **opts).explain() == glfx.plan(s, **opts).explain()


def test_scene_file_transform_forms(tmp_path):
    f = tmp_path / "t.toml"
    f.write_text('[[objects]]\nmesh = "box"\nmaterial = "diffuse"\n'
                 'transform = { translate = [1, 2, 3], rotate = [0, 90, 0], scale = 2.0 }\n')
    (s, _) = scenefile.load_scene(f)
    m = s.objects[0].transform
    np.testing.assert_allclose(m[:3, 3], [1, 2, 3])
    np.testing.assert_allclose(m[:3, :3] @ [1, 0, 0], [0, 0, -2], atol=1e-12)   # +X turns to -Z about +Y


def test_scene_file_paths_are_relative_to_the_file(tmp_path):
    (tmp_path / "maps").mkdir()
    np.save(tmp_path / "maps" / "sky.npy", np.full((8, 16, 3), 0.5, np.float32))
    glfx.meshes.box().export(tmp_path / "maps" / "cube.ply")
    f = tmp_path / "scene.toml"
    f.write_text('[environment]\nlatlong = "maps/sky.npy"\n'
                 '[[objects]]\nmesh = "maps/cube.ply"\nmaterial = { type = "mirror" }\n')
    s, _ = scenefile.load_scene(f)
    assert s.environment.kind == "latlong" and s.environment.data.shape == (8, 16, 3)
    assert len(s.objects[0].mesh.faces) == 12


@pytest.mark.parametrize("text,match", [
    ("[camera]\nfov_y = 200\n", r"camera: Camera fov_y must be in \(0, 180\)"),
    ("[camera]\nzoom = 2\n", "camera: unknown key"),
    ('[environment]\nprocedural = "mars"\n', "environment.procedural: unknown procedural environment"),
    ('[environment]\nprocedural = "sky"\nlatlong = "a.hdr"\n', "environment: give exactly one of"),
    ('[environment]\nlatlong = "missing.hdr"\n', "environment.latlong: no file"),
    ('[[objects]]\nmesh = "teapot"\nmaterial = "glass"\n', r"objects\[0\].mesh: 'teapot' is neither a built-in"),
    ('[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", ior = -1 }\n', r"objects\[0\].material: Glass ior must be"),
    ('[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", colour = 1 }\n', r"objects\[0\].material: unknown key"),
    ('[[objects]]\nmesh = "sphere"\nmaterial = { type = "plastic" }\n', r"objects\[0\].material.type: unknown material"),
    ('[[objects]]\nmaterial = "glass"\n', r"objects\[0\]: missing required key\(s\) mesh"),
    ('[[objects]]\nmesh = "sphere"\nmaterial = "glass"\ntransform = { matrix = [[1, 0], [0, 1]] }\n',
     r"objects\[0\].transform.matrix: must have shape \(4, 4\)"),
    ('[options]\nrefraction = "magic"\n', "options: option refraction='magic'"),
    ('[options]\nwarp = 9\n', "options: unknown key"),
    ("[camera\n", "not valid TOML"),
])
def test_scene_file_errors_name_the_file_and_key(tmp_path, text, match):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(scenefile.SceneFileError, match=match) as ei:
        scenefile.load_scene(f)
    assert str(f) in str(ei.value)


def test_glfx_plan_cli_explains_a_scene_file(capsys):
    assert cli.main(["plan", str(EXAMPLES / "wine_glass.toml"), "-o", "fresnel=schlick"]) == 0
    out = capsys.readouterr().out
    assert "wine_glass.toml" in out and "fresnel='schlick'" in out
    for q in glfx.plan(scenes.builtin("wine_glass"), fresnel="schlick").passes:
        assert q.name in out and q.reason in out


def test_glfx_plan_cli_bad_option_is_usage_error(capsys):
    assert cli.main(["plan", "sphere", "-o", "refraction=magic"]) == 2
    assert "refraction='magic'" in capsys.readouterr().err
