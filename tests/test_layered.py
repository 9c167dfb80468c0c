"""refraction="layered": the image-space march through the glass's peeled layers (Umenhoffer, Patow &
Szirmay-Kalos 2007), held to the traced reference: strands behind strands, glass behind glass, TIR
chains and absorption along the real path. Small images and a coarse knot keep it fast."""
from __future__ import annotations

import numpy as np
import pytest

import glfx
from glfx import metrics, scenes
from glfx.passes.multiple_refraction import refraction_exits
from glfx.passes.multiple_refraction_layered import glass_bound, object_table, packed_layers

from test_multiple_refraction import prism_scene, sphere_scene, torus_scene

BASE = {"envmap": "procedural"}
W, H = 128, 96


def _pair(scene, w=W, h=H, depth=8, **layered):
    ref = glfx.render(scene, w, h, refraction="traced", trace_depth=depth, **BASE)
    got = glfx.render(scene, w, h, refraction="layered", **layered, **BASE)
    return got, ref


def _glass_mask(scene, w=W, h=H):
    return refraction_exits(scene, w, h, refraction="single", **BASE)["glass"]


def test_plan_peels_all_glass_once(gl):
    scene = scenes.builtin("sphere_capsule")
    p = glfx.plan(scene, refraction="layered", layered_layers=6)
    assert p.names().count("glass-layers") == 1
    layers = p.find("glass-layers")[0]
    assert layers.params["objects"] == (0, 1) and layers.params["layers"] == 6
    for s in p.find("surface"):
        assert s.defines["REFRACTION_LAYERED"] and s.defines["LAYERED_LAYERS"] == 6
        assert s.params["textures"]["u_layers"] == "glass-layers"
    assert "glass-layers" not in glfx.plan(scene, refraction="davis-wyman").names()
    assert packed_layers(6) == 2 and packed_layers(8) == 2 and packed_layers(9) == 3
    t = object_table(scene).reshape(-1, 2, 4)
    assert t[0, 0, 0] == pytest.approx(1.5) and t[1, 1, 0] > 0 and t[0, 1, :3].sum() == 0   # red capsule absorbs
    c = np.array(glass_bound(scene))
    for o in scene.objects:                              # every vertex inside the bounding sphere
        assert np.linalg.norm(o.world_vertices() - c[:3], axis=1).max() <= c[3]


def test_white_furnace_and_drawn(gl):
    img = glfx.render(torus_scene("white"), 64, 64, refraction="layered", **BASE)
    assert np.abs(img - 1.0).max() < 2e-3, np.abs(img - 1.0).max()        # measured 2.4e-7
    studio = glfx.render(torus_scene("studio"), 64, 64, refraction="layered", **BASE)
    single = glfx.render(torus_scene("studio"), 64, 64, refraction="single", **BASE)
    assert np.abs(studio - single).max() > 0.1            # the march changed what the glass shows


def test_knot_against_traced(gl):
    """Strands seen through strands: the layered rung near the truth, far above the heightfield rungs."""
    scene = scenes.knot(triangles=9600)
    got, ref = _pair(scene)
    dw = glfx.render(scene, W, H, refraction="davis-wyman", **BASE)
    s, s_dw = metrics.ssim(got, ref), metrics.ssim(dw, ref)
    assert s > 0.96, s                                     # measured 0.971 (128x96, 9600 triangles; 0.982 at 320x240)
    assert s > s_dw + 0.01, (s, s_dw)                      # measured Davis & Wyman 0.942


def test_glass_behind_glass_against_traced(gl):
    """The clear sphere in front of the red capsule: the refracted ray enters a second object."""
    scene = scenes.builtin("sphere_capsule")
    got, ref = _pair(scene)
    single = glfx.render(scene, W, H, refraction="single", **BASE)
    s = metrics.ssim(got, ref)
    assert s > 0.95, s                                     # measured 0.961 (single 0.855)
    assert s > metrics.ssim(single, ref) + 0.03
    # red comes through the sphere only where its rays reach the capsule: compare the sphere's red cast
    sphere = _glass_mask(glfx.Scene(camera=scene.camera, environment=scene.environment, objects=scene.objects[:1]))
    cast = lambda img: float((img[..., 0] - img[..., 1])[sphere].mean())        # noqa: E731
    assert abs(cast(got) - cast(ref)) < 0.3 * abs(cast(ref)) + 1e-3, (cast(got), cast(ref))


def test_tir_in_the_prism(gl):
    """SF11 flint traps rays by total internal reflection: the layered exits follow the traced
    reference's strongest branch; stopping after the first interface (layered_depth=1) does not."""
    scene = prism_scene()
    opts = dict(width=W, height=W, **BASE)
    ref = refraction_exits(scene, refraction="traced", trace_depth=8, **opts)
    got = refraction_exits(scene, refraction="layered", **opts)
    one = refraction_exits(scene, refraction="layered", layered_depth=2, **opts)
    glass = ref["glass"] & got["covered"]
    assert glass.mean() > 0.1

    def agree(e):
        cos = np.sum(e["direction"] * ref["direction"], -1)[glass]
        return float(np.mean(cos > np.cos(np.radians(3.0))))
    # measured 0.72 within 3 degrees (the misses: vertical streaks where a ray grazes a face, and
    # the TIR band at the base); stopping after two interfaces agrees on 0.2 %
    assert agree(got) > 0.65, agree(got)
    assert agree(got) > agree(one) + 0.5, (agree(got), agree(one))
    img, img_ref = (glfx.render(scene, W, W, refraction=m, **BASE) for m in ("layered", "traced"))
    assert metrics.ssim(img, img_ref) > 0.9                # measured 0.92


def test_absorption_follows_the_path(gl):
    """The absorbing knot: path lengths inside glass match the traced strongest branch, and so do colours."""
    scene = scenes.knot(glfx.Glass(ior=1.5, absorption_color=(0.25, 0.55, 0.9), absorption_depth=0.3),
                        triangles=9600)
    opts = dict(width=W, height=H, **BASE)
    ref = refraction_exits(scene, refraction="traced", trace_depth=8, **opts)
    got = refraction_exits(scene, refraction="layered", **opts)
    m = ref["glass"] & got["covered"]
    rel = np.abs(got["path_length"] - ref["path_length"])[m] / np.maximum(ref["path_length"][m], 1e-3)
    assert np.median(rel) < 0.02, np.median(rel)          # measured 0.0096
    single = refraction_exits(scene, refraction="single", **opts)
    assert np.median(np.abs(single["path_length"] - ref["path_length"])[m]) > 3 * np.median(
        np.abs(got["path_length"] - ref["path_length"])[m])             # measured 10.8x
    img, img_ref = _pair(scene)
    assert metrics.ssim(img, img_ref) > 0.96               # measured 0.975
    assert abs(img.mean() / img_ref.mean() - 1.0) < 0.03   # measured +0.9 %


def test_camera_inside_is_finite(gl):
    scene = sphere_scene(eye=(0.0, 0.0, 0.3), fov=90.0)
    img = glfx.render(scene, 48, 48, refraction="layered", **BASE)
    assert np.isfinite(img).all() and img.max() > 0.05


def test_deterministic(gl):
    """Fragments reach the lists in any order; the sorted layers, and so the image, do not depend on it."""
    scene = scenes.builtin("sphere_capsule")
    a = glfx.render(scene, 64, 48, refraction="layered", **BASE)
    b = glfx.render(scene, 64, 48, refraction="layered", **BASE)
    assert np.array_equal(a, b) and a.std() > 0.01


def _water_ball(inner_ior):
    water = glfx.Object(glfx.meshes.box(1.6), glfx.Glass(ior=1.333), name="water cube")
    ball = glfx.Object(glfx.meshes.sphere(0.45, 3), glfx.Glass(ior=inner_ior), name="ball", inside=water)
    return glfx.Scene(camera=glfx.Camera(eye=(0.3, 0.5, 4.0), fov_y=35.0), objects=[water, ball])


def test_nested_media_an_index_matched_ball_vanishes(gl):
    """The march travels in media (the resolve pass's rank after every layer), so a ball of the
    water's own index inside the water is no interface at all: the image equals the water alone;
    a glass ball there refracts visibly. Measured: RMSE 1.9e-6 of the mean (glass ball 0.18); with
    the binary inside/outside before, the ball's far face was taken for the water's exit into air
    (0.33)."""
    o = dict(refraction="layered", dynamic_cube="off", **BASE)
    alone = glfx.render(glfx.Scene(camera=_water_ball(1.333).camera, objects=[_water_ball(1.333).objects[0]]), 64, 64, **o)
    matched = glfx.render(_water_ball(1.333), 64, 64, **o)
    glass = glfx.render(_water_ball(1.5), 64, 64, **o)
    mean = float(np.mean(alone))
    assert metrics.rmse(matched, alone) < 0.02 * mean, metrics.rmse(matched, alone) / mean
    assert metrics.rmse(glass, alone) > 10 * metrics.rmse(matched, alone)


@pytest.mark.parametrize("name", ["paperweight", "glass_of_wine"])
def test_nested_media_scenes_against_traced(gl, name):
    """A bubble of air in glass (the interface ratio 1/1.5) and wine in a glass (its red kept where
    the wine overlaps the bowl's wall): the layered image near the traced one, and closer than the
    single interface. Measured at 96x72, SSIM against traced depth 16: paperweight 0.875 (single
    0.805; binary inside/outside before 0.857), glass of wine 0.917 (single 0.803; before 0.861,
    red/green 1.104 against traced 1.107, before 1.087, single 1.067)."""
    scene = scenes.builtin(name)
    got, ref = _pair(scene, 96, 72, depth=16)
    single = glfx.render(scene, 96, 72, refraction="single", **BASE)
    s = metrics.ssim(got, ref)
    assert s > metrics.ssim(single, ref) + 0.02, (s, metrics.ssim(single, ref))
    if name == "glass_of_wine":      # the wine's red comes through: red over green as traced, not clear glass
        red = lambda img: float(img[..., 0].sum() / img[..., 1].sum())       # noqa: E731
        assert abs(red(got) - red(ref)) < 0.25 * abs(red(ref) - red(single)), (red(got), red(ref), red(single))


def test_nearest_fragment_only_keeps_the_image(gl, monkeypatch):
    """The surface pass shades only each pixel's nearest fragment (back faces culled for a closed mesh
    seen from outside, else a depth pre-pass): the image equals shading every fragment that arrives."""
    from glfx.passes import surface as lm
    scene = scenes.knot(triangles=4800)
    plan = glfx.plan(scene, refraction="layered", **BASE)
    surface = plan.find("surface")[0]
    assert surface.params["cull_back"] and not surface.params["depth_prepass"]
    culled = glfx.render(scene, 96, 72, refraction="layered", **BASE)
    monkeypatch.setattr(lm, "CULL_BACK", False)
    assert glfx.plan(scene, refraction="layered", **BASE).find("surface")[0].params["depth_prepass"]
    prepass = glfx.render(scene, 96, 72, refraction="layered", **BASE)
    monkeypatch.setattr(lm, "DEPTH_PREPASS", False)
    every = glfx.render(scene, 96, 72, refraction="layered", **BASE)
    assert every.std() > 0.01
    for img in (culled, prepass):       # equal but where two fragments tie in depth
        assert np.mean(np.abs(img - every) > 1e-4) < 0.002 and metrics.ssim(img, every) > 0.999


def test_back_faces_kept_where_they_can_be_nearest(gl):
    """A camera inside the object's box, or a mesh that is not closed, keeps its back faces."""
    from glfx.passes.surface import culled
    inside = sphere_scene(eye=(0.0, 0.0, 0.3), fov=90.0)
    assert not culled(inside, 0) and culled(sphere_scene(), 0)
    open_mesh = glfx.meshes.sphere(0.5, 2).copy()
    open_mesh.update_faces(np.arange(len(open_mesh.faces)) > 3)     # a hole
    scene = glfx.Scene(camera=glfx.Camera(eye=(0.0, 0.0, 3.0)), objects=[glfx.Object(open_mesh, glfx.Glass())])
    assert not culled(scene, 0)
