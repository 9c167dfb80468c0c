"""The notebook widget of :func:`glfx.live`: a frame view, generated controls and a readout.

Transport: the frame view is an `anywidget <https://anywidget.dev>`_ module (``canvas.js``):
its front end travels inside the widget's state, so it needs no JupyterLab extension to be
registered and runs in JupyterLab, Notebook 7, VS Code and Colab (after
``google.colab.output.enable_custom_widget_manager()``). Frames go to the browser as binary
PNG (settled) or JPEG (while moving) in a ``Bytes`` trait; mouse motion comes back as custom
messages, one in flight at a time. Controls are standard ipywidgets, whose front end sends a
new value only when the kernel has finished with the previous one.

Flow (what makes it fast and keeps it from queueing): a handler only applies the input and
returns; the frame renders on the kernel's event loop right after (:meth:`LiveView._request`),
so the kernel reports idle at once (and acknowledges a camera message as its frame starts to
render) and the next value travels while this frame renders. Input that arrives during a render is merged into the next
frame, never queued. The front end reports the frames it has drawn (every
:data:`ACK_EVERY`-th, on its next camera message when one is due); the kernel keeps at most
:data:`MAX_IN_FLIGHT` frames ahead of it (as jupyter_rfb's ``max_buffered_frames``), so a slow
browser gets fewer frames instead of a backlog. While moving, the readout below the view is
refreshed a few times a second, not on every frame (its HTML costs the browser a layout).
Without anywidget the view falls back to a plain ``ipywidgets.Image`` with camera sliders.

The displayed output also carries an ``image/png`` of the last settled frame, so a saved
notebook read on GitHub, in nbconvert HTML or PDF shows the picture instead of an empty box;
it is refreshed before the next cell runs and when the view has been still for a while.
"""
from __future__ import annotations

import asyncio
import base64
import html
import json
import math
import time
import uuid
import weakref
from pathlib import Path

import ipywidgets as W
import numpy as np
import traitlets as T

from . import controls as C
from . import encode
from .session import LiveSession

try:  # the better transport; the plain Image below is the fallback
    import anywidget
except ImportError:  # pragma: no cover - exercised by tests that hide anywidget
    anywidget = None

REFINE_S = 0.12      # still this long after the last change: render at full quality
DRAG_REFINE_S = 1.5  # ... while the mouse button is still down on the view
SLOW_REFINE_S = 0.6  # ... when the next refinement step is predicted to take over 150 ms
SNAPSHOT_S = 20.0    # still this long after a settled frame: refresh the saved snapshot (it re-creates the view)
MAX_IN_FLIGHT = 5    # frames sent but not yet drawn by the front end before the kernel waits (as jupyter_rfb's
                     # max_buffered_frames): transport and decoding overlap the next render, nothing queues
ACK_EVERY = 2        # the front end reports drawing every ACK_EVERY-th frame (and every settled one), alone or on
                     # its next camera message: each message it sends costs the page a kernel busy/idle round
IN_FLIGHT_WAIT_S = 0.5  # ... and how long it waits for a "drawn" before sending anyway (a closed or hidden view)
IO_YIELD_S = 0.001   # after an acknowledgement, the kernel's IO thread gets this long to send it before the render
READOUT_S = 0.25     # while moving, the readout (HTML under the view) is refreshed at most this often
_VIEWS: "weakref.WeakSet" = weakref.WeakSet()


if anywidget is not None:
    class FrameView(anywidget.AnyWidget):
        """The canvas: shows frames, sends the mouse (see canvas.js)."""
        _esm = Path(__file__).with_name("canvas.js").read_text()   # text: no file watching (HMR)
        _css = """
        .glfx-live-view { position: relative; display: inline-block; line-height: 0; }
        .glfx-live-canvas { touch-action: none; user-select: none; outline: none; }
        .glfx-live-hud { position: absolute; right: 4px; bottom: 4px; font: 11px monospace; line-height: 14px;
                         color: #fff; background: rgba(0,0,0,.45); padding: 1px 4px; pointer-events: none; }
        """
        frame = T.Bytes(b"").tag(sync=True)
        frame_b = T.Bytes(b"").tag(sync=True)
        mime = T.Unicode("image/png").tag(sync=True)
        seq = T.Int(0).tag(sync=True)
        css_width = T.Int(512).tag(sync=True)
        css_height = T.Int(512).tag(sync=True)
        split = T.Unicode("").tag(sync=True)
        divider = T.Float(0.5).tag(sync=True)
        labels = T.List(T.Unicode()).tag(sync=True)
        orbit = T.Bool(True).tag(sync=True)
        view_id = T.Unicode("").tag(sync=True)
        state = T.Unicode("{}").tag(sync=True)

    class Knob(anywidget.AnyWidget):
        """A slider for one control (see knob.js): its value travels to the kernel as a custom
        message, one in flight, acknowledged as the frame for it starts to render (the camera's
        flow control), instead of an ipywidgets sync, which waits for the kernel's idle after
        each value. ``min``/``max``/``step`` are exponents when ``log`` (as ``FloatLogSlider``);
        ``choices`` makes it a selection slider over ordered numbers."""
        _esm = Path(__file__).with_name("knob.js").read_text()
        _css = """
        .glfx-knob { display: flex; align-items: center; width: 320px; height: 28px; gap: 4px;
                     font-size: var(--jp-widgets-font-size, 13px); color: var(--jp-widgets-label-color, inherit); }
        .glfx-knob-label { white-space: nowrap; }
        .glfx-knob-track { position: relative; flex: 1 1 auto; height: 28px; margin: 0 8px; cursor: pointer;
                           touch-action: none; user-select: none; }
        .glfx-knob-rail { position: absolute; left: 0; right: 0; top: 12px; height: 4px; border-radius: 2px;
                          background: var(--jp-layout-color3, #bbb); }
        .glfx-knob-fill { height: 4px; border-radius: 2px; background: var(--jp-brand-color1, #2196f3); }
        .glfx-knob-thumb { position: absolute; top: 7px; width: 14px; height: 14px; margin-left: -7px;
                           border-radius: 50%; background: #fff; border: 1px solid var(--jp-brand-color1, #2196f3);
                           box-sizing: border-box; outline: none; }
        .glfx-knob-thumb:focus { box-shadow: 0 0 0 3px rgba(33,150,243,.35); }
        .glfx-knob-readout { min-width: 52px; text-align: right; font-variant-numeric: tabular-nums; }
        .glfx-knob-disabled { opacity: .5; }
        .glfx-knob-disabled .glfx-knob-track { cursor: default; }
        """
        value = T.Any(0.0).tag(sync=True)
        min = T.Float(0.0).tag(sync=True)
        max = T.Float(1.0).tag(sync=True)
        step = T.Float(0.01).tag(sync=True)
        log = T.Bool(False).tag(sync=True)
        integer = T.Bool(False).tag(sync=True)
        choices = T.List().tag(sync=True)
        description = T.Unicode("").tag(sync=True)
        tooltip = T.Unicode("", allow_none=True).tag(sync=True)
        readout_format = T.Unicode(".3f").tag(sync=True)
        disabled = T.Bool(False).tag(sync=True)

        @T.validate("value")
        def _valid(self, proposal):
            v = proposal["value"]
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not math.isfinite(v):
                raise T.TraitError(f"the {self.description} knob takes a finite number; got {v!r}")
            if self.choices:
                return min(self.choices, key=lambda c: abs(c - v))
            lo, hi = (10.0 ** self.min, 10.0 ** self.max) if self.log else (self.min, self.max)
            v = min(hi, max(lo, float(v)))
            return int(round(v)) if self.integer else v
else:  # pragma: no cover
    FrameView = None
    Knob = None


class ImageFrame(W.Image):
    """Fallback frame view: a plain ``ipywidgets.Image`` (no mouse; the camera has sliders)."""
    split = T.Unicode("")
    divider = T.Float(0.5)
    css_width = T.Int(512)
    css_height = T.Int(512)
    labels = T.List(T.Unicode())
    orbit = T.Bool(False)
    view_id = T.Unicode("")
    state = T.Unicode("{}")
    seq = T.Int(0)
    mime = T.Unicode("image/png")
    frame = T.Bytes(b"")
    frame_b = T.Bytes(b"")

    def on_msg(self, callback, remove=False):  # no front end to send anything
        return None


def _running_loop():
    """The kernel's event loop (the thread that handles widget messages) when it runs, else None."""
    try:
        loop = asyncio.get_event_loop()
    except RuntimeError:
        return None
    return loop if loop.is_running() else None


def _later(delay, fn):
    """Run ``fn`` after ``delay`` seconds on the kernel's event loop; ``None`` when no loop runs
    (then the caller does the work at once)."""
    loop = _running_loop()
    return None if loop is None else loop.call_later(delay, fn)


def _soon(fn):
    """Run ``fn`` on the kernel's event loop once the message being handled is done (after
    the kernel has said idle); ``None`` when no loop runs."""
    loop = _running_loop()
    return None if loop is None else loop.call_soon(fn)


def _now():
    import time
    return time.perf_counter()


class LiveView(W.VBox):
    """The interactive view :func:`glfx.live` returns (CONVENTIONS.md's public surface).

    Attributes
    ----------
    options : dict
        The render options of the main rung. Assigning to it, or to one of its keys, re-renders.
    scene : glfx.Scene
        The scene whose materials the controls edit (``None`` for caustics).
    frame : (H, W, 3) float32
        The last frame displayed, linear (the main rung; while moving it may be smaller).
    session : glfx.live.session.LiveSession
        The engine (state, rendering, readout), usable without a browser.
    """

    def __init__(self, source, *, width=512, height=512, compare=None, reference=None, split="divider",
                 budget_ms=20.0, exposure=0.0, controls=None, transport="auto", **options):
        if split not in ("divider", "side"):
            raise ValueError(f"glfx.live split must be 'divider' or 'side'; got {split!r}")
        if transport not in ("auto", "anywidget", "image"):
            raise ValueError(f"glfx.live transport must be 'auto', 'anywidget' or 'image'; got {transport!r}")
        self.session = LiveSession(source, width=width, height=height, compare=compare, reference=reference,
                                   budget_ms=budget_ms, **options)
        self._split_mode = split
        self._exposure = float(exposure)
        self._only = None if controls is None else set(controls)
        self._updating = False
        self._refine = None
        self._refine_steps = []
        self._wanted = None                 # (quality, refine_after) of input not rendered yet
        self._ack_due = False               # a camera message waits for its acknowledgement
        self._knob_acks = []                # ... and these knobs' value messages (one entry a message)
        self._render_soon = None            # the event-loop callback that renders it
        self._sent_seq = -1                 # the last frame sent to the front end ...
        self._drawn_seq = None              # ... and the last it reported drawn (None: no front end reports)
        self._readout_t = 0.0
        self._snap = None
        self._snap_seq = 0
        self._display_id = None
        self._widgets: dict = {}
        self._reasons: dict = {}
        self._options_proxy = _Options(self)
        use_any = FrameView is not None and transport != "image"
        if transport == "anywidget" and FrameView is None:
            raise ImportError("transport='anywidget' needs the anywidget package: pip install 'glfx[lab]'")
        self._knobs = use_any               # numeric controls as Knob (their values flow like the camera's)
        self._canvas = FrameView() if use_any else ImageFrame(format="png")
        self._canvas.view_id = uuid.uuid4().hex[:12]
        self._canvas.css_width, self._canvas.css_height = self.session.width, self.session.height
        self._canvas.orbit = bool(self.session.source.orbit) and use_any
        if use_any:
            self._canvas.on_msg(self._on_msg)
        self._size_canvas(False)
        self._readout = W.HTML()
        self._readout.add_class("glfx-live-readout")
        self._exposure_w = W.FloatSlider(value=self._exposure, min=-6, max=6, step=0.25, description="exposure",
                                         continuous_update=True, style={"description_width": "initial"},
                                         tooltip="stops before the tone map (display only: no re-render)")
        self._exposure_w.observe(self._on_exposure, names="value")
        self._compare_w = self._compare_controls()
        self._box = W.VBox(layout=W.Layout(max_height=f"{max(self.session.height, 320) + 40}px",
                                           overflow="auto", min_width="330px", padding="0 0 0 8px"))
        super().__init__([W.HBox([self._canvas, self._box]), self._readout])
        self.add_class("glfx-live")
        self._build_controls()
        self._update("full")
        _VIEWS.add(self)
        _install_pre_execute()

    # ---- public surface
    @property
    def options(self):
        return self._options_proxy

    @options.setter
    def options(self, value):
        self.set_options(**dict(value))

    @property
    def scene(self):
        return self.session.source.scene

    @property
    def frame(self):
        return None if self.session.last is None else self.session.last.image

    @property
    def readout(self) -> str:
        """The readout in words (what the HTML below the view shows)."""
        return self.session.readout_text()

    def set_options(self, **changes):
        """Change render options of the main rung and re-render at full quality now."""
        self.session.set_options(**changes)
        self._sync_controls()
        self._update("full")

    def set(self, key, value):
        """Move control ``key`` (``"option:NAME"`` or ``"material:I:PARAM"``) as a person would:
        an interactive frame now, the full-quality one when the motion stops."""
        self._on_control(key, value, defer=False)

    def refresh(self):
        """Re-render at full quality now (after editing ``view.scene`` by hand)."""
        self._sync_controls()
        self._update("full")

    def snapshot(self) -> bytes:
        """PNG bytes of what the view shows now (both panes of a split view)."""
        f = self.session.last
        a8 = encode.to_rgb8(f.image, self._exposure, exact=False)
        b8 = encode.to_rgb8(f.image_b, self._exposure, exact=False) if f.image_b is not None else None
        if f.scale != 1.0:  # a snapshot is always full size
            import numpy as np
            up = lambda x: np.repeat(np.repeat(x, -(-self.session.height // x.shape[0]), 0),  # noqa: E731
                                     -(-self.session.width // x.shape[1]), 1)[:self.session.height, :self.session.width]
            a8, b8 = up(a8), (up(b8) if b8 is not None else None)
        return encode.png(encode.compose(a8, b8, self._canvas.split, self._canvas.divider))

    # ---- display: the widget, plus a PNG for readers without a kernel
    def _bundle(self):
        data = dict(super()._repr_mimebundle_() or {})
        data["image/png"] = base64.b64encode(self.snapshot()).decode("ascii")
        data["text/plain"] = f"glfx.live view ({self.session.width}x{self.session.height}): " + \
            self.session.readout_text().splitlines()[0]
        return data

    def _ipython_display_(self, **kwargs):
        from IPython.display import display
        if self._display_id is None:
            self._display_id = f"glfx-live-{self._canvas.view_id}"
        self._snap_seq = self.session.seq
        display(self._bundle(), raw=True, display_id=self._display_id)

    def update_snapshot(self):
        """Refresh the PNG saved with the notebook to the current frame (done automatically
        before the next cell runs and after the view has been still for a while)."""
        if self._display_id is None or self._snap_seq == self.session.seq:
            return
        from IPython.display import update_display
        self._snap_seq = self.session.seq
        update_display(self._bundle(), raw=True, display_id=self._display_id)

    def _size_canvas(self, two):
        w = self.session.width * (2 if two and self._split_mode == "side" else 1) + (4 if two and
                                                                                      self._split_mode == "side" else 0)
        key = (w, self.session.height)
        if getattr(self, "_canvas_size", None) != key:
            self._canvas_size = key
            self._canvas.layout = W.Layout(width=f"{w}px", min_width=f"{w}px", height=f"{self.session.height}px",
                                           flex="0 0 auto")

    # ---- controls
    def _build_controls(self):
        tabs, groups = {}, {}
        for c in self.session.controls():
            name = c.key.split(":", 1)[1] if c.key.startswith("option:") else c.key
            if self._only is not None and name not in self._only and c.key not in self._only \
                    and c.label not in self._only:
                continue
            groups.setdefault(c.group, []).append(c)
        for group, items in groups.items():
            tab = "options" if group == "options" else "scene"
            children = tabs.setdefault(tab, [])
            if tab == "scene":
                children.append(W.HTML(f"<b>{html.escape(group)}</b>"))
            for c in items:
                w = _make_widget(c, knobs=self._knobs)
                reason = W.HTML()
                reason.add_class("glfx-live-reason")
                self._widgets[c.key] = (w, reason, c)
                _observe(w, lambda v, key=c.key: self._on_control(key, v))
                for k in getattr(w, "_glfx_parts", None) or [w]:
                    if Knob is not None and isinstance(k, Knob):
                        k.on_msg(self._on_knob)
                children += [w, reason]
        view = [self._exposure_w] + self._compare_w
        if not self._canvas.orbit and self.session.source.orbit:
            view += self._camera_sliders()
        else:
            view.append(W.HTML("<span style='color:#888;font-size:11px'>drag: orbit · shift/right-drag: pan · "
                               "wheel: zoom · double-click: reset</span>"))
        tabs["view"] = view
        order = [t for t in ("scene", "options", "view") if t in tabs]
        tab = W.Tab(children=[W.VBox(tabs[t]) for t in order])
        for i, t in enumerate(order):
            tab.set_title(i, {"scene": "materials", "options": "render options", "view": "view & compare"}[t])
        self._box.children = [tab]
        self._sync_controls()

    def _sync_controls(self, ctrls=None):
        """Controls' values and disabled state from the session (no events fire)."""
        self._updating = True
        try:
            for c in ctrls or self.session.controls():
                if c.key not in self._widgets:
                    continue
                w, reason, _ = self._widgets[c.key]
                self._widgets[c.key] = (w, reason, c)
                _set_value(w, c)
                _set_disabled(w, bool(c.disabled))
                reason.value = (f"<span style='color:#888;font-size:11px'>{html.escape(c.disabled)}</span>"
                                if c.disabled else "")
                reason.layout.display = None if c.disabled else "none"
        finally:
            self._updating = False

    def _compare_controls(self):
        s = self.session
        names = [c.label for c in s.source.controls(s.options) if c.kind == "choice" and c.key.startswith("option:")]
        key0, val0 = (next(iter(s.compare.items())) if s.compare else (names[0] if names else "", None))
        self._cmp_key = W.Dropdown(options=names, value=key0 if key0 in names else (names[0] if names else None),
                                   description="compare", style={"description_width": "initial"},
                                   layout=W.Layout(width="210px"))
        self._cmp_val = W.Dropdown(options=[], layout=W.Layout(width="120px"))
        self._cmp_mode = W.ToggleButtons(options=["off", "divider", "side"],
                                         value=self._split_mode if s.compare else "off",
                                         style={"button_width": "60px"}, tooltip="split view: the compared rung "
                                         "beside the main one, same camera")
        self._cmp_err = W.Checkbox(value=bool(s.reference or s.compare), description="error vs compared rung",
                                   indent=False)
        self._fill_compare_values(val0)
        self._cmp_key.observe(lambda ch: (self._fill_compare_values(None), self._on_compare()), names="value")
        self._cmp_val.observe(lambda ch: self._on_compare(), names="value")
        self._cmp_mode.observe(lambda ch: self._on_compare(), names="value")
        self._cmp_err.observe(lambda ch: self._on_compare(), names="value")
        return [W.HBox([self._cmp_key, self._cmp_val]), self._cmp_mode, self._cmp_err]

    def _fill_compare_values(self, value):
        from ..planner import OPTIONS
        k = self._cmp_key.value
        choices = list(OPTIONS[k].choices) if k in OPTIONS and OPTIONS[k].choices else \
            list(getattr(self.session.source, "OPTIONS", {}).get(k, (None, ()))[1])
        self._updating = True
        try:
            self._cmp_val.options = choices
            if value in choices:
                self._cmp_val.value = value
            elif choices:
                cur = self.session.options.get(k)
                self._cmp_val.value = next((c for c in reversed(choices) if c != cur), choices[-1])
        finally:
            self._updating = False

    def _on_compare(self):
        if self._updating:
            return
        s = self.session
        mode = self._cmp_mode.value
        wanted = (mode, self._cmp_key.value, self._cmp_val.value, bool(self._cmp_err.value))
        current = ("off" if not s.compare else self._split_mode, *(next(iter(s.compare.items())) if s.compare
                                                                   else (self._cmp_key.value, self._cmp_val.value)),
                   s.error_enabled)
        if wanted == current or (mode == "off" and not s.compare and wanted[3] == s.error_enabled):
            return   # a front end echoing the value it was given
        try:
            if mode == "off" or self._cmp_key.value is None:
                s.set_compare(None)
            else:
                self._split_mode = mode
                s.set_compare({self._cmp_key.value: self._cmp_val.value})
            s.error_enabled = bool(self._cmp_err.value)
        except ValueError as e:
            self._error(e)
            return
        self._update("full")

    def _camera_sliders(self):
        from . import orbit as O
        r, az, el = O.spherical(self.session.source.camera)
        import math
        sl = [W.FloatSlider(value=math.degrees(az), min=-180, max=180, step=1, description="azimuth"),
              W.FloatSlider(value=math.degrees(el), min=-89, max=89, step=1, description="elevation"),
              W.FloatLogSlider(value=r, min=-1, max=2, description="distance")]

        def move(_):
            if self._updating:
                return
            cam = self.session.source.camera
            self.session.source.camera = O.from_spherical(cam, sl[2].value, math.radians(sl[0].value),
                                                          math.radians(sl[1].value))
            self._update("interactive")
        for s in sl:
            s.observe(move, names="value")
        return [W.HTML("<b>camera</b>")] + sl

    # ---- events
    def _on_control(self, key, value, defer=True):
        if self._updating:
            return
        if key in self._widgets and _echo(self._widgets[key][0], self._widgets[key][2].value, value):
            return   # a front end echoing the value it was given (rounded to the slider's step)
        try:
            self.session.apply(key, value)
        except (ValueError, TypeError) as e:
            self._error(e)
            self._sync_controls()
            return
        self._sync_controls()
        if defer:
            self._request("interactive")
        else:
            self._update("interactive")

    def _on_exposure(self, change):
        self._exposure = float(change["new"])
        if self.session.last is not None:
            self._show(self.session.last)

    def _on_msg(self, widget, content, buffers):
        t = content.get("type") if isinstance(content, dict) else None
        s = self.session
        if "drawn" in content:                # the front end's report rides on its other messages too
            self._on_drawn(content["drawn"])
        if t == "camera":
            ox, oy = content.get("orbit", (0, 0))
            px, py = content.get("pan", (0, 0))
            s.orbit(float(ox), float(oy))
            s.pan(float(px), float(py))
            s.zoom(float(content.get("wheel", 0)))
            # acknowledged when its frame starts to render (_render_wanted): the motion that follows
            # then travels while this frame renders, one message at a time
            self._ack_due = True
            # the button is still down: refine on "end" (or after a longer pause, should it be lost)
            self._request("interactive", refine_after=DRAG_REFINE_S)
        elif t == "drawn":
            self._on_drawn(content.get("seq", -1))
        elif t == "end":
            if self._wanted is not None:     # the last motion is not drawn yet: refine after it
                self._wanted = (self._wanted[0], 0.0)
            else:
                self._schedule_refine(0.0)
        elif t == "reset":
            s.reset_camera()
            self._update("full")

    def _on_knob(self, knob, content, buffers):
        """A knob's value (a custom message, see knob.js): set as if synced, acknowledged as the
        frame for it starts to render (_render_wanted), at once when no frame follows."""
        if not isinstance(content, dict) or content.get("type") != "value":
            return
        self._knob_acks.append(knob)
        try:
            knob.value = content.get("value")     # the observer applies it and requests the frame
        except T.TraitError as e:
            self._error(e)
        if self._wanted is None and self._render_soon is None and knob in self._knob_acks:
            self._knob_acks.remove(knob)          # nothing to render (an echo, a refused value)
            knob.send({"type": "ack"})

    def _on_drawn(self, seq):
        """The front end has drawn frame ``seq``: a frame held back by the window may go."""
        try:
            seq = int(seq)
        except (TypeError, ValueError):
            return
        self._drawn_seq = max(seq, self._drawn_seq if self._drawn_seq is not None else -1)
        if self._wanted is not None:     # a frame held back (or about to be) for this report: render it now
            self._cancel("_render_soon")
            self._render_soon = _soon(self._render_wanted)

    def _request(self, quality, refine_after=None):
        """Input from the front end: render its frame as soon as the kernel is free. The handler
        returns at once, so the kernel reports idle and the front end sends the next value while
        this frame renders; input that arrives meanwhile only updates the state, and one frame
        shows all of it (coalesced, never queued). Without an event loop: render now."""
        self._cancel("_refine")
        self._refine_steps = []
        if self._wanted is not None:         # merge: a full request wins, the longer refine delay wins
            q0, r0 = self._wanted
            quality = "full" if "full" in (q0, quality) else quality
            refine_after = r0 if refine_after is None else (refine_after if r0 is None else max(r0, refine_after))
        self._wanted = (quality, refine_after)
        if self._render_soon is None:
            self._render_soon = _soon(self._render_wanted)
            if self._render_soon is None:    # no event loop (a script, a test): now
                self._render_wanted()

    def _render_wanted(self, force=False):
        self._render_soon = None
        if self._wanted is None:
            return
        if not force and self._drawn_seq is not None and self._sent_seq - self._drawn_seq >= MAX_IN_FLIGHT:
            # the front end is MAX_IN_FLIGHT frames behind: wait for its "drawn" (or give up waiting)
            self._render_soon = _later(IN_FLIGHT_WAIT_S, lambda: self._render_wanted(force=True))
            if self._render_soon is not None:
                return
        quality, refine_after = self._wanted
        self._wanted = None
        acked = self._ack_due or bool(self._knob_acks)
        if self._ack_due:
            self._ack_due = False
            self._canvas.send({"type": "ack"})
        while self._knob_acks:
            self._knob_acks.pop().send({"type": "ack"})
        if acked:
            # the kernel's IO thread sends the acknowledgement, and the render below holds the GIL
            # (moderngl's calls keep it): let that thread run first, or the acknowledgement leaves
            # with the frame and the next input starts its journey only then
            time.sleep(IO_YIELD_S)
        self._update(quality, refine_after=refine_after)

    def _update(self, quality, scale=None, step=False, refine_after=None):
        """Render and show one frame. An interactive frame (from input) schedules the
        refinement; a refinement step schedules the next step; a full frame, the snapshot."""
        if not step:
            self._cancel("_refine")
            self._refine_steps = []
            if quality == "full" or self._render_soon is None:
                self._wanted = None          # this frame shows the input that waited
        try:
            f = self.session.frame(quality, scale=scale)
        except Exception as e:  # noqa: BLE001 - shown in the readout; the last good frame stays
            self._error(e)
            return None
        self._show(f)
        if f.scale == 1.0 and quality == "full":
            self._schedule_snapshot()
        elif step:
            self._next_step(0.0)
        else:
            self._schedule_refine(REFINE_S if refine_after is None else refine_after)
        return f

    def _show(self, f):
        exact = f.quality == "full"
        a8 = encode.to_rgb8(f.image, self._exposure, exact=False)
        b8 = encode.to_rgb8(f.image_b, self._exposure, exact=False) if f.image_b is not None else None
        enc = encode.png if exact else encode.jpeg
        cv = self._canvas
        split = self._split_mode if b8 is not None else ""
        self._size_canvas(b8 is not None)
        labels = [_rung_label(self.session.options, self.session.compare, 0),
                  _rung_label(self.session.options, self.session.compare, 1)] if b8 is not None else []
        state = json.dumps({"options": _jsonable(self.session.options), "compare": _jsonable(self.session.compare),
                            "quality": f.quality, "size": [f.width, f.height], "seq": f.seq,
                            "ms": round(f.ms, 2), "ms_b": None if f.ms_b is None else round(f.ms_b, 2),
                            "ack": f.quality == "full" or f.seq % ACK_EVERY == 0,
                            **self.session.source.state()})
        if isinstance(cv, ImageFrame):
            cv.format = "png" if exact else "jpeg"
            cv.split, cv.labels, cv.state, cv.seq = split, labels, state, f.seq
            cv.value = enc(encode.compose(a8, b8, split, cv.divider))
        else:
            with cv.hold_sync():
                cv.mime = "image/png" if exact else "image/jpeg"
                cv.frame = enc(a8)
                cv.frame_b = enc(b8) if b8 is not None else b""
                cv.split, cv.labels, cv.state = split, labels, state
                cv.seq = f.seq
        self._sent_seq = f.seq
        now = _now()
        if f.quality == "full" or now - self._readout_t >= READOUT_S:
            self._readout_t = now
            self._readout.value = _readout_html(self.session, f)

    def _error(self, e):
        msg = str(e).strip() or type(e).__name__
        self._readout.value = (f"<pre style='color:#b00;white-space:pre-wrap;margin:2px 0'>"
                               f"{html.escape(type(e).__name__)}: {html.escape(msg)}</pre>"
                               + (_readout_html(self.session, self.session.last) if self.session.last else ""))

    def _cancel(self, name):
        h = getattr(self, name)
        if h is not None:
            h.cancel()
            setattr(self, name, None)

    def _schedule_refine(self, delay):
        """When the motion stops: the refinement steps (lower resolution first for a slow
        rung), each its own event-loop callback so that new input cuts in between."""
        last = self.session.last
        self._refine_steps = self.session.refine_scales(last.scale if last is not None else 0.0)
        if self._refine_steps and delay > 0:
            # a slow step blocks the kernel while it renders: start it only once the knob has
            # surely stopped (a slider's values come REFINE_S apart or less while it moves)
            p = self.session.predict_ms(*self.session._scaled(self._refine_steps[0]))
            if p is not None and p > 150:
                delay = max(delay, SLOW_REFINE_S)
        self._next_step(delay)

    def _next_step(self, delay):
        self._cancel("_refine")
        if not self._refine_steps:
            return
        self._refine = _later(delay, self._do_refine)
        if self._refine is None:        # no event loop: do it all now
            while self._refine_steps:
                self._do_refine()

    def _do_refine(self):
        self._refine = None
        if not self._refine_steps:
            return
        s = self._refine_steps.pop(0)
        if s >= 1.0:
            self._refine_steps = []
            f = self.session.settle()     # already full size: no second render
            if f is None:
                self._update("full", step=True)
            else:
                self._show(f)
                self._schedule_snapshot()
        else:
            self._update("interactive", scale=s, step=True)

    def _schedule_snapshot(self):
        if self._display_id is None:
            return
        self._cancel("_snap")
        self._snap = _later(SNAPSHOT_S, self._do_snapshot)

    def _do_snapshot(self):
        self._snap = None
        try:
            self.update_snapshot()
        except Exception:  # noqa: BLE001 - a snapshot must never break the view
            pass

    def __repr__(self):
        return f"<glfx.live view {self.session.width}x{self.session.height}: " + \
            self.session.readout_text().replace("\n", "; ") + ">"


class _Options(dict):
    """``view.options``: a dict whose assignments re-render the view."""

    def __init__(self, view):
        super().__init__()
        self._view = weakref.ref(view)

    def _sync(self):
        v = self._view()
        dict.clear(self)
        if v is not None:
            dict.update(self, v.session.options)

    def __getitem__(self, k):
        self._sync()
        return dict.__getitem__(self, k)

    def __iter__(self):
        self._sync()
        return dict.__iter__(self)

    def __len__(self):
        self._sync()
        return dict.__len__(self)

    def __contains__(self, k):
        self._sync()
        return dict.__contains__(self, k)

    def __repr__(self):
        self._sync()
        return dict.__repr__(self)

    def get(self, k, default=None):
        self._sync()
        return dict.get(self, k, default)

    def keys(self):
        self._sync()
        return dict.keys(self)

    def items(self):
        self._sync()
        return dict.items(self)

    def values(self):
        self._sync()
        return dict.values(self)

    def copy(self):
        self._sync()
        return dict(self)

    def __eq__(self, other):
        self._sync()
        return dict.__eq__(self, other)

    def __setitem__(self, k, value):
        self._view().set_options(**{k: value})

    def update(self, *a, **kw):
        self._view().set_options(**dict(*a, **kw))


# ----------------------------------------------------------------------------- helpers

def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (tuple, list)):
        return [_jsonable(x) for x in v]
    if hasattr(v, "item"):
        return v.item()
    return v


def _rung_label(options, compare, i):
    if not compare:
        return ""
    if i == 0:
        return ", ".join(f"{k}={options.get(k)}" for k in compare)
    return ", ".join(f"{k}={v}" for k, v in compare.items())


def _readout_html(session, f):
    r = session.readout(f)
    if not r:
        return ""
    q = "" if r["scale"] == 1 else f" · scale {r['scale']:.2f} while moving"
    rows = [f"<b>{r['ms']:.1f} ms</b> · {r['size']} {r['quality']}{q} · "
            f"{len(r['passes'])} passes: <code>{html.escape(', '.join(r['passes']))}</code>"]
    if "ms_b" in r:
        rows.append(f"right ({html.escape(r['compare'])}): <b>{r['ms_b']:.1f} ms</b> · "
                    f"{len(r['passes_b'])} passes: <code>{html.escape(', '.join(r['passes_b']))}</code>")
    if "error" in r:
        e = r["error"]
        rows.append(f"error against {html.escape(e['against'])}: SSIM <b>{e['ssim']:.4f}</b>, "
                    f"relative RMSE <b>{e['rel_rmse']:.4f}</b>")
    rows += [f"<span style='color:#888'>note: {html.escape(n)}</span>" for n in r["notes"]]
    return "<div style='font-size:12px;line-height:1.5'>" + "<br>".join(rows) + "</div>"


def _style():
    return {"description_width": "initial"}


def _make_knob(c: C.Control, kind, value, description=None):
    """A :class:`Knob` for a numeric control (``kind``: the control's kind, or "log" for a part)."""
    common = dict(description=description or c.label, tooltip=c.doc or None)
    if kind == "steps":
        opts = [float(o) if isinstance(o, float) else int(o) for o in c.choices]
        return Knob(choices=opts, value=value if value in opts else opts[0], readout_format="", **common)
    if kind == "int":
        return Knob(min=int(c.low), max=int(c.high), step=1, integer=True, value=int(value), readout_format="",
                    **common)
    if kind == "float":
        return Knob(min=c.low, max=c.high, step=c.step or (c.high - c.low) / 200.0, value=float(value),
                    readout_format=".3f", **common)
    lo, hi = C.log_range(c.low, c.high)
    return Knob(min=lo, max=hi, step=(hi - lo) / 200, log=True, value=max(float(value), c.low),
                readout_format=".3g", **common)


def _make_widget(c: C.Control, knobs=False):
    """The widget for control ``c``; ``knobs``: numeric controls as :class:`Knob` (the anywidget
    transport), else ipywidgets sliders."""
    if knobs and Knob is not None and c.kind in ("steps", "int", "float", "log"):
        return _make_knob(c, c.kind, c.value)
    if knobs and Knob is not None and c.kind == "vec3":
        parts = [_make_knob(c, "log", v, f"{c.label} {ch}") for v, ch in zip(c.value, "rgb")]
        box = W.VBox(parts)
        box._glfx_parts = parts
        return box
    common = dict(description=c.label, style=_style(), tooltip=c.doc or None, layout=W.Layout(width="320px"))
    if c.kind == "choice":
        opts = list(c.choices)
        if len(opts) <= 3 and all(len(str(o)) <= 10 for o in opts):
            return W.ToggleButtons(options=opts, value=c.value, style={"button_width": "80px",
                                                                        "description_width": "initial"},
                                   description=c.label, tooltip=c.doc or None)
        return W.Dropdown(options=opts, value=c.value, **common)
    if c.kind == "steps":
        opts = list(c.choices)
        return W.SelectionSlider(options=opts, value=c.value if c.value in opts else opts[0],
                                 continuous_update=True, **common)
    if c.kind == "int":
        return W.IntSlider(value=int(c.value), min=int(c.low), max=int(c.high), step=1, continuous_update=True,
                           **common)
    if c.kind == "float":
        step = c.step or (c.high - c.low) / 200.0
        return W.FloatSlider(value=float(c.value), min=c.low, max=c.high, step=step, continuous_update=True,
                             readout_format=".3f", **common)
    if c.kind == "log":
        lo, hi = C.log_range(c.low, c.high)
        return W.FloatLogSlider(value=float(c.value), base=10, min=lo, max=hi, step=(hi - lo) / 200,
                                continuous_update=True, readout_format=".3g", **common)
    if c.kind == "color":
        return W.ColorPicker(value=c.value, concise=False, **common)
    if c.kind == "vec3":
        lo, hi = C.log_range(c.low, c.high)
        parts = [W.FloatLogSlider(value=max(float(v), c.low), base=10, min=lo, max=hi, step=(hi - lo) / 200,
                                  continuous_update=True, readout_format=".3g", description=f"{c.label} {ch}",
                                  style=_style(), layout=W.Layout(width="320px"))
                 for v, ch in zip(c.value, "rgb")]
        box = W.VBox(parts)
        box._glfx_parts = parts
        return box
    raise ValueError(f"no widget for control kind {c.kind!r}")


def _same(a, b):
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        try:
            return abs(float(a) - float(b)) <= 1e-9 * max(1.0, abs(float(a)))
        except (TypeError, ValueError):
            return False
    return a == b


def _echo(w, old, new):
    """Whether ``new`` is ``old`` as a slider shows it (within half a step)."""
    if _same(old, new):
        return True
    step = getattr(w, "step", None)
    knob = Knob is not None and isinstance(w, Knob)
    log = isinstance(w, W.FloatLogSlider) or (knob and w.log)
    linear = isinstance(w, W.FloatSlider) or (knob and not (w.log or w.choices or w.integer))
    if step and (log or linear):
        try:
            f = math.log10 if log else float
            return abs(f(float(new)) - f(float(old))) <= step / 2 + 1e-12
        except (TypeError, ValueError):
            return False
    parts = getattr(w, "_glfx_parts", None)
    if parts and isinstance(old, (tuple, list)) and isinstance(new, (tuple, list)):
        return all(_echo(p, o, n) for p, o, n in zip(parts, old, new))
    return False


def _observe(w, fn):
    parts = getattr(w, "_glfx_parts", None)
    if parts:
        for p in parts:
            p.observe(lambda ch: fn(tuple(q.value for q in parts)), names="value")
    else:
        w.observe(lambda ch: fn(ch["new"]), names="value")


def _set_value(w, c):
    parts = getattr(w, "_glfx_parts", None)
    if parts:
        for p, v in zip(parts, c.value):
            if abs(p.value - v) > 1e-12 * max(1.0, abs(v)):
                p.value = max(float(v), 10 ** p.min)
        return
    try:
        if w.value != c.value:
            w.value = c.value
    except T.TraitError:
        pass


def _set_disabled(w, flag):
    for p in getattr(w, "_glfx_parts", None) or [w]:
        p.disabled = flag


_HOOKED = False


def _install_pre_execute():
    """Refresh every live view's saved snapshot before a cell runs (the reader's picture)."""
    global _HOOKED
    if _HOOKED:
        return
    try:
        from IPython import get_ipython
        ip = get_ipython()
    except ImportError:  # pragma: no cover
        return
    if ip is None:
        return

    def refresh(*_a, **_k):
        for v in list(_VIEWS):
            try:
                v.update_snapshot()
            except Exception:  # noqa: BLE001
                pass
    # pre_run_cell, not pre_execute: the comm package fires pre_execute for every widget message,
    # and refreshing the output re-creates the views (it would do so on every mouse move)
    ip.events.register("pre_run_cell", refresh)
    _HOOKED = True
