"""glfx.live without a browser: the engine, the generated controls, the camera, the widget's
state and its saved snapshot (the browser and window tests are test_live_browser.py and
test_live_window.py)."""
import base64
import io
import math

import numpy as np
import pytest

import glfx
from glfx import metrics, scenes
from glfx.live import controls as C
from glfx.live import encode, orbit, widget
from glfx.live.session import LiveSession, _fit_predict

pytestmark = pytest.mark.gl


# ----------------------------------------------------------------------------- camera

def test_orbit_keeps_distance_target_and_up():
    cam = glfx.Camera(eye=(0, 0, 4), fov_y=40)
    r, az, el = orbit.spherical(cam)
    assert (r, az, el) == pytest.approx((4.0, 0.0, 0.0))
    c2 = orbit.orbit(cam, 100, 0)
    assert np.linalg.norm(c2.eye) == pytest.approx(4.0)
    assert orbit.spherical(c2)[1] == pytest.approx(-1.0)              # 100 px * 0.01 rad
    back = orbit.from_spherical(c2, r, az, el)
    assert np.allclose(back.eye, cam.eye, atol=1e-12)


def test_orbit_stops_short_of_the_pole():
    cam = glfx.Camera(eye=(0, 0, 4))
    top = orbit.orbit(cam, 0, 10_000)                 # dragged far past the pole
    assert math.degrees(orbit.spherical(top)[2]) == pytest.approx(89.0)
    top.basis()                                       # up is still not parallel to the view


def test_pan_moves_the_point_under_the_cursor_by_the_drag():
    cam = glfx.Camera(eye=(0, 0, 4), fov_y=40)
    p = orbit.pan(cam, 10, 0, 512)
    world_per_px = 2 * 4 * math.tan(math.radians(20)) / 512
    assert p.target[0] == pytest.approx(-10 * world_per_px)          # the scene follows the cursor right
    assert np.allclose(np.subtract(p.eye, p.target), np.subtract(cam.eye, cam.target))


def test_zoom_scales_the_distance():
    cam = glfx.Camera(eye=(0, 0, 4))
    assert orbit.spherical(orbit.zoom(cam, 1))[0] == pytest.approx(4.4)
    assert orbit.spherical(orbit.zoom(cam, -1000))[0] == pytest.approx(orbit.MIN_DISTANCE)


# ----------------------------------------------------------------------------- controls

def test_every_option_gets_a_control_with_its_range():
    from glfx.planner import OPTIONS, normalise_options
    ctrls = C.option_controls(normalise_options({}))
    by = {c.label: c for c in ctrls}
    assert set(by) == set(OPTIONS)
    assert by["refraction"].kind == "choice" and "traced" in by["refraction"].choices
    assert by["wavelengths"].kind == "steps" and by["wavelengths"].choices[0] == 1 and \
        by["wavelengths"].choices[-1] == 256 and 16 in by["wavelengths"].choices
    assert by["tir_bounces"].kind == "int" and (by["tir_bounces"].low, by["tir_bounces"].high) == (0, 16)


def test_unused_options_are_disabled_with_the_planners_reason():
    s = LiveSession(scenes.glass_sphere(), width=32, height=32)
    ctrls = {c.key: c for c in s.controls()}
    assert "nothing in this scene calls for it" in ctrls["option:thickness"].disabled
    assert ctrls["option:refraction"].disabled is None
    assert "wavelengths" in ctrls["option:wavelengths"].disabled
    s.set_options(dispersion="spectral")
    s.apply("material:0:glass", "bk7")                         # a dispersive glass: wavelengths now matter
    ctrls = {c.key: c for c in s.controls()}
    assert ctrls["option:wavelengths"].disabled is None
    assert ctrls["material:0:ior"].disabled and "catalogue" in ctrls["material:0:ior"].disabled


def test_material_controls_edit_glass_and_keep_the_scene_on_bad_input():
    scene = scenes.glass_sphere()
    s = LiveSession(scene, width=32, height=32)
    s.apply("material:0:ior", 1.33)
    assert scene.objects[0].material.ior == pytest.approx(1.33)
    s.apply("material:0:absorption_color", "#ff8040")
    m = scene.objects[0].material
    assert m.absorbs and m.absorption_color[0] == pytest.approx(1.0)
    assert m.absorption_color[2] == pytest.approx(glfx.optics.srgb_to_linear(0x40 / 255))
    s.apply("material:0:absorption_depth", 0.25)
    s.apply("material:0:abbe", 30.0)
    assert scene.objects[0].material.dispersive
    s.apply("material:0:abbe", 0.0)                            # 0: no dispersion
    assert not scene.objects[0].material.dispersive
    s.apply("material:0:absorption_color", "#ffffff")          # white: clear again
    assert not scene.objects[0].material.absorbs
    before = scene.objects[0].material
    with pytest.raises(ValueError):
        s.apply("material:0:ior", -1.0)
    assert scene.objects[0].material is before
    with pytest.raises(ValueError, match="not one of"):
        s.apply("option:refraction", "magic")


def test_translucent_controls_rebuild_with_derived_albedo():
    scene = scenes.glass_sphere(glfx.Translucent())
    ctrls = {c.key: c for c in C.material_controls(0, scene.objects[0])}
    assert ctrls["material:0:sigma_a"].kind == "vec3" and ctrls["material:0:g"].kind == "float"
    m2 = C.apply_material_control(scene.objects[0].material, "sigma_a", (0.5, 0.5, 0.5))
    assert m2.albedo == pytest.approx(m2.dipole_albedo())       # re-derived, not frozen


def test_hex_round_trip():
    assert C.linear_to_hex((1.0, 1.0, 1.0)) == "#ffffff"
    lin = glfx.optics.hex_to_linear("#ffb070")
    assert C.linear_to_hex(lin) == "#ffb070"


# ----------------------------------------------------------------------------- engine

def test_full_frame_is_glfx_render_and_compare_pane_is_the_other_rung():
    scene = scenes.glass_sphere()
    s = LiveSession(scene, width=64, height=64, compare={"fresnel": "schlick"})
    f = s.frame("full")
    assert f.quality == "full" and f.image.shape == (64, 64, 3)
    assert np.array_equal(f.image, glfx.render(scene, 64, 64))
    assert np.array_equal(f.image_b, glfx.render(scene, 64, 64, fresnel="schlick"))
    assert f.error["against"] == "fresnel='schlick'"
    assert f.error["ssim"] == pytest.approx(metrics.ssim(f.image, f.image_b))
    assert "surface[0]" in f.passes and f.ms > 0


def test_interactive_frames_fit_the_budget_by_dropping_resolution():
    s = LiveSession(scenes.glass_sphere(), width=512, height=512, budget_ms=40.0)
    key = s._key(s.options)
    s._cost[key] = {512 * 512: 400.0, 128 * 128: 26.0}          # a slow rung: 400 ms at full size
    w, h, scale = s.interactive_size()
    assert scale < 1.0 and s.predict_ms(w, h) <= 40.0
    s._cost[key] = {512 * 512: 20.0}                            # single interface: ~20 ms
    assert s.interactive_size() == (512, 512, 1.0)
    assert s.refine_scales(1.0) == [1.0]


def test_refinement_steps_double_up_to_full_size_for_a_slow_rung():
    s = LiveSession(scenes.glass_sphere(), width=512, height=512, budget_ms=40.0)
    s._cost[s._key(s.options)] = {512 * 512: 2000.0}
    assert s.refine_scales(0.125) == [0.25, 0.5, 1.0]
    s._cost[s._key(s.options)] = {512 * 512: 60.0}
    assert s.refine_scales(0.5) == [1.0]                        # fits four budgets: straight to full


def test_cost_model_fits_fixed_and_per_pixel_cost():
    assert _fit_predict({100: 10.0, 300: 20.0}, 500) == pytest.approx(30.0)
    assert _fit_predict({100: 10.0}, 400) == pytest.approx(40.0)   # one size: proportional (pessimistic)
    assert _fit_predict({100: 10.0}, 50) == pytest.approx(10.0)


def test_settle_promotes_a_full_size_frame_without_rendering_again():
    s = LiveSession(scenes.glass_sphere(), width=48, height=48, compare={"fresnel": "schlick"})
    s._cost[s._key(s.options)] = {48 * 48: 1.0}
    s._cost[s._key({**s.options, "fresnel": "schlick"})] = {48 * 48: 1.0}
    f = s.frame("interactive")
    assert f.scale == 1.0 and f.quality == "interactive" and f.error is None
    seq = s.seq
    g = s.settle()
    assert g is f and g.quality == "full" and g.error is not None and s.seq == seq + 1


def test_camera_moves_change_the_frame():
    scene = scenes.glass_sphere()
    s = LiveSession(scene, width=48, height=48)
    a = s.frame("full").image
    s.orbit(60, 20)
    s.pan(5, 5)
    s.zoom(1)
    b = s.frame("full").image
    assert np.abs(a - b).mean() > 1e-3
    assert np.array_equal(b, glfx.render(scene, 48, 48))
    s.reset_camera()
    assert np.array_equal(s.frame("full").image, a)


def test_bad_arguments_say_what_and_why():
    with pytest.raises(ValueError, match="width"):
        LiveSession(scenes.glass_sphere(), width=4)
    with pytest.raises(ValueError, match="compare"):
        LiveSession(scenes.glass_sphere(), compare="traced")
    with pytest.raises(ValueError, match="not one of"):
        LiveSession(scenes.glass_sphere(), compare={"refraction": "nope"})
    with pytest.raises(TypeError, match="glfx.Scene"):
        LiveSession("sphere")


def test_caustics_source_knobs():
    from glfx.live import lessons
    s = LiveSession(lessons.lesson("07_caustics").build(), width=48, height=48)
    a = s.frame("full").image
    s.apply("option:wave_height", 2.0)
    b = s.frame("full").image
    s.apply("option:wave_height", 0.0)                          # still water: no caustic, flat irradiance
    flat = s.frame("full").image
    s.apply("option:wave_height", 1.0)
    s.apply("option:sun_elevation", 50.0)
    c = s.frame("full").image
    assert a.std() > 0.05 and np.abs(a - b).mean() > 0.01 and np.abs(a - c).mean() > 0.01
    assert flat.std(axis=(0, 1)).max() < 0.05 * a.std(axis=(0, 1)).min()
    with pytest.raises(ValueError, match="outside"):
        s.apply("option:sun_elevation", 100.0)


def test_lesson_scenes_build():
    from glfx.live import lessons
    for name in lessons.names():
        les = lessons.lesson(name)
        src = les.build()
        assert les.rungs and (hasattr(src, "objects") or hasattr(src, "surface")), name
    assert lessons.lesson("02").name == "02_refraction"
    assert lessons.for_assignment("fresnel").name == "03_fresnel"


# ----------------------------------------------------------------------------- encoding

def test_lookup_tone_map_is_within_one_level_of_the_exact_one():
    rng = np.random.default_rng(3)
    img = (rng.random((64, 64, 3)) * 1.3).astype(np.float32)
    exact = encode.to_rgb8(img)
    fast = encode.to_rgb8(img, exact=False)
    d = np.abs(exact.astype(int) - fast.astype(int))
    assert d.max() <= 1 and (d > 0).mean() < 0.01
    assert np.array_equal(exact, metrics.to_uint8(img))


def test_png_and_jpeg_decode():
    import imageio.v3 as iio
    img = np.zeros((16, 24, 3), np.uint8)
    img[:, 12:] = 200
    assert np.array_equal(iio.imread(io.BytesIO(encode.png(img))), img)
    assert np.abs(iio.imread(io.BytesIO(encode.jpeg(img))).astype(int) - img).mean() < 4


def test_compose_split_views():
    a = np.zeros((4, 10, 3), np.uint8)
    b = np.full((4, 10, 3), 100, np.uint8)
    d = encode.compose(a, b, "divider", 0.5)
    assert d.shape == a.shape and (d[:, 7] == 100).all() and (d[:, 2] == 0).all() and (d[:, 5] == 255).all()
    assert encode.compose(a, b, "side").shape == (4, 24, 3)


# ----------------------------------------------------------------------------- the widget (no browser)

def test_widget_public_surface():
    scene = scenes.glass_sphere()
    v = glfx.live(scene, width=48, height=48, compare={"fresnel": "schlick"})
    assert v.scene is scene and v.frame.shape == (48, 48, 3)
    assert v.options["refraction"] == "single" and v.options.get("fresnel") == "exact"
    v.options["refraction"] = "two-interface"                   # assigning re-renders
    assert v.session.last.passes.count("backfaces[0]") == 1
    assert np.array_equal(v.frame, glfx.render(scene, 48, 48, refraction="two-interface"))
    v.options = {"refraction": "single", "fresnel": "schlick"}
    assert v.options["fresnel"] == "schlick"
    v.set("material:0:ior", 1.2)                                # as a slider would (no event loop: settles now)
    assert scene.objects[0].material.ior == pytest.approx(1.2)
    assert v.session.last.quality == "full"
    assert np.array_equal(v.frame, glfx.render(scene, 48, 48, refraction="single", fresnel="schlick"))
    with pytest.raises(ValueError):
        v.options["refraction"] = "nope"
    assert v.options["refraction"] == "single"
    v.set("material:0:ior", -3.0)                               # a bad value: shown, scene unchanged
    assert "Error" in v._readout.value and scene.objects[0].material.ior == pytest.approx(1.2)
    assert callable(glfx.live) and glfx.live.LiveSession is LiveSession


def test_widget_controls_are_generated_and_disabled_with_reasons():
    import ipywidgets as W
    v = glfx.live(scenes.glass_sphere(), width=32, height=32)
    w, reason, c = v._widgets["option:thickness"]
    assert w.disabled and "nothing in this scene calls for it" in reason.value
    w, reason, c = v._widgets["option:refraction"]
    assert not w.disabled and isinstance(w, W.Dropdown)
    assert isinstance(v._widgets["material:0:absorption_color"][0], W.ColorPicker)
    depth = v._widgets["material:0:absorption_depth"][0]
    assert isinstance(depth, widget.Knob) and depth.log           # a knob on a log scale (anywidget transport)
    v._widgets["option:refraction"][0].value = "two-interface"  # the control re-renders the view
    assert "backfaces[0]" in v.session.last.passes


def test_knob_values_are_acknowledged_once_each_and_validated():
    """A knob's value message is applied and acknowledged (one ack a message, also when nothing
    renders); a value that is no number is refused with a clear error, the scene unchanged."""
    v = glfx.live(scenes.glass_sphere(), width=32, height=32, controls=["ior", "peel_layers"])
    knob = v._widgets["material:0:ior"][0]
    acks = []
    knob.send = lambda m: acks.append(m)
    seq = v.session.seq
    v._on_knob(knob, {"type": "value", "value": 1.7}, [])
    assert v.scene.objects[0].material.ior == pytest.approx(1.7) and v.session.seq > seq
    assert acks == [{"type": "ack"}]
    seq = v.session.seq
    v._on_knob(knob, {"type": "value", "value": 1.7}, [])      # the same value: nothing renders, still acked
    assert v.session.seq == seq and len(acks) == 2
    v._on_knob(knob, {"type": "value", "value": "1.9"}, [])    # not a number
    assert len(acks) == 3 and "finite number" in v._readout.value
    assert v.scene.objects[0].material.ior == pytest.approx(1.7)
    knob.value = 99.0                                            # clamped to the knob's range
    assert knob.value == knob.max
    steps = v._widgets["option:peel_layers"][0]
    assert steps.integer and steps.value == 4
    with pytest.raises(Exception, match="finite number"):
        steps.value = float("nan")


def test_snapshot_is_in_the_display_bundle():
    import imageio.v3 as iio
    v = glfx.live(scenes.glass_sphere(), width=40, height=40, compare={"fresnel": "schlick"}, split="side")
    b = v._bundle()
    assert "application/vnd.jupyter.widget-view+json" in b and "text/plain" in b
    img = iio.imread(io.BytesIO(base64.b64decode(b["image/png"])))
    assert img.shape == (40, 84, 3) and img.std() > 5          # both panes, side by side


def test_fallback_transport_is_a_plain_image():
    import ipywidgets as W
    v = glfx.live(scenes.glass_sphere(), width=32, height=32, transport="image")
    assert isinstance(v._canvas, W.Image) and len(v._canvas.value) > 100
    labels = [getattr(w, "description", "") for w in v._box.children[0].children[2].children]
    assert "azimuth" in labels                                  # camera sliders instead of the mouse


def test_nbconvert_html_shows_the_last_frame(tmp_path):
    """A notebook executed headlessly (no browser) and converted to HTML carries the frame."""
    import nbformat
    from nbclient import NotebookClient
    from nbconvert import HTMLExporter
    import os
    import sys
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import glfx\nv = glfx.live(glfx.scenes.glass_sphere(), width=64, "
                                          "height=64)\nv"),
                nbformat.v4.new_code_cell("v.options['fresnel'] = 'schlick'"),
                nbformat.v4.new_code_cell("1")]          # pre_execute: the snapshot follows the last frame
    env_path = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
    old = os.environ["PATH"]
    os.environ["PATH"] = env_path
    try:
        # as JupyterLab saves it (no widget state): with widget state, nbconvert embeds the widget instead
        NotebookClient(nb, timeout=120, kernel_name="python3", store_widget_state=False).execute()
    finally:
        os.environ["PATH"] = old
    out = nb.cells[0].outputs[0]
    assert "image/png" in out.data and "application/vnd.jupyter.widget-view+json" in out.data
    html, _ = HTMLExporter().from_notebook_node(nb)
    assert f"data:image/png;base64,{out.data['image/png'][:40]}" in html
    import imageio.v3 as iio
    shown = iio.imread(io.BytesIO(base64.b64decode(out.data["image/png"])))
    expected = encode.to_rgb8(glfx.render(scenes.glass_sphere(), 64, 64, fresnel="schlick"), exact=False)
    assert np.array_equal(shown, expected), "the saved picture is not the last frame"


def test_input_on_a_running_event_loop_is_coalesced_into_one_frame():
    """In a kernel the handlers return at once (the kernel reports idle, the front end sends the
    next value while the frame renders); values that arrive before the render are all shown by
    one frame, the last value wins, and nothing queues up."""
    import asyncio
    scene = scenes.glass_sphere()
    v = glfx.live(scene, width=32, height=32)
    seq0 = v.session.seq

    async def drag():
        for ior in (1.2, 1.3, 1.4, 1.6):                   # four slider values in one burst
            v._on_control("material:0:ior", ior)
        assert v.session.seq == seq0                       # nothing rendered inside the handlers
        await asyncio.sleep(0)
        await asyncio.sleep(0)
        return v.session.seq
    seq1 = asyncio.run(drag())
    assert seq1 == seq0 + 1                                # one frame for the four values ...
    assert scene.objects[0].material.ior == pytest.approx(1.6)
    assert v.session.last.quality == "interactive"
    assert np.array_equal(v.session.last.image, glfx.render(scene, v.session.last.width, v.session.last.height))


def test_the_kernel_keeps_a_bounded_number_of_frames_ahead_of_the_front_end():
    """Once a front end reports the frames it has drawn, a render waits while MAX_IN_FLIGHT sent
    frames are not drawn yet, and goes on when a "drawn" report arrives (or after a while); the
    report may ride on a camera message, and the kernel asks for one on every other frame."""
    import asyncio
    from glfx.live import widget as LW
    v = glfx.live(scenes.glass_sphere(), width=32, height=32)
    assert 2 <= LW.MAX_IN_FLIGHT <= 8

    async def run():
        v._on_msg(v._canvas, {"type": "drawn", "seq": v.session.seq}, [])     # a front end is there
        for i in range(LW.MAX_IN_FLIGHT):
            v._on_control("material:0:ior", 1.3 + 0.01 * i)
            await asyncio.sleep(0.01)
        sent = v.session.seq                                 # MAX_IN_FLIGHT frames out, none drawn
        v._on_control("material:0:ior", 1.4)
        await asyncio.sleep(0.05)
        held = v.session.seq
        v._on_msg(v._canvas, {"type": "drawn", "seq": sent - 1}, [])          # the front end caught up
        await asyncio.sleep(0.05)
        return sent, held, v.session.seq
    sent, held, after = asyncio.run(run())
    assert held == sent and after == sent + 1
    import json
    v._on_msg(v._canvas, {"type": "camera", "orbit": [3, 0], "pan": [0, 0], "wheel": 0, "drawn": after}, [])
    assert v._drawn_seq == after                                              # carried by the camera message
    acks = []
    for ior in (1.41, 1.42, 1.43, 1.44):
        v.set("material:0:ior", ior)
        acks.append(json.loads(v._canvas.state)["ack"])
    assert sum(acks) >= 2                                                     # every other frame at least
