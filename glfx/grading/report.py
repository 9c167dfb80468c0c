"""What ``glfx check`` shows a student: a table in the terminal, images and an HTML report.

For a scene test: ``actual.png``, ``expected.png``, ``diff.png`` (|actual - expected|, scaled),
``ssim.png`` (the SSIM map: white where the images agree) and, when the ``flip-evaluator``
package is installed, ``flip.png`` (NVIDIA's FLIP error map, magma colours). For a function
test: ``plot.png``, your values against the expected ones and the error per row.
"""
from __future__ import annotations

import html
from pathlib import Path

import numpy as np

from .. import metrics


def table(report) -> str:
    """The terminal summary: one line per test, the message of every test not passed."""
    lines = [f"{report.assignment}: {report.submission}", ""]
    lines.append(report.compile_output.rstrip())
    lines.append("")
    width = max([len(r.name) for r in report.results] + [10])
    for r in report.results:
        mark = "PASS" if r.passed else "FAIL"
        lines.append(f"  {mark}  {r.score:5.2f} / {r.max_score:<5g} {r.name:<{width}}  ({r.wall_s:.2f} s)")
        if not r.passed:
            lines += ["        " + ln for ln in r.output.splitlines()]
    lines += ["", f"Total: {report.score:g} / {report.max_score:g} points in {report.execution_time:.1f} s"]
    return "\n".join(lines)


def _save_rgb8(path, img01):
    import imageio.v3 as iio
    iio.imwrite(path, np.round(np.clip(img01, 0, 1) * 255).astype(np.uint8), extension=".png")


def flip_map(actual, expected, exposure=0.0):
    """FLIP error map (H, W, 3, magma colours in [0, 1]) and mean, or None without flip-evaluator."""
    try:
        import flip_evaluator
    except ImportError:
        return None
    a = metrics.tonemap(actual, exposure).astype(np.float32)
    b = metrics.tonemap(expected, exposure).astype(np.float32)
    fmap, mean, _ = flip_evaluator.evaluate(b, a, "LDR")
    return np.asarray(fmap, np.float32), float(mean)


def _scene_images(r, d):
    metrics.save_png(d / "actual.png", r.actual)
    metrics.save_png(d / "expected.png", r.expected)
    metrics.save_png(d / "diff.png", metrics.diff_image(r.actual, r.expected))
    smap = np.clip(metrics.ssim_map(r.actual, r.expected), 0, 1)
    _save_rgb8(d / "ssim.png", np.repeat(smap[..., None], 3, -1))
    names = ["actual.png", "expected.png", "diff.png", "ssim.png"]
    flip = flip_map(r.actual, r.expected)
    if flip is not None:
        _save_rgb8(d / "flip.png", flip[0])
        names.append("flip.png")
    return names, (f"mean FLIP {flip[1]:.4f}" if flip is not None else "FLIP: pip install flip-evaluator")


def _function_plot(r, d):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    got = np.asarray(r.actual, np.float64).reshape(len(r.actual), -1)
    exp = np.asarray(r.expected, np.float64).reshape(got.shape)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 3.2), dpi=80)
    for c in range(got.shape[1]):
        a1.plot(exp[:, c], np.nan_to_num(got[:, c], nan=0.0), ".", ms=3, label=f"component {c}")
    lo, hi = float(np.nanmin(exp)), float(np.nanmax(exp))
    a1.plot([lo, hi], [lo, hi], "k-", lw=0.8)
    a1.set_xlabel("expected")
    a1.set_ylabel("yours")
    err = np.abs(np.nan_to_num(got, nan=np.inf) - exp).max(-1)
    a2.semilogy(np.maximum(err, 1e-12), ".", ms=3)
    a2.set_xlabel("row")
    a2.set_ylabel("|error|")
    fig.tight_layout()
    fig.savefig(d / "plot.png")
    plt.close(fig)
    return ["plot.png"], ""


def write_html(report, out_dir) -> Path:
    """Write the images and ``index.html`` for a check report; returns the HTML path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for r in report.results:
        imgs, note = [], ""
        if r.actual is not None and r.expected is not None:
            d = out / r.id
            d.mkdir(exist_ok=True)
            imgs, note = (_scene_images if r.kind == "scene" else _function_plot)(r, d)
            imgs = [f"{r.id}/{n}" for n in imgs]
        cells = "".join(f'<figure><img src="{html.escape(p)}"><figcaption>{html.escape(Path(p).stem)}</figcaption>'
                        f"</figure>" for p in imgs)
        colour = "#1a7f37" if r.passed else "#cf222e"
        rows.append(f'<section><h2 style="color:{colour}">{r.score:g} / {r.max_score:g} &mdash; '
                    f"{html.escape(r.name)}</h2><pre>{html.escape(r.output)}</pre>"
                    f"<div class=imgs>{cells}</div><p>{html.escape(note)}</p></section>")
    page = f"""<!doctype html><meta charset="utf-8"><title>glfx check: {html.escape(report.assignment)}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}pre{{white-space:pre-wrap;background:#f6f8fa;
padding:.6em}}.imgs{{display:flex;flex-wrap:wrap;gap:1em}}img{{width:160px;image-rendering:pixelated}}
figure{{margin:0}}</style>
<h1>{html.escape(report.assignment)}: {report.score:g} / {report.max_score:g} points</h1>
<p>{html.escape(report.submission)} &middot; {report.execution_time:.1f} s</p>
<pre>{html.escape(report.compile_output)}</pre>
{''.join(rows)}
"""
    p = out / "index.html"
    p.write_text(page)
    return p
