"""``glfx tour``: every lesson's figures, rendered on built-in scenes, in one gallery.

Figures live in modules under ``glfx/figures/`` and register themselves::

    @figure("02_refraction", "sphere_single", title="Single interface", caption="...")
    def make():
        return fig              # a matplotlib Figure: titled, panels labelled, colour bars

A bare (H, W, 3) linear image is still saved, but counts as a layout problem (nothing in the PNG
says what it shows). ``run(out_dir)`` renders them all with progress, writes PNGs, an ``index.html`` gallery and a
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


def _save(result, path: Path, exposure: float) -> list:
    """Write ``result`` to ``path``; returns its layout problems: a matplotlib figure's
    (:func:`glfx.figure_layout.problems`), or for a bare image that it is one
    (:func:`glfx.figure_layout.bare_image`: nothing inside the PNG says what it shows)."""
    from . import metrics
    if hasattr(result, "savefig"):
        import matplotlib.pyplot as plt

        from .figure_layout import problems
        found = problems(result)
        result.savefig(path, dpi=100, bbox_inches="tight")
        plt.close(result)
        return found
    img = np.asarray(result)
    if img.ndim not in (2, 3) or not np.all(np.isfinite(img)):
        raise ValueError(f"figure {path.stem} returned an unusable image (shape {img.shape})")
    metrics.save_png(path, img, exposure=exposure)
    from .figure_layout import bare_image
    return [bare_image(img.shape)]


class LessonNotFound(ValueError):
    """``--lesson`` matched no lesson; the message lists them."""


def lessons() -> dict:
    """Lesson notebook stem -> slide title(s), in lecture order (from :mod:`glfx.slides`)."""
    from . import slides
    out: dict = {}
    for s in slides.SLIDES:
        out.setdefault(s.lesson, []).append(s.title)
    return {k: "; ".join(v) for k, v in sorted(out.items())}


def resolve_lessons(queries) -> list:
    """The lessons that ``queries`` name: a number (``2``, ``"02"``), a slug (``"02_refraction"``) or
    a word of the slug or the slide title (``"refraction"``, ``"caustics"``).

    Raises
    ------
    LessonNotFound
        When a query matches no lesson; the message lists every lesson.
    """
    known = lessons()
    out = []
    for q in queries:
        text = str(q).strip().lower()
        if text.isdigit():
            hit = [k for k in known if k.split("_", 1)[0].isdigit() and int(k.split("_", 1)[0]) == int(text)]
        else:
            hit = [k for k in known if text in (k.lower(), k.lower().split("_", 1)[-1])] or \
                  [k for k in known if text in k.lower() or text in known[k].lower()]
        if not hit:
            listing = "\n".join(f"  {k.split('_', 1)[0]}  {k:<28} {known[k]}" for k in known)
            raise LessonNotFound(f"no lesson matches {str(q)!r}; give a number, a slug or a word of one of:\n{listing}")
        out += [k for k in hit if k not in out]
    return out


def run(out_dir="glfx-tour", lessons=None, progress=True) -> list:
    """Render every figure (of ``lessons``, or all) into ``out_dir`` with an ``index.html``.

    ``lessons``: numbers, slugs or words (:func:`resolve_lessons`); a query that matches no lesson
    raises :class:`LessonNotFound` before anything renders."""
    if lessons:
        lessons = resolve_lessons(lessons)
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
        err, layout = None, []
        try:
            layout = _save(f.make(), out / name, f.exposure)
        except Exception as e:  # noqa: BLE001 - one broken figure must not hide the others
            err = f"{type(e).__name__}: {e}"
        ms = (time.perf_counter() - t0) * 1e3
        if progress:
            print(f" {ms:7.0f} ms" + (f"  FAILED: {err}" if err else ""), file=sys.stderr, flush=True)
        rows.append({"lesson": f.lesson, "key": f.key, "title": f.title, "caption": f.caption,
                     "file": name if err is None else None, "ms": ms, "error": err, "layout": layout})
    total = (time.perf_counter() - t_all) * 1e3
    (out / "index.html").write_text(_html(rows, total, ctx_ms, out))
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


def _png_size(path: Path):
    """(width, height) of a PNG from its header, or None."""
    try:
        with open(path, "rb") as f:
            head = f.read(24)
    except OSError:
        return None
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


#: Gallery card widths, CSS pixels: small renders are shown larger (resampled smoothly), wide
#: figures keep their width up to a projector-friendly maximum.
THUMB_MIN, THUMB_MAX = 360, 1000

_STYLE = """body{font-family:system-ui,sans-serif;margin:2em;background:#fafafa;color:#222}
.grid{display:flex;flex-wrap:wrap;gap:1.2em;align-items:flex-start}
.fig{background:#fff;padding:.6em;border-radius:6px;box-shadow:0 1px 3px #0002;box-sizing:content-box}
.fig img{display:block;width:100%;height:auto;image-rendering:auto;cursor:zoom-in}
.fig p{font-size:.85em;margin:.3em 0}.err{color:#b00}table{border-collapse:collapse}
h2 small{font-weight:normal;font-size:.6em;color:#555}h2 a{font-size:.6em;font-weight:normal}
td,th{padding:.2em .6em;border-bottom:1px solid #ddd;text-align:left}
#lightbox{display:none;position:fixed;inset:0;background:#000d;z-index:10;cursor:zoom-out;
align-items:center;justify-content:center;flex-direction:column}
#lightbox.open{display:flex}#lightbox img{width:96vw;height:86vh;object-fit:contain;image-rendering:auto}
#lightbox p{color:#eee;max-width:90vw;font-size:.95em}"""

_SCRIPT = """<div id='lightbox' role='dialog' aria-label='full-size figure'><img alt=''><p></p></div>
<script>
const box = document.getElementById('lightbox');
document.querySelectorAll('a.zoom').forEach(a => a.addEventListener('click', e => {
  e.preventDefault();
  box.querySelector('img').src = a.href;
  box.querySelector('p').textContent = a.dataset.caption || '';
  box.classList.add('open');
}));
box.addEventListener('click', () => box.classList.remove('open'));
document.addEventListener('keydown', e => { if (e.key === 'Escape') box.classList.remove('open'); });
</script>"""


def _notebook_link(lesson, out: Path):
    """A relative link from the gallery to ``lessons/<lesson>.ipynb``, or None when it is absent."""
    import os

    from .slides import ROOT
    nb = ROOT / "lessons" / f"{lesson}.ipynb"
    if not nb.exists():
        return None
    try:
        return Path(os.path.relpath(nb, out.resolve())).as_posix()
    except ValueError:          # another drive
        return nb.as_uri()


def _card(r, out):
    esc = html.escape
    if not r["file"]:
        body = f"<p class='err'>failed: {esc(r['error'] or '')}</p>"
        width = THUMB_MIN
    else:
        size = _png_size(out / r["file"]) or (THUMB_MIN, THUMB_MIN)
        width = int(min(max(size[0], THUMB_MIN), THUMB_MAX))
        body = (f"<a class='zoom' href='{r['file']}' data-caption='{esc(r['title'] + ': ' + r['caption'])}' "
                f"title='open full size ({size[0]}x{size[1]})'><img src='{r['file']}' alt='{esc(r['title'])}' "
                f"width='{size[0]}' height='{size[1]}' loading='lazy'></a>")
    return (f"<div class='fig' style='width:{width}px'>{body}<p><b>{esc(r['title'])}</b> "
            f"<small>({r['ms']:.0f} ms)</small></p><p>{esc(r['caption'])}</p></div>")


def _html(rows, total, ctx_ms, out: Path = Path(".")):
    from . import context
    info = context.info()
    titles = lessons()
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>glfx tour</title><style>", _STYLE,
             "</style></head><body>",
             "<h1>glfx tour: transmittance effects, one slide at a time</h1>",
             f"<p>Rendered headlessly on {html.escape(str(info['renderer']))} ({html.escape(str(info['version']))}) "
             f"in {total / 1e3:.1f} s. Click a figure to see it at full size.</p>"]
    for lesson in dict.fromkeys(r["lesson"] for r in rows):
        link = _notebook_link(lesson, out)
        nb = f" <a href='{html.escape(link)}'>lesson notebook {html.escape(lesson)}.ipynb</a>" if link else \
            f" <small>lessons/{html.escape(lesson)}.ipynb</small>"
        number = lesson.split("_", 1)[0]
        parts.append(f"<h2 id='{html.escape(lesson)}'>{html.escape(number)}. "
                     f"{html.escape(titles.get(lesson, lesson))}{nb}</h2><div class='grid'>")
        parts += [_card(r, out) for r in rows if r["lesson"] == lesson]
        parts.append("</div>")
    parts.append("<h2>Timings</h2><table><tr><th>lesson</th><th>figure</th><th>ms</th></tr>")
    parts += [f"<tr><td>{html.escape(r['lesson'])}</td><td>{html.escape(r['title'])}</td><td>{r['ms']:.0f}</td></tr>"
              for r in rows]
    parts.append(f"<tr><td></td><td>context creation</td><td>{ctx_ms:.0f}</td></tr>"
                 f"<tr><td></td><td><b>total</b></td><td><b>{total:.0f}</b></td></tr></table>")
    parts.append(_SCRIPT + "</body></html>")
    return "\n".join(parts)
