"""Accuracy against time: every effect's ladder of approximations, measured in one run.

A ladder lives in a module under ``glfx/ladders/`` and registers itself::

    @ladder("envmap", title="Environment-map lookup", order=10)
    def build(width, height, quick):
        return reference_image, [Rung("latlong 128", scene, {"envmap": "latlong"}), ...]

``run()`` renders each rung repeatedly (after a warm-up), takes the median frame time (GL
timer query and wall clock after ``ctx.finish()``), and measures its error against the
ladder's reference in the same process, so ratios between rungs are meaningful.
"""
from __future__ import annotations

import importlib
import pkgutil
import statistics
import sys
import textwrap
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

LADDERS: dict = {}


@dataclass
class Rung:
    """One approximation: a scene rendered with options, or any ``render()`` callable.

    ``reference=True`` marks a rung that computes the ladder's reference itself (e.g. the
    traced mode): its measured error must be about zero, which ``tests/test_bench.py`` checks.
    """
    name: str
    scene: object = None
    options: dict = field(default_factory=dict)
    render: object = None
    note: str = ""
    reference: bool = False


@dataclass
class Ladder:
    key: str
    title: str
    build: object
    order: int = 100


def ladder(key: str, title: str = "", order: int = 100):
    """Decorator registering ``build(width, height, quick) -> (reference, rungs)``.

    ``title`` names the effect and the scene, never the rungs: ``quick`` runs fewer of them, and
    the reports add what this run measured against (:func:`ladder_title`)."""
    def deco(fn):
        LADDERS[key] = Ladder(key, title or key, fn, order)
        return fn
    return deco


def load_ladders() -> dict:
    """Import every module in ``glfx.ladders`` and return the registry, sorted by order."""
    try:
        from . import ladders
    except ImportError:
        return {}
    for m in sorted(pkgutil.iter_modules(ladders.__path__), key=lambda m: m.name):
        importlib.import_module(f"{ladders.__name__}.{m.name}")
    return dict(sorted(LADDERS.items(), key=lambda kv: (kv[1].order, kv[0])))


def _frame(rung, width, height, renderer):
    """One frame of ``rung``: its image (or None from a ``render`` callable)."""
    if rung.render is not None:
        return rung.render()
    return renderer.render(rung.scene, width, height, **rung.options)


def _timed_frame(rung, width, height, renderer):
    """``(image, wall ms, gpu ms)`` of one frame."""
    ctx = renderer.ctx
    from . import context
    with context.use(ctx):
        q = ctx.query(time=True)
        t0 = time.perf_counter()
        with q:
            out = _frame(rung, width, height, renderer)
        ctx.finish()
        return out, (time.perf_counter() - t0) * 1e3, q.elapsed / 1e6


def _time_rung(rung, width, height, frames, renderer):
    """Render once to warm caches, then ``frames`` times; returns (image, wall ms list, gpu ms list)."""
    img = _frame(rung, width, height, renderer)
    walls, gpus = [], []
    out = None
    for _ in range(frames):
        out, wall, gpu = _timed_frame(rung, width, height, renderer)
        walls.append(wall)
        gpus.append(gpu)
    return (out if out is not None else img), walls, gpus


def _time_interleaved(rungs, width, height, frames, renderer, progress=None):
    """Every rung rendered once to warm caches, then ``frames`` rounds of one frame of every rung:
    each rung's median is taken under the load the others met (a shared machine's load drifts
    over a run of minutes). Returns ``[(image, wall ms list, gpu ms list)]`` in ``rungs``' order."""
    out = []
    for k, rung in enumerate(rungs):
        if progress:
            progress(f"{rung.name} (warm-up, {k + 1}/{len(rungs)})")
        out.append([_frame(rung, width, height, renderer), [], []])
    for f in range(frames):
        if progress:
            progress(f"round {f + 1}/{frames} of every rung")
        for k, rung in enumerate(rungs):
            img, wall, gpu = _timed_frame(rung, width, height, renderer)
            out[k][0] = img if img is not None else out[k][0]
            out[k][1].append(wall)
            out[k][2].append(gpu)
    return [tuple(o) for o in out]


class Rows(list):
    """The rows of :func:`run`; ``peers`` holds what ``peers=`` measured beside them
    (:class:`glfx.peers.compare.LadderPeer`, one per ladder)."""
    peers: list = []
    interleaved: bool = False


def _build(lad, width, height, quick, scene):
    if scene is None:
        return lad.build(width, height, quick)
    import inspect
    if "scene" not in inspect.signature(lad.build).parameters:
        raise ValueError(f"ladder {lad.key!r} measures its own scene; a scene can be given to: "
                         + ", ".join(k for k, v in LADDERS.items() if "scene" in inspect.signature(v.build).parameters))
    return lad.build(width, height, quick, scene=scene)


def run(names=None, width=128, height=128, frames=5, quick=False, out_dir=None, progress=True,
        scene=None, peers=None, interleave=False):
    """Measure the ladders ``names`` (all when ``None``).

    Parameters
    ----------
    scene : glfx.Scene, optional
        Measure the ladders on this scene instead of their own (ladders whose ``build`` takes
        ``scene``, such as ``refraction``).
    peers : dict, optional
        Also measure Mitsuba 3 beside each ladder, in the same run
        (:func:`glfx.peers.compare.peer_for_ladder`'s keywords: ``budget``, ``reference_spp``,
        ``rounds``, ``time_limit_s``); raises :class:`glfx.peers.PeerUnavailable` first when it
        cannot run.
    interleave : bool, default False
        Time the rungs of a ladder in ``frames`` rounds of one frame of every rung, rather than
        each rung's frames in a row, so every median (and every ratio) is measured under the
        same load (:func:`_time_interleaved`).

    Returns
    -------
    Rows (a list of dict)
        One row per rung: ladder, rung, ms (median wall), gpu_ms (median timer query),
        ratio (to the ladder's fastest rung), rmse, rel_rmse, max_abs, ssim, and with a Mitsuba
        reference ``ssim_mitsuba``; ``rows.peers`` lists the peers' measurements.
    """
    from . import metrics
    from .renderer import Renderer
    regs = load_ladders()
    names = list(regs) if not names else list(names)
    unknown = [n for n in names if n not in regs]
    if unknown:
        raise ValueError(f"unknown ladder(s) {unknown}; known: {', '.join(regs)}")
    if peers is not None:
        from .peers import compare, mitsuba
        mitsuba.check_available()
    renderer = Renderer()
    rows = Rows()
    rows.peers = []
    for n in names:
        lad = regs[n]
        ref, rungs = _build(lad, width, height, quick, scene)
        ref = np.asarray(ref, np.float32)
        lrows = []
        if interleave:
            log = (lambda m, n=n: print(f"[bench] {n}: {m}", file=sys.stderr, flush=True)) if progress else None
            timed = _time_interleaved(rungs, width, height, frames, renderer, log)
        for k, rung in enumerate(rungs):
            if interleave:
                img, walls, gpus = timed[k]
            else:
                if progress:
                    print(f"[bench] {n}: {rung.name} ({k + 1}/{len(rungs)})", file=sys.stderr, flush=True)
                img, walls, gpus = _time_rung(rung, width, height, frames, renderer)
            img = np.asarray(img, np.float32)
            if img.shape != ref.shape or not np.all(np.isfinite(img)):
                raise ValueError(f"ladder {n!r}, rung {rung.name!r}: image of shape {img.shape} with "
                                 f"{int(np.sum(~np.isfinite(img)))} non-finite values; the reference is {ref.shape}")
            lrows.append({"ladder": n, "rung": rung.name, "ms": statistics.median(walls),
                          "gpu_ms": statistics.median(gpus), "rmse": metrics.rmse(img, ref),
                          "rel_rmse": metrics.relative_rmse(img, ref), "max_abs": metrics.max_abs(img, ref),
                          "ssim": metrics.ssim(img, ref), "note": rung.note,
                          "energy": "/".join(f"{e:.2f}" for e in metrics.energy_ratio(img, ref)),
                          "reference": rung.reference, "_img": img})
        fastest = min(r["ms"] for r in lrows) if lrows else 1.0
        for r in lrows:
            r["ratio"] = r["ms"] / fastest
        if peers is not None:
            peer = compare.peer_for_ladder(n, ref, rungs, [r["_img"] for r in lrows], width, height, renderer=renderer,
                                           progress=compare.log if progress else None, **peers)
            for r in lrows:
                if r["rung"] in peer.rung_ssim:
                    r["ssim_mitsuba"] = peer.rung_ssim[r["rung"]]
            rows.peers.append(peer)
        rows += lrows
        if out_dir is not None:
            _save_images(Path(out_dir), n, ref, lrows)
    rows.interleaved = interleave
    if out_dir is not None:
        write_reports(rows, Path(out_dir), width, height, frames, regs)
        if rows.peers:
            compare.write_reports(rows, Path(out_dir), regs)
    for r in rows:
        r.pop("_img", None)
    return rows


def _save_images(out, name, ref, lrows):
    from . import metrics
    d = out / "images" / name
    metrics.save_png(d / "reference.png", ref)
    for i, r in enumerate(lrows):
        metrics.save_png(d / f"{i:02d}.png", r["_img"])


COLUMNS = ("ladder", "rung", "ms", "gpu_ms", "ratio", "rmse", "rel_rmse", "max_abs", "ssim", "energy", "ssim_mitsuba",
           "reference", "note")


def write_reports(rows, out: Path, width, height, frames, regs=None):
    """CSV, markdown table and a PNG plot of error against frame time."""
    import csv
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "bench.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items() if k in COLUMNS})
    (out / "bench.md").write_text(markdown(rows, width, height, frames, regs))
    plot(rows, out / "bench.png", regs)


def markdown(rows, width, height, frames, regs=None) -> str:
    from . import context
    info = context.info()
    lines = ["# glfx bench: accuracy against time", "",
             f"{width}x{height} pixels, median of {frames} frames after a warm-up"
             + (" (interleaved: each of the rounds renders every rung of a ladder once, so all are timed under "
                "the same load)" if getattr(rows, "interleaved", False) else "")
             + f", on {info['renderer']} "
             f"({info['version']}). Ratios are to the fastest rung of the same ladder, measured in this run. "
             "Errors are against each ladder's reference: RMSE of linear radiance, and SSIM after tone mapping.", ""]
    for lad in dict.fromkeys(r["ladder"] for r in rows):
        title = ladder_title(lad, rows, regs)
        lines += [f"## {title}", "", "| rung | ms (wall) | ms (GPU query) | ratio | RMSE | rel. RMSE | max abs | SSIM | energy r/g/b |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in rows:
            if r["ladder"] == lad:
                lines.append(f"| {r['rung']}{' (reference)' if r.get('reference') else ''} | {r['ms']:.2f} | {r['gpu_ms']:.2f} | {r['ratio']:.2f} | "
                             f"{r['rmse']:.3g} | {r['rel_rmse']:.3g} | {r['max_abs']:.3g} | {r['ssim']:.4f} | {r.get('energy', '')} |")
        lines.append("")
    return "\n".join(lines)


def ladder_title(lad, rows, regs=None) -> str:
    """The title of ladder ``lad`` in a report: its registered title, and the reference its rows
    of this run were measured against (the first clause their notes share, "reference: ..."), so a
    ``--quick`` run names only what it ran."""
    title = regs[lad].title if regs and lad in regs else lad
    notes = [str(r.get("note") or "") for r in rows if r["ladder"] == lad]
    first = {n.split(";")[0].strip() for n in notes}
    if len(first) == 1 and next(iter(first)).startswith("reference"):
        title += f"; {next(iter(first))}"
    return title


def pareto_front(rows) -> list:
    """Indices of the rungs no other rung beats on both time and error, sorted by time: each is
    faster than every more accurate rung (``ms`` and ``rel_rmse`` of each row)."""
    from . import figure_layout
    return figure_layout.pareto_front([r["ms"] for r in rows], [r["rel_rmse"] for r in rows])


#: Characters per line of a panel's numbered key (7 pt text under a 6 inch panel, from its left edge).
KEY_WIDTH = 84


def panel_labels(rs, numbered):
    """``(names, key)`` of one ladder's points: each rung's own name, or (``numbered``, a crowded
    panel) a number for each rung in order of time, with ``key`` the line(s) under the panel saying
    which rung each number is and which numbers are the Pareto front ("" when not numbered)."""
    from . import figure_layout
    names = [r["rung"] for r in rs]
    if not numbered:
        return names, ""
    return figure_layout.numbered_key(names, [r["ms"] for r in rs], [max(r["rel_rmse"], 1e-7) for r in rs], KEY_WIDTH)


def plot(rows, path, regs=None):
    """Write :func:`plot_figure` to ``path`` (PNG)."""
    import matplotlib.pyplot as plt
    fig = plot_figure(rows, regs)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_figure(rows, regs=None):
    """Error against time, one panel per ladder: every rung a point, the Pareto front (the rungs
    nothing beats on both) joined in order of time, the dominated rungs hollow, labels placed
    where they overlap no other label."""
    import matplotlib

    from . import figure_layout
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import LogLocator, NullFormatter, StrMethodFormatter
    ladders = list(dict.fromkeys(r["ladder"] for r in rows))
    n = max(1, len(ladders))
    cols = min(3, n)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(6.0 * cols, 4.6 * nrows), squeeze=False)
    for ax, lad in zip(axes.ravel(), ladders):
        rs = [r for r in rows if r["ladder"] == lad]
        x = np.array([r["ms"] for r in rs], float)
        y = np.array([max(r["rel_rmse"], 1e-7) for r in rs], float)
        front = pareto_front([{"ms": a, "rel_rmse": b} for a, b in zip(x, y)])
        others = [i for i in range(len(rs)) if i not in front]
        ax.plot(x[front], y[front], "o-", color="tab:blue", label="Pareto front (best error for its time)")
        if others:
            ax.plot(x[others], y[others], "o", mfc="none", color="0.5", label="dominated rung")
        ax.set_xscale("log")
        ax.set_yscale("log")
        wide = x.max() / max(x.min(), 1e-9) > 50        # many decades: 1, 10, 100 only, so ticks stay apart
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0,) if wide else (1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(StrMethodFormatter("{x:g}"))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.margins(x=0.25, y=0.3)
        ax.set_xlabel("frame time, ms (median)")
        ax.set_ylabel("relative RMSE vs reference")
        ax.set_title(textwrap.fill(ladder_title(lad, rows, regs), 60), fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes.ravel()[len(ladders):]:
        ax.axis("off")
    # Every rung by name where the names find free places; in a crowded panel the Pareto front by
    # name and the dominated rungs by number, with a key under the panel (issue 12).
    numbered, height = set(), fig.get_figheight()
    for attempt in range(2):
        drawn = []
        for ax, lad in zip(axes.ravel(), ladders):
            if lad in numbered:
                key = panel_labels([r for r in rows if r["ladder"] == lad], True)[1]
                drawn.append(ax.annotate(key, xy=(0.0, 0.0), xycoords=("axes fraction", ax.xaxis.label),
                                         xytext=(0, -3), textcoords="offset points", fontsize=7,
                                         ha="left", va="top", color="0.25"))
        fig.tight_layout()
        failed = []
        for ax, lad in zip(axes.ravel(), ladders):
            rs = [r for r in rows if r["ladder"] == lad]
            names = panel_labels(rs, lad in numbered)[0]
            ok, texts = figure_layout.place_labels(ax, [(r["ms"], max(r["rel_rmse"], 1e-7)) for r in rs], names)
            drawn += texts
            if not ok and lad not in numbered:
                failed.append(lad)
        if not failed or attempt == 1:
            break
        for t in drawn:
            t.remove()
        numbered.update(failed)
        rows_with_key = {i // cols for i, lad in enumerate(ladders) if lad in numbered}
        fig.set_figheight(height + 0.7 * len(rows_with_key))
    return fig


def read_csv(path) -> list:
    """The rows of a ``bench.csv`` that :func:`write_reports` wrote, numbers as floats (an empty
    cell as NaN), so a run can be re-plotted without measuring again."""
    import csv
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            missing = {"ladder", "rung", "ms", "rel_rmse"} - set(r)
            if missing:
                raise ValueError(f"{path} is not a glfx bench CSV: no column {', '.join(sorted(missing))}")
            out = dict(r)
            for k in ("ms", "gpu_ms", "ratio", "rmse", "rel_rmse", "max_abs", "ssim", "ssim_mitsuba"):
                if k in out:
                    out[k] = float(out[k]) if str(out[k]).strip() else float("nan")
            out["reference"] = str(out.get("reference", "")).strip() == "True"
            rows.append(out)
    return rows


def replot(csv_path, png_path=None):
    """Draw the plot of a committed ``bench.csv`` again (``glfx bench --replot``): to ``png_path``,
    default ``bench.png`` beside the CSV; returns the path written."""
    csv_path = Path(csv_path)
    png_path = Path(png_path) if png_path else csv_path.with_name("bench.png")
    rows = read_csv(csv_path)
    if not rows:
        raise ValueError(f"{csv_path} holds no rungs")
    png_path.parent.mkdir(parents=True, exist_ok=True)
    plot(rows, png_path, load_ladders())
    return png_path
