"""The live view in a real browser: JupyterLab on 127.0.0.1, a lesson notebook run in headless
Chromium (Debian's package, driven by playwright), a slider moved and the view dragged.

Each displayed frame is read back from the page's canvas and compared (SSIM, CONVENTIONS.md
settings, on the displayed sRGB pixels) with a headless ``glfx.render`` of the parameters the
view reports (options, camera, materials): what the lecturer sees is what glfx renders.

Needs chromium, playwright and the ``lab`` extra. Skipped when they are missing, unless
``GLFX_REQUIRE_BROWSER=1`` (``.ci/run`` sets it after installing them), where missing is a
failure.
"""
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import browser_harness as bh  # noqa: E402

LESSONS = Path(__file__).resolve().parent.parent / "lessons"
LESSON = "02_refraction"

pytestmark = [pytest.mark.gl, pytest.mark.slow]


@pytest.fixture(scope="module")
def lab(tmp_path_factory, gl):
    miss = bh.missing()
    if miss:
        msg = "browser test needs: " + ", ".join(miss)
        if os.environ.get("GLFX_REQUIRE_BROWSER") == "1":
            pytest.fail(msg)
        pytest.skip(msg)
    root = tmp_path_factory.mktemp("lab")
    shutil.copy(LESSONS / f"{LESSON}.ipynb", root / f"{LESSON}.ipynb")
    with bh.Lab(root) as server, bh.Browser() as browser:
        browser.open_notebook(server, f"{LESSON}.ipynb")
        browser.run_all(timeout=400)
        vid = browser.wait_views(1)[0]
        yield server, browser, vid, root


def _artifacts():
    d = Path(os.environ.get("GLFX_TEST_ARTIFACTS") or Path(__file__).resolve().parent.parent / "glfx-live-artifacts")
    d.mkdir(parents=True, exist_ok=True)
    return d


def _wait(browser, vid, pred, timeout=240.0):
    t0 = time.time()
    while time.time() - t0 < timeout:
        info = browser.info(vid)
        if info["quality"] == "full" and pred(info["state"]):
            time.sleep(0.3)   # let the last frame's refinement finish drawing
            info2 = browser.info(vid)
            if info2["seq"] == info["seq"]:
                return info
        time.sleep(0.1)
    raise AssertionError(f"the view did not settle on the expected state in {timeout:.0f} s; last: {browser.info(vid)}")


def _headless(state, width, height):
    """What the view shows for ``state``, rendered headlessly: the main rung left of the
    divider, the compared rung right of it (display pixels, sRGB in [0, 1])."""
    import glfx
    from glfx.live import encode, lessons
    scene = lessons.lesson(LESSON).build()
    cam = state["camera"]
    scene.camera = glfx.Camera(eye=tuple(cam["eye"]), target=tuple(cam["target"]), up=tuple(cam["up"]),
                               fov_y=cam["fov_y"])
    for obj, m in zip(scene.objects, state["materials"]):
        params = {k: (tuple(v) if isinstance(v, list) else v) for k, v in m.items() if k != "type"}
        obj.material = type(obj.material)(**params)
    opts = state["options"]
    a = encode.to_rgb8(glfx.render(scene, width, height, **opts))
    if not state.get("compare"):
        return a.astype(np.float64) / 255
    b = encode.to_rgb8(glfx.render(scene, width, height, **{**opts, **state["compare"]}))
    return encode.compose(a, b, "divider", 0.5).astype(np.float64) / 255


def _ssim(shown, expected):
    """SSIM (CONVENTIONS.md settings) away from the drawn labels (top 24 rows) and the divider."""
    from skimage.metrics import structural_similarity
    h, w = shown.shape[:2]
    keep = np.ones(w, bool)
    keep[w // 2 - 10:w // 2 + 10] = False
    a, b = shown[24:, keep], expected[24:, keep]
    return structural_similarity(a, b, channel_axis=-1, data_range=1.0, gaussian_weights=True, sigma=1.5,
                                 use_sample_covariance=False)


def test_first_frame_matches_headless_render(lab):
    server, browser, vid, root = lab
    info = _wait(browser, vid, lambda s: True)
    shown = browser.pixels(vid)
    assert shown.shape[:2] == (512, 512)
    assert shown.std() > 0.05, "the canvas is blank"
    s = _ssim(shown, _headless(info["state"], 512, 512))
    assert s > 0.97, f"displayed frame differs from glfx.render of the same parameters: SSIM {s:.4f}"


def test_slider_changes_frame_and_matches(lab):
    server, browser, vid, root = lab
    before = _wait(browser, vid, lambda s: True)
    ior0 = before["state"]["materials"][0]["ior"]
    px0 = browser.pixels(vid)
    handle = browser.control(vid, "ior")
    browser.drag(handle, 70, 0, steps=12)
    after = _wait(browser, vid, lambda s: abs(s["materials"][0]["ior"] - ior0) > 0.05)
    px1 = browser.pixels(vid)
    browser.page.screenshot(path=str(_artifacts() / "live_browser_slider.png"))
    assert np.abs(px1 - px0).mean() > 0.005, "moving the ior slider did not change the displayed frame"
    s = _ssim(px1, _headless(after["state"], 512, 512))
    assert s > 0.97, f"after the slider: SSIM {s:.4f} against glfx.render (ior {after['state']['materials'][0]['ior']})"


def test_knob_keys_flow_control_and_readout(lab):
    """The ior knob answers the keyboard (End: its maximum), the kernel's value comes back to its
    readout, and while it is dragged at most two values are unacknowledged at any time."""
    server, browser, vid, root = lab
    before = _wait(browser, vid, lambda s: True)
    thumb = browser.control(vid, "ior")
    thumb.focus()
    browser.page.keyboard.press("End")
    top = float(thumb.evaluate("t => t.closest('.glfx-knob').dataset.max"))
    after = _wait(browser, vid, lambda s: s["materials"][0]["ior"] > before["state"]["materials"][0]["ior"] + 0.1)
    ior = after["state"]["materials"][0]["ior"]
    shown = thumb.evaluate("t => t.closest('.glfx-knob').querySelector('.glfx-knob-readout').textContent")
    assert float(shown) == pytest.approx(ior, abs=6e-4), f"knob reads {shown}, the kernel holds ior {ior}"
    assert ior == pytest.approx(top)
    p = browser.page
    p.evaluate("() => { window.__glfx_knob_sent = []; window.__glfx_knob_acks = []; }")
    browser.drag_in_page(browser.control(vid, "ior"), -120, 0, duration_ms=1500, back=True)
    time.sleep(1.5)                               # the last acknowledgements come back
    sent, acks = p.evaluate("() => [window.__glfx_knob_sent, window.__glfx_knob_acks]")
    assert len(sent) >= 5, f"only {len(sent)} values sent in a 1.5 s drag"
    worst = max(sum(1 for x in sent if x <= t) - sum(1 for a in acks if a <= t) for t in sent)  # an ack is logged before the send it frees
    assert worst <= 2, f"{worst} knob values were in flight at once (at most 2)"
    assert len(acks) == len(sent), f"{len(sent)} values sent, {len(acks)} acknowledged"


def test_drag_orbits_and_matches(lab):
    server, browser, vid, root = lab
    before = _wait(browser, vid, lambda s: True)
    eye0 = np.array(before["state"]["camera"]["eye"])
    px0 = browser.pixels(vid)
    t0, t1 = browser.drag(browser.canvas(vid), 110, 35, steps=25, start=(0.25, 0.6))
    after = _wait(browser, vid, lambda s: np.linalg.norm(np.array(s["camera"]["eye"]) - eye0) > 0.3)
    px1 = browser.pixels(vid)
    browser.page.screenshot(path=str(_artifacts() / "live_browser_orbit.png"))
    assert np.abs(px1 - px0).mean() > 0.005, "dragging the view did not change the displayed frame"
    s = _ssim(px1, _headless(after["state"], 512, 512))
    assert s > 0.97, f"after the drag: SSIM {s:.4f} against glfx.render with camera {after['state']['camera']}"
    frames = [f for f in browser.frames(vid) if t0 <= f["t"] <= t1 + 50]
    print(f"orbit drag: {len(frames)} frames in {(t1 - t0):.0f} ms "
          f"({1e3 * len(frames) / max(1.0, t1 - t0):.1f} fps), sizes {sorted({f['w'] for f in frames})}")
    assert frames, "no frame arrived while dragging"


def test_saved_notebook_carries_a_snapshot(lab):
    """A notebook saved from the browser holds the live view's last frame as image/png."""
    import base64
    import io

    import imageio.v3 as iio
    import nbformat
    server, browser, vid, root = lab
    _wait(browser, vid, lambda s: True)
    browser.page.keyboard.press("Control+s")
    t0 = time.time()
    path = root / f"{LESSON}.ipynb"
    while time.time() - t0 < 30:
        nb = nbformat.read(path, as_version=4)
        outs = [o for c in nb.cells if c.cell_type == "code" and "glfx.live(" in c.source for o in c.outputs
                if "image/png" in o.get("data", {})]
        if outs:
            break
        time.sleep(0.5)
    assert outs, "the saved notebook has no image/png output for the live view"
    img = iio.imread(io.BytesIO(base64.b64decode(outs[0]["data"]["image/png"])))
    assert img.shape[0] == 512 and img.std() > 10, "the saved snapshot is blank"
    assert "application/vnd.jupyter.widget-view+json" in outs[0]["data"]
