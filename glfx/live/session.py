"""The engine of a live view, without any widget: state, rendering, responsiveness, readout.

A :class:`LiveSession` holds a source (a scene or caustics), the render options of its main
rung, an optional compared rung (the split view) and an optional reference rung (the error
readout). :meth:`LiveSession.frame` renders

* ``quality="interactive"`` while a knob or the camera moves: at the resolution whose
  estimated cost fits ``budget_ms`` (the cost per pixel is measured on every frame), so a
  slow rung such as ``refraction="traced"`` drops resolution instead of falling behind;
* ``quality="full"`` when the motion stops: full resolution, plus the error against the
  reference rung (SSIM and relative RMSE, CONVENTIONS.md), cached per state.

Renders are serialised by a lock, so controls firing from another thread are safe. Frames
are never queued: a caller asks for one frame of the newest state (the widget and the
browser each keep at most one request in flight).
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field

import numpy as np

from . import orbit as _orbit
from .sources import source_for

SCALES = (1.0, 0.75, 0.5, 0.375, 0.25, 0.1875, 0.125, 0.09375, 0.0625)   # 512 px: 512 ... 64, 48, 32


def _fit_predict(samples: dict, px: int) -> float:
    """``a + b * px`` through the measured ``{pixels: ms}`` (least squares, a, b >= 0)."""
    xs = np.array(sorted(samples), np.float64)
    ys = np.array([samples[int(x)] for x in xs], np.float64)
    if len(xs) == 1:
        return float(ys[0] * px / xs[0]) if px > xs[0] else float(ys[0])
    b, a = np.polyfit(xs, ys, 1)
    if b <= 0:
        return float(ys.max())
    if a < 0:
        a, b = 0.0, float(np.dot(xs, ys) / np.dot(xs, xs))
    return float(a + b * px)


@dataclass
class LiveFrame:
    """One displayed frame and what it took."""
    image: np.ndarray            # (h, w, 3) float32 linear: the main rung
    image_b: np.ndarray | None   # the compared rung (split view), same size
    width: int
    height: int
    scale: float                 # rendered size / full size
    quality: str                 # "interactive" or "full"
    ms: float                    # render time of the main rung, wall clock
    ms_b: float | None
    passes: list
    passes_b: list | None
    error: dict | None = None    # {"ssim": ..., "rel_rmse": ..., "against": "refraction='traced'"}
    notes: list = field(default_factory=list)
    seq: int = 0


def _opt_text(d):
    return ", ".join(f"{k}={v!r}" for k, v in d.items())


class LiveSession:
    """State and rendering of a live view.

    Parameters
    ----------
    source : glfx.Scene or glfx.caustics.WaterCaustics
    width, height : int, default 512
        Full-quality frame size.
    compare : dict, optional
        Options that differ for the second pane of the split view (``{"refraction": "traced"}``).
    reference : dict, optional
        Options of the rung the error readout compares against (default: ``compare``).
    budget_ms : float, default 20
        Interactive frames aim to render within this (both panes together).
    renderer : glfx.renderer.Renderer, optional
    **options
        Render options of the main rung.
    """

    def __init__(self, source, *, width=512, height=512, compare=None, reference=None, budget_ms=20.0,
                 renderer=None, **options):
        self.source = source_for(source)
        for n, v in (("width", width), ("height", height)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 16 <= v <= 4096:
                raise ValueError(f"glfx.live {n} must be a whole number of pixels in [16, 4096]; got {v!r}")
        self.width, self.height = int(width), int(height)
        self.options = self.source.normalise(options)
        self.compare = self._check_rung("compare", compare)
        self.reference = self._check_rung("reference", reference)
        if not (isinstance(budget_ms, (int, float)) and budget_ms > 0):
            raise ValueError(f"budget_ms must be > 0 milliseconds; got {budget_ms!r}")
        self.budget_ms = float(budget_ms)
        self._renderer = renderer
        self._lock = threading.RLock()
        self._cost: dict = {}        # rung key -> ms per pixel (newest measurement)
        self._ref_cache: dict = {}
        self._home = self.source.camera
        self.seq = 0
        self.last: LiveFrame | None = None
        self.error_enabled = True   # the widget's "error vs compared rung" box

    # ---- configuration
    def _check_rung(self, what, rung):
        if rung is None:
            return None
        if not isinstance(rung, dict) or not rung:
            raise ValueError(f"glfx.live {what} must be a dict of render options such as "
                             f"{{'refraction': 'traced'}}; got {rung!r}")
        self.source.normalise({**self.options, **rung})   # a bad value fails here, not at the first frame
        return dict(rung)

    def set_options(self, **changes):
        """Change options of the main rung (validated first: a bad value changes nothing)."""
        with self._lock:
            new = self.source.normalise({**self.options, **changes})
            self.options.clear()
            self.options.update(new)

    def set_compare(self, compare):
        with self._lock:
            self.compare = self._check_rung("compare", compare)

    def set_reference(self, reference):
        with self._lock:
            self.reference = self._check_rung("reference", reference)

    @property
    def renderer(self):
        if self._renderer is None:
            from ..renderer import default_renderer
            self._renderer = default_renderer()
        return self._renderer

    # ---- camera
    def orbit(self, dx, dy):
        if self.source.orbit and (dx or dy):
            self.source.camera = _orbit.orbit(self.source.camera, dx, dy)

    def pan(self, dx, dy):
        if self.source.orbit and (dx or dy):
            self.source.camera = _orbit.pan(self.source.camera, dx, dy, self.height)

    def zoom(self, steps):
        if self.source.orbit and steps:
            self.source.camera = _orbit.zoom(self.source.camera, steps)

    def reset_camera(self):
        if self.source.orbit:
            self.source.camera = self._home

    # ---- rendering
    def rungs(self):
        """``[(options, label)]``: the main rung, then the compared one."""
        out = [(dict(self.options), "")]
        if self.compare:
            out.append(({**self.options, **self.compare}, _opt_text(self.compare)))
        return out

    def _key(self, opts):
        return tuple(sorted((k, repr(v)) for k, v in opts.items()))

    def predict_ms(self, w, h):
        """Predicted render time of all panes at ``w`` x ``h``, from the measured frames.

        Each rung keeps its newest time per frame size; ``ms = a + b * pixels`` is fitted to
        them (a fixed cost per frame and a cost per pixel, both >= 0). With one size measured,
        the time is taken proportional to the pixels (pessimistic for larger frames).
        """
        px = w * h
        total = 0.0
        for opts, _ in self.rungs():
            samples = self._cost.get(self._key(opts))
            if not samples:
                return None
            total += _fit_predict(samples, px)
        return total

    def interactive_size(self):
        """``(w, h, scale)`` an interactive frame renders at: the largest of the scales 1, 3/4,
        1/2, 3/8, 1/4, 3/16, 1/8, 3/32 and 1/16 whose predicted time fits ``budget_ms`` (the
        smallest where none does: the traced rung on this CPU, a few frames a second)."""
        for s in SCALES:
            w, h = self._scaled(s)
            p = self.predict_ms(w, h)
            if p is None and s == 1.0:
                return w, h, s
            if p is not None and p <= self.budget_ms:
                return w, h, s
        return (*self._scaled(SCALES[-1]), SCALES[-1])

    def _first_use_count(self):
        """Programs compiled and GPU resources built so far (a frame that adds to them paid a
        one-off cost)."""
        from .. import shaderlib
        cache = getattr(self._renderer, "cache", None)
        return shaderlib.stats.get("compiled", 0) + (cache.stats.get("misses", 0) if cache is not None else 0)

    def _scaled(self, s):
        return max(8, round(self.width * s)), max(8, round(self.height * s))

    def refine_scales(self, after: float) -> list:
        """The scales a progressive refinement renders after a frame at scale ``after``:
        doubling up to 1 (each step a separate frame, so new input can cut in between), or
        straight to 1 when the full frame is predicted to fit four budgets."""
        p = self.predict_ms(*self._scaled(1.0))
        if after >= 1.0:
            return [1.0]
        if p is None or p <= 4 * self.budget_ms:
            return [1.0]
        out, s = [], after
        while s < 1.0:
            s = min(1.0, s * 2)
            out.append(s)
        return out

    def frame(self, quality="full", scale=None) -> LiveFrame:
        """Render the current state once (see the module docstring); ``scale`` overrides the
        size of an ``"interactive"`` frame (a step of a progressive refinement)."""
        if quality not in ("full", "interactive"):
            raise ValueError(f"quality must be 'full' or 'interactive'; got {quality!r}")
        with self._lock:
            if quality == "full":
                w, h, scale = self.width, self.height, 1.0
            elif scale is not None:
                w, h = self._scaled(scale)
            else:
                w, h, scale = self.interactive_size()
            images, times, passes, notes = [], [], [], []
            for opts, _ in self.rungs():
                plan = self.source.plan(opts)
                before = self._first_use_count()
                t0 = time.perf_counter()
                img = self.source.render(self.renderer, w, h, opts, plan)
                ms = (time.perf_counter() - t0) * 1e3
                samples = self._cost.setdefault(self._key(opts), {})
                if self._first_use_count() == before:   # a frame that compiled or uploaded is no guide
                    samples[w * h] = ms
                images.append(img)
                times.append(ms)
                passes.append(self.source.describe(plan))
                notes.append(self._notes(plan, opts))
            two = len(images) > 1
            error = None
            if quality == "full" and self.error_enabled and self._reference_rung():
                same = two and (self.reference is None or self.reference == self.compare)
                error = self._error(images[0], images[1] if same else None)
            self.seq += 1
            f = LiveFrame(images[0], images[1] if two else None, w, h, scale, quality, times[0],
                          times[1] if two else None, passes[0], passes[1] if two else None, error, notes[0],
                          self.seq)
            self.last = f
            return f

    def settle(self):
        """The last frame marked full quality without rendering it again, when it already is
        full size (the error readout is added); ``None`` when it is smaller."""
        with self._lock:
            f = self.last
            if f is None or f.scale < 1.0:
                return None
            if f.quality != "full":
                if self.error_enabled and self._reference_rung():
                    same = f.image_b is not None and (self.reference is None or self.reference == self.compare)
                    f.error = self._error(f.image, f.image_b if same else None)
                self.seq += 1
                f.quality, f.seq = "full", self.seq
            return f

    def _notes(self, plan, opts):
        """The plan's notes, less those about options left at their default (every option is
        passed to the planner, so it notes each one the scene never reads)."""
        out = []
        for n in list(getattr(plan, "notes", []) or []):
            name = n[len("option "):].split("=", 1)[0] if n.startswith("option ") else None
            if name is not None and name in opts and opts[name] == self.source.default(name):
                continue
            out.append(n)
        return out

    def _reference_rung(self):
        return self.reference if self.reference is not None else self.compare

    def reference_image(self):
        """The reference rung at full size for the current state (cached)."""
        ref = self._reference_rung()
        opts = {**self.options, **ref}
        key = (self.source.signature(), self._key(opts), self.width, self.height)
        img = self._ref_cache.get(key)
        if img is None:
            img = self.source.render(self.renderer, self.width, self.height, opts, self.source.plan(opts))
            if len(self._ref_cache) > 8:
                self._ref_cache.clear()
            self._ref_cache[key] = img
        return img

    def _error(self, image, ref=None):
        from .. import metrics
        ref = self.reference_image() if ref is None else ref
        return {"ssim": float(metrics.ssim(image, ref)), "rel_rmse": float(metrics.relative_rmse(image, ref)),
                "against": _opt_text(self._reference_rung())}

    def plan(self):
        """The plan of the main rung now."""
        return self.source.plan(self.options)

    def controls(self):
        """The controls of the current state (:mod:`glfx.live.controls`), with disabled reasons."""
        with self._lock:
            return self.source.controls(self.options, self.source.plan(self.options))

    def apply(self, key, value):
        """Set control ``key`` (``"option:NAME"`` or ``"material:I:PARAM"``) to ``value``."""
        with self._lock:
            what, _, rest = key.partition(":")
            if what == "option":
                self.set_options(**{rest: value})
            elif what == "material":
                i, _, param = rest.partition(":")
                self.source.set_param(int(i), param, value)
            else:
                raise ValueError(f"unknown control {key!r}")

    def readout(self, f: LiveFrame | None = None) -> dict:
        """What the readout shows, as data."""
        f = f or self.last
        if f is None:
            return {}
        out = {"quality": f.quality, "size": f"{f.width}x{f.height}", "scale": f.scale, "ms": f.ms,
               "passes": f.passes, "notes": f.notes}
        if f.image_b is not None:
            out.update(ms_b=f.ms_b, passes_b=f.passes_b, compare=_opt_text(self.compare))
        if f.error:
            out["error"] = f.error
        return out

    def readout_text(self, f: LiveFrame | None = None) -> str:
        """The readout in words (the desktop viewer and ``repr`` show it)."""
        r = self.readout(f)
        if not r:
            return "no frame yet"
        scale = "" if r["scale"] == 1 else f", scale {r['scale']:.2f}"
        lines = [f"{r['size']} ({r['quality']}{scale}): "
                 f"{r['ms']:.1f} ms, {len(r['passes'])} passes: {', '.join(r['passes'])}"]
        if "ms_b" in r:
            lines.append(f"right ({r['compare']}): {r['ms_b']:.1f} ms, {len(r['passes_b'])} passes: "
                         f"{', '.join(r['passes_b'])}")
        if "error" in r:
            e = r["error"]
            lines.append(f"against {e['against']}: SSIM {e['ssim']:.4f}, rel. RMSE {e['rel_rmse']:.4f}")
        lines += [f"note: {n}" for n in r["notes"]]
        return "\n".join(lines)
