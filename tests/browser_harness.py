"""A real JupyterLab in a real (headless) Chromium, for the live-view tests and the latency
benchmark (``benchmarks/live_latency.py``).

* :func:`missing` says what is not installed (Debian's ``chromium``, playwright, jupyterlab);
* :class:`Lab` starts ``jupyter lab`` on 127.0.0.1 (a free port, a random token, a given
  folder), with this interpreter's folder first on PATH so the ``python3`` kernel is this
  environment's Python, and stops it;
* :class:`Browser` drives Debian's Chromium through playwright's ``executable_path`` (playwright
  cannot download browsers here), opens a notebook, runs all cells, and reads and moves the
  ``glfx.live`` views on the page.

Every wait is bounded; the server and the browser are stopped by the context managers.
"""
from __future__ import annotations

import base64
import io
import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np

CHROMIUM_FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run",
                  "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
                  "--disable-backgrounding-occluded-windows"]


def chromium_path():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


def missing() -> list:
    """What the browser tests need and this machine lacks, as install hints."""
    out = []
    if chromium_path() is None:
        out.append("chromium (apt-get install -y chromium)")
    for mod, pkg in (("playwright", "playwright"), ("jupyterlab", "jupyterlab"), ("anywidget", "anywidget"),
                     ("ipywidgets", "ipywidgets")):
        try:
            __import__(mod)
        except ImportError:
            out.append(f"{pkg} (pip install '.[lab,test]')")
    return out


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Lab:
    """``jupyter lab`` serving ``root`` on 127.0.0.1 until :meth:`stop`."""

    def __init__(self, root, timeout=90.0):
        self.root = Path(root)
        self.port = _free_port()
        self.token = secrets.token_hex(16)
        env = dict(os.environ)
        env["PATH"] = os.path.dirname(sys.executable) + os.pathsep + env.get("PATH", "")
        env["JUPYTER_CONFIG_DIR"] = str(self.root / ".jupyter-config")
        env.setdefault("JUPYTER_PLATFORM_DIRS", "1")
        self.log = open(self.root / "jupyter-lab.log", "w")
        cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={self.port}", "--ip=127.0.0.1",
               f"--IdentityProvider.token={self.token}", f"--ServerApp.root_dir={self.root}", "--allow-root",
               "--ServerApp.password=", "--LabApp.news_url=", "--LabApp.check_for_updates_class="
               "jupyterlab.NeverCheckForUpdate", "--ServerApp.open_browser=False"]
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT, env=env,
                                     cwd=str(self.root))
        t0 = time.time()
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"jupyter lab exited ({self.proc.returncode}); log:\n{self.read_log()}")
            try:
                with urllib.request.urlopen(f"{self.url}/api/status?token={self.token}", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if time.time() - t0 > timeout:
                self.stop()
                raise RuntimeError(f"jupyter lab did not answer within {timeout:.0f} s; log:\n{self.read_log()}")
            time.sleep(0.3)

    @property
    def url(self):
        return f"http://127.0.0.1:{self.port}"

    def notebook_url(self, name):
        return f"{self.url}/lab/tree/{name}?token={self.token}&reset"

    def read_log(self):
        try:
            return (self.root / "jupyter-lab.log").read_text()[-4000:]
        except OSError:
            return ""

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=5)
        self.log.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


class Browser:
    """Headless Chromium on one JupyterLab page."""

    def __init__(self, width=1500, height=1100):
        from playwright.sync_api import sync_playwright
        self._pw = sync_playwright().start()
        self.user_data = Path(os.environ.get("TMPDIR", "/tmp")) / f"glfx-chromium-{secrets.token_hex(4)}"
        self.context = self._pw.chromium.launch_persistent_context(
            str(self.user_data), executable_path=chromium_path(), headless=True, args=CHROMIUM_FLAGS,
            viewport={"width": width, "height": height}, device_scale_factor=1)
        self.page = self.context.pages[0] if self.context.pages else self.context.new_page()
        self.console = []
        self.page.on("console", lambda m: self.console.append(f"{m.type}: {m.text}"))

    def close(self):
        try:
            self.context.close()
        finally:
            self._pw.stop()
            shutil.rmtree(self.user_data, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ---- JupyterLab
    def open_notebook(self, lab, name, timeout=120.0):
        p = self.page
        p.goto(lab.notebook_url(name), timeout=timeout * 1000)
        p.wait_for_selector(".jp-Notebook .jp-Cell", timeout=timeout * 1000)
        # the kernel is up when the status bar says "Python 3 (ipykernel) | Idle"
        p.wait_for_function("() => /\\| Idle/.test(document.body.innerText)", timeout=timeout * 1000, polling=250)

    def run_all(self, timeout=300.0):
        """Run > Run All Cells, then wait until every cell has an execution count."""
        p = self.page
        p.click(".lm-MenuBar-itemLabel:text-is('Run')")
        p.click(".lm-Menu-itemLabel:text-is('Run All Cells')")
        p.wait_for_function(
            "() => { const c = [...document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')];"
            " return c.length > 0 && c.every(e => /\\[\\d+\\]/.test(e.textContent)); }",
            timeout=timeout * 1000, polling=500)
        errors = p.query_selector_all(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr'] "
                                      ":text('Traceback'), .jp-RenderedText[data-mime-type="
                                      "'application/vnd.jupyter.error']")
        if errors:
            raise AssertionError("a cell raised: " + errors[0].inner_text()[:2000])

    # ---- live views (found by their view id each time: the output area may re-create them
    # when the saved snapshot is refreshed)
    def view_ids(self):
        return self.page.evaluate("() => [...document.querySelectorAll('.glfx-live-view[data-seq]')]"
                                  ".filter(v => v.isConnected).map(v => v.dataset.viewId)")

    def wait_views(self, n=1, timeout=120.0):
        self.page.wait_for_function(f"() => document.querySelectorAll('.glfx-live-view[data-seq]').length >= {n}",
                                    timeout=timeout * 1000, polling=200)
        ids = []
        for i in self.view_ids():
            if i not in ids:
                ids.append(i)
        return ids

    def view(self, vid):
        els = self.page.query_selector_all(f".glfx-live-view[data-view-id='{vid}']")
        if not els:
            raise AssertionError(f"live view {vid} is not on the page")
        return els[-1]

    def info(self, vid):
        v = self.view(vid)
        return {"seq": int(v.get_attribute("data-seq")), "quality": v.get_attribute("data-quality"),
                "size": v.get_attribute("data-size"), "state": json.loads(v.get_attribute("data-state") or "{}")}

    def wait_settled(self, vid, after_seq, timeout=90.0):
        """Wait for a full-quality frame of view ``vid`` newer than ``after_seq``; its info."""
        self.page.wait_for_function(
            "([id, s]) => [...document.querySelectorAll(`.glfx-live-view[data-view-id='${id}']`)]"
            ".some(v => +v.dataset.seq > s && v.dataset.quality === 'full')", arg=[vid, after_seq],
            timeout=timeout * 1000, polling=100)
        return self.info(vid)

    def pixels(self, vid) -> np.ndarray:
        """The view's canvas as an (H, W, 3) float array in [0, 1] (sRGB-encoded, as displayed)."""
        import imageio.v3 as iio
        url = self.view(vid).evaluate("v => v.querySelector('canvas').toDataURL('image/png')")
        data = base64.b64decode(url.split(",", 1)[1])
        return iio.imread(io.BytesIO(data))[..., :3].astype(np.float64) / 255.0

    def canvas(self, vid):
        return self.view(vid).query_selector("canvas")

    def control(self, vid, label):
        """The slider labelled ``label`` in live view ``vid``'s controls (its tab shown first):
        the thumb of a glfx knob, or an ipywidgets slider's handle."""
        root = self.view(vid).evaluate_handle("v => v.closest('.glfx-live')")
        for s in root.query_selector_all(".glfx-knob"):
            lab = s.query_selector(".glfx-knob-label")
            if lab is not None and lab.inner_text().strip() == label:
                if not s.is_visible():
                    self._show_tab_of(root, s)
                return s.query_selector(".glfx-knob-thumb")
        for s in root.query_selector_all(".widget-slider, .jupyter-widget-slider, .widget-hslider"):
            lab = s.query_selector(".widget-label")
            if lab is not None and lab.inner_text().strip() == label:
                if not s.is_visible():
                    self._show_tab_of(root, s)
                return s.query_selector(".noUi-handle") or s.query_selector(".slider-container") or s
        raise AssertionError(f"no slider labelled {label!r} in live view {vid}")

    def _show_tab_of(self, root, element):
        """Click the tab whose panel holds ``element``."""
        idx = element.evaluate("""e => { const tabs = e.closest('.widget-tab, .jupyter-widget-tab');
            if (!tabs) return -1; const panels = [...tabs.querySelectorAll(':scope > .widget-tab-contents > *,'
            + ' :scope > .lm-StackedPanel > *, :scope > .jupyter-widget-tab-contents > *')];
            return panels.findIndex(p => p.contains(e)); }""")
        if idx >= 0:
            tabs = root.query_selector_all(".lm-TabBar-tab")
            if idx < len(tabs):
                tabs[idx].click()
                self.page.wait_for_timeout(200)

    def _press_point(self, element, start):
        """Where a drag presses: ``element`` scrolled into view, at its centre or at ``start`` =
        (fx, fy), fractions of its box; page coordinates."""
        element.scroll_into_view_if_needed()
        self.page.wait_for_timeout(100)
        box = element.bounding_box()
        fx, fy = start or (0.5, 0.5)
        return box["x"] + fx * box["width"], box["y"] + fy * box["height"]

    def drag(self, element, dx, dy=0.0, steps=20, interval_ms=16, button="left", start=None):
        """Press on ``element`` (its centre, or ``start`` = (fx, fy) fractions), move by
        ``(dx, dy)`` in ``steps`` moves ``interval_ms`` apart, release. Returns the times
        (performance.now()) at press and release."""
        x0, y0 = self._press_point(element, start)
        p = self.page
        p.mouse.move(x0, y0)
        t0 = p.evaluate("() => performance.now()")
        p.mouse.down(button=button)
        for i in range(1, steps + 1):
            p.mouse.move(x0 + dx * i / steps, y0 + dy * i / steps)
            if interval_ms:
                p.wait_for_timeout(interval_ms)
        t1 = p.evaluate("() => performance.now()")
        p.mouse.up(button=button)
        return t0, t1

    def drag_in_page(self, element, dx, dy=0.0, duration_ms=3000.0, interval_ms=16.0, start=None, back=False):
        """Drag like a real mouse: pointer events dispatched by the page itself every
        ``interval_ms`` (a mouse sends 60-125 a second), pressed on ``element`` (its centre, or
        ``start`` = (fx, fy) fractions), moved by ``(dx, dy)`` over ``duration_ms``, released.
        :meth:`drag` goes through playwright, whose every move waits for the browser's round
        trip (about 33 ms a move on an idle page here, 60 ms on a busy one), so its input
        arrives at 15-30 moves a second whatever the page could draw. ``back``: move by
        ``(dx, dy)`` in the first half and back in the second (a slider that must not reach its
        end, where moving on changes nothing). Returns the times (performance.now()) at press
        and release."""
        x0, y0 = self._press_point(element, start)
        return self.page.evaluate("""([el, x0, y0, dx, dy, T, dt, back]) => new Promise(done => {
            const opts = (x, y, b) => ({bubbles: true, cancelable: true, composed: true, clientX: x, clientY: y,
                                        pointerId: 1, pointerType: 'mouse', isPrimary: true, button: 0, buttons: b});
            const target = document.elementFromPoint(x0, y0) || el;
            const t0 = performance.now();
            target.dispatchEvent(new PointerEvent('pointerdown', opts(x0, y0, 1)));
            target.dispatchEvent(new MouseEvent('mousedown', opts(x0, y0, 1)));
            const id = setInterval(() => {
                const f = Math.min(1, (performance.now() - t0) / T);
                const g = back ? 1 - Math.abs(2 * f - 1) : f;
                const x = x0 + dx * g, y = y0 + dy * g;
                const on = document.elementFromPoint(x, y) || target;
                on.dispatchEvent(new PointerEvent('pointermove', opts(x, y, 1)));
                on.dispatchEvent(new MouseEvent('mousemove', opts(x, y, 1)));
                if (f >= 1) {
                    clearInterval(id);
                    const t1 = performance.now();
                    on.dispatchEvent(new PointerEvent('pointerup', opts(x, y, 0)));
                    on.dispatchEvent(new MouseEvent('mouseup', opts(x, y, 0)));
                    done([t0, t1]);
                }
            }, dt);
        })""", [element, x0, y0, dx, dy, duration_ms, interval_ms, bool(back)])

    def frames(self, vid=None):
        return self.page.evaluate("id => (window.__glfx_live || []).filter(f => !id || f.id === id)", vid)
