"""``glfx tour``: every lesson's figures, rendered on built-in scenes, in one gallery.

Figures live in modules under ``glfx/figures/`` and register themselves::

    @figure("02_refraction", "sphere_single", title="Single interface", caption="...")
    def make():
        return image            # (H, W, 3) linear float32, or a matplotlib Figure

``run(out_dir)`` renders them all with progress, writes PNGs, an ``index.html`` gallery and a
timing table, and returns the rows.
"""
from __future__ import annotations

import html
import importlib
import pkgutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FIGURES: dict = {}


@dataclass
class Figure:
    lesson: str
    key: str
    title: str
    caption: str
    make: object
    order: int = 100
    exposure: float = 0.0


def figure(lesson: str, key: str, title: str = "", caption: str = "", order: int = 100, exposure: float = 0.0):
    """Decorator registering a figure of ``lesson``."""
    def deco(fn):
        FIGURES[(lesson, key)] = Figure(lesson, key, title or key, caption, fn, order, exposure)
        return fn
    return deco


def load_figures() -> list:
    try:
        from . import figures
    except ImportError:
        return []
    for m in sorted(pkgutil.iter_modules(figures.__path__), key=lambda m: m.name):
        importlib.import_module(f"{figures.__name__}.{m.name}")
    return sorted(FIGURES.values(), key=lambda f: (f.lesson, f.order, f.key))


def _save(result, path: Path, exposure: float):
    from . import metrics
    if hasattr(result, "savefig"):
        import matplotlib.pyplot as plt
        result.savefig(path, dpi=100, bbox_inches="tight")
        plt.close(result)
        return
    img = np.asarray(result)
    if img.ndim not in (2, 3) or not np.all(np.isfinite(img)):
        raise ValueError(f"figure {path.stem} returned an unusable image (shape {img.shape})")
    metrics.save_png(path, img, exposure=exposure)


def run(out_dir="glfx-tour", lessons=None, progress=True) -> list:
    """Render every figure (of ``lessons``, or all) into ``out_dir`` with an ``index.html``."""
    import matplotlib
    matplotlib.use("Agg")
    from . import context
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t_ctx = time.perf_counter()
    context.default()
    ctx_ms = (time.perf_counter() - t_ctx) * 1e3
    figs = [f for f in load_figures() if not lessons or f.lesson in lessons]
    rows = []
    t_all = time.perf_counter()
    for k, f in enumerate(figs, 1):
        name = f"{f.lesson}__{f.key}.png"
        t0 = time.perf_counter()
        if progress:
            print(f"[{k:>2}/{len(figs)}] {f.lesson}: {f.title} ...", end="", file=sys.stderr, flush=True)
        err = None
        try:
            _save(f.make(), out / name, f.exposure)
        except Exception as e:  # noqa: BLE001 - one broken figure must not hide the others
            err = f"{type(e).__name__}: {e}"
        ms = (time.perf_counter() - t0) * 1e3
        if progress:
            print(f" {ms:7.0f} ms" + (f"  FAILED: {err}" if err else ""), file=sys.stderr, flush=True)
        rows.append({"lesson": f.lesson, "key": f.key, "title": f.title, "caption": f.caption,
                     "file": name if err is None else None, "ms": ms, "error": err})
    total = (time.perf_counter() - t_all) * 1e3
    (out / "index.html").write_text(_html(rows, total, ctx_ms))
    (out / "timings.md").write_text(_timings_md(rows, total, ctx_ms))
    if progress:
        ok = sum(r["error"] is None for r in rows)
        print(f"tour: {ok}/{len(rows)} figures in {total / 1e3:.1f} s -> {out / 'index.html'}", file=sys.stderr)
    return rows


def _timings_md(rows, total, ctx_ms):
    lines = ["| lesson | figure | ms |", "|---|---|---:|"]
    lines += [f"| {r['lesson']} | {r['title']} | {r['ms']:.0f} |" for r in rows]
    lines += [f"| | context creation | {ctx_ms:.0f} |", f"| | **total** | **{total:.0f}** |"]
    return "\n".join(lines) + "\n"


def _html(rows, total, ctx_ms):
    from . import context
    info = context.info()
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>glfx tour</title><style>",
             "body{font-family:system-ui,sans-serif;margin:2em;background:#fafafa;color:#222}",
             ".grid{display:flex;flex-wrap:wrap;gap:1.2em}.fig{background:#fff;padding:.6em;border-radius:6px;",
             "box-shadow:0 1px 3px #0002;max-width:360px}.fig img{max-width:340px;image-rendering:pixelated}",
             ".fig p{font-size:.85em;margin:.3em 0}.err{color:#b00}table{border-collapse:collapse}",
             "td,th{padding:.2em .6em;border-bottom:1px solid #ddd;text-align:left}</style></head><body>",
             "<h1>glfx tour: transmittance effects, one slide at a time</h1>",
             f"<p>Rendered headlessly on {html.escape(str(info['renderer']))} ({html.escape(str(info['version']))}) "
             f"in {total / 1e3:.1f} s.</p>"]
    for lesson in dict.fromkeys(r["lesson"] for r in rows):
        parts.append(f"<h2>{html.escape(lesson)}</h2><div class='grid'>")
        for r in rows:
            if r["lesson"] != lesson:
                continue
            body = (f"<img src='{r['file']}' alt='{html.escape(r['title'])}'>" if r["file"]
                    else f"<p class='err'>failed: {html.escape(r['error'] or '')}</p>")
            parts.append(f"<div class='fig'>{body}<p><b>{html.escape(r['title'])}</b> "
                         f"<small>({r['ms']:.0f} ms)</small></p><p>{html.escape(r['caption'])}</p></div>")
        parts.append("</div>")
    parts.append("<h2>Timings</h2><table><tr><th>lesson</th><th>figure</th><th>ms</th></tr>")
    parts += [f"<tr><td>{html.escape(r['lesson'])}</td><td>{html.escape(r['title'])}</td><td>{r['ms']:.0f}</td></tr>"
              for r in rows]
    parts.append(f"<tr><td></td><td>context creation</td><td>{ctx_ms:.0f}</td></tr>"
                 f"<tr><td></td><td><b>total</b></td><td><b>{total:.0f}</b></td></tr></table></body></html>")
    return "\n".join(parts)
