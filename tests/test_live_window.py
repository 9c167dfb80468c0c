"""The desktop viewer in a real window: ``glfx view ASSIGNMENT_DIR --window`` under Xvfb.

Keys are sent with xdotool, the student's file is saved (broken, then fixed) and the screen is
grabbed from the X server (Pillow's XCB grab); the picture must match a headless render of the
state the viewer reports, and a compile error must be shown with the file and line instead
of closing the window. Skipped without Xvfb/xdotool/glfw unless ``GLFX_REQUIRE_BROWSER=1``.
"""
import json
import os
import queue
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.gl, pytest.mark.slow]
W = H = 384


def _missing():
    out = [f"{t} (apt-get install -y {p})" for t, p in (("Xvfb", "xvfb"), ("xdotool", "xdotool"))
           if shutil.which(t) is None]
    try:
        import glfw  # noqa: F401
    except ImportError:
        out.append("glfw (pip install '.[lab]')")
    return out


@pytest.fixture(scope="module")
def xdisplay():
    miss = _missing()
    if miss:
        msg = "window test needs: " + ", ".join(miss)
        if os.environ.get("GLFX_REQUIRE_BROWSER") == "1":
            pytest.fail(msg)
        pytest.skip(msg)
    r, w = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
                            pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(w)
    with os.fdopen(r) as f:
        num = f.readline().strip()
    assert num, "Xvfb did not report its display"
    yield f":{num}"
    proc.terminate()
    proc.wait(timeout=10)


class Viewer:
    def __init__(self, display, folder):
        env = dict(os.environ, DISPLAY=display)
        self.display = display
        self.proc = subprocess.Popen([sys.executable, "-m", "glfx.cli", "view", str(folder), "--window",
                                      "--width", str(W), "--height", str(H), "--seconds", "240"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        self.lines = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            if line.startswith("frame "):
                self.lines.put(json.loads(line[6:]))

    def wait(self, pred, timeout=120.0):
        t0 = time.time()
        while time.time() - t0 < timeout:
            try:
                rec = self.lines.get(timeout=1.0)
            except queue.Empty:
                if self.proc.poll() is not None:
                    raise AssertionError(f"the viewer exited ({self.proc.returncode}): {self.proc.stderr.read()}")
                continue
            if pred(rec):
                time.sleep(0.5)   # drawn and swapped
                return rec
        raise AssertionError("the viewer did not report the expected frame")

    def key(self, name):
        env = dict(os.environ, DISPLAY=self.display)
        wid = subprocess.run(["xdotool", "search", "--name", "glfx view"], capture_output=True, text=True,
                             env=env, timeout=20).stdout.split()
        assert wid, "no glfx window on the display"
        subprocess.run(["xdotool", "windowactivate", "--sync", wid[0]], env=env, timeout=20, capture_output=True)
        subprocess.run(["xdotool", "key", "--window", wid[0], name], env=env, timeout=20, check=True)

    def grab(self):
        from PIL import ImageGrab
        return np.asarray(ImageGrab.grab(xdisplay=self.display))[..., :3]

    def close(self):
        self.proc.terminate()
        try:
            self.proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def _headless(rec):
    import glfx
    from glfx.live import encode, lessons
    scene = lessons.lesson("02_refraction").build()
    c = rec["camera"]
    scene.camera = glfx.Camera(eye=tuple(c["eye"]), target=tuple(c["target"]), up=tuple(c["up"]), fov_y=c["fov_y"])
    return encode.to_rgb8(glfx.render(scene, W, H, **rec["options"]))


def _ssim(a, b):
    from skimage.metrics import structural_similarity
    return structural_similarity(a.astype(float) / 255, b.astype(float) / 255, channel_axis=-1, data_range=1.0,
                                 gaussian_weights=True, sigma=1.5, use_sample_covariance=False)


def _artifacts():
    d = Path(os.environ.get("GLFX_TEST_ARTIFACTS") or Path(__file__).resolve().parent.parent / "glfx-live-artifacts")
    d.mkdir(parents=True, exist_ok=True)
    return d


def test_window_keys_and_hot_reload(xdisplay, tmp_path, gl):
    from PIL import Image

    from glfx.grading import compose, registry
    a = registry.get("refract")
    folder = tmp_path / "my_refract"
    shutil.copytree(a.folder, folder)
    good = compose.reference_source(a.chunk)
    student = folder / a.student_file
    student.write_text(good)
    v = Viewer(xdisplay, folder)
    try:
        first = v.wait(lambda r: r.get("ms") is not None and r["error"] is None)
        assert first["rung"] == 0 and first["options"]["shading"] == "vertex"
        shot0 = v.grab()[:H, :W]
        s = _ssim(shot0, _headless(first))
        assert s > 0.97, f"window picture differs from glfx.render of the same state: SSIM {s:.4f}"

        v.key("Right")                                         # next rung: per fragment
        second = v.wait(lambda r: r["rung"] == 1 and r.get("ms") is not None)
        assert second["options"]["shading"] == "fragment"
        shot1 = v.grab()
        Image.fromarray(shot1).save(_artifacts() / "live_window_rung2.png")
        assert np.abs(shot1[:H, :W].astype(int) - shot0.astype(int)).mean() > 0.5, "the key changed nothing"
        s = _ssim(shot1[:H, :W], _headless(second))
        assert s > 0.97, f"after the key: SSIM {s:.4f}"

        # a save with a syntax error: the error, with the file and line, in the window
        lines = good.splitlines()
        idx = next(i for i, ln in enumerate(lines) if ln.strip().startswith("return") and ";" in ln)
        lines[idx] = lines[idx].replace(";", "")
        time.sleep(1.1)                                        # a new modification time
        student.write_text("\n".join(lines) + "\n")
        bad = v.wait(lambda r: r.get("error"))
        assert str(student) in bad["error"] or student.name in bad["error"], bad["error"]
        assert any(f":{n}:" in bad["error"] for n in range(idx, idx + 4)), bad["error"]
        time.sleep(0.5)
        shot2 = v.grab()
        Image.fromarray(shot2).save(_artifacts() / "live_window_error.png")
        red = (shot2[..., 0] > 70) & (shot2[..., 0] < 110) & (shot2[..., 1] < 20) & (shot2[..., 2] < 20)
        assert red.sum() > 2000, "no error box drawn in the window"
        assert v.proc.poll() is None, "the viewer closed on a compile error"

        time.sleep(1.1)
        student.write_text(good)                               # fixed: renders again
        fixed = v.wait(lambda r: r["error"] is None and r.get("ms") is not None)
        shot3 = v.grab()[:H, :W]
        s = _ssim(shot3, _headless(fixed))
        assert s > 0.97, f"after the fix: SSIM {s:.4f}"
    finally:
        v.close()


def test_check_watch_reruns_on_save(tmp_path, gl):
    """``glfx check --watch``: the public tests run, and run again when the file is saved."""
    from glfx.grading import compose, registry
    from glfx.live.watch import watch
    a = registry.get("fresnel")
    folder = tmp_path / "my_fresnel"
    shutil.copytree(a.folder, folder)
    student = folder / a.student_file
    runs = []

    def run():
        runs.append(time.time())
        if len(runs) == 1:
            threading.Timer(0.5, lambda: student.write_text(compose.reference_source(a.chunk))).start()
        return 0
    import io
    out = io.StringIO()
    assert watch(run, [student], max_runs=2, out=out, interval=0.05) == 0
    assert len(runs) == 2 and "watching" in out.getvalue()


def test_check_watch_command(tmp_path, gl):
    """``glfx check DIR --watch`` in a terminal: the table, then again after a save; Ctrl-C stops."""
    import signal
    from glfx.grading import compose, registry
    a = registry.get("fresnel")
    folder = tmp_path / "my_fresnel"
    shutil.copytree(a.folder, folder)
    student = folder / a.student_file
    student.write_text(compose.reference_source(a.chunk))
    proc = subprocess.Popen([sys.executable, "-m", "glfx.cli", "check", str(folder), "--watch", "--no-report"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = queue.Queue()
    threading.Thread(target=lambda: [lines.put(ln) for ln in proc.stdout], daemon=True).start()

    def wait_run(n, timeout=180):
        t0 = time.time()
        seen = []
        while time.time() - t0 < timeout:
            try:
                ln = lines.get(timeout=1)
            except queue.Empty:
                assert proc.poll() is None, "glfx check --watch exited:\n" + "".join(seen)
                continue
            seen.append(ln)
            if f"run {n} took" in ln and "watching" in ln:
                return "".join(seen)
        raise AssertionError("no run finished:\n" + "".join(seen))
    try:
        first = wait_run(1)
        assert "pass" in first.lower() or "points" in first.lower(), first
        time.sleep(1.1)
        student.write_text(student.read_text() + "\n// saved again\n")
        wait_run(2)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
