"""How each rung's cost grows: ``glfx bench --scaling`` (issue 15, item 4).

Three axes, each measured on a scene built for it, every point in the same run:

* ``pixels``: the glass sphere at 128^2 ... 1024^2 pixels;
* ``triangles``: a glass torus (non-convex) whose tessellation runs from about 1k to 1M
  triangles, at a fixed 128^2;
* ``objects``: 1 ... 50 small glass spheres in a row, at a fixed 128^2; here dynamic cube
  maps are a rung of their own (``dynamic_cube="on"``, against ``"off"``).

Each point is the median of repeated frames after one warm-up frame (the warm-up pays the
one-off costs: compiling programs, building the BVH, uploading the mesh); its first frame is
reported apart (``first_ms``). The growth exponent ``k`` of ``ms ~ n^k`` is the least-squares
slope of log(ms) against log(n) over the upper half of each axis (where fixed per-frame
costs no longer dominate); a choice whose ``k`` exceeds :data:`SUPERLINEAR` is marked
superlinear in the table and the plot. The planner says the same where it can know it in
advance (:meth:`glfx.passes.envmap_dynamic.DynamicCubeEffect.plan_notes`: dynamic cube maps
draw every other object into every object's six faces, quadratic in objects).
"""
from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

SUPERLINEAR = 1.15      # an exponent above this is reported as superlinear
AXES = ("pixels", "triangles", "objects")

#: (axis, rung label, render options); the rungs measured along each axis.
RUNGS = {
    "pixels": [("single", {"refraction": "single"}), ("two-interface", {"refraction": "two-interface"}),
               ("davis-wyman", {"refraction": "davis-wyman"}), ("layered", {"refraction": "layered"}),
               ("traced depth 4", {"refraction": "traced", "trace_depth": 4})],
    "triangles": [("single", {"refraction": "single"}), ("two-interface", {"refraction": "two-interface"}),
                  ("layered", {"refraction": "layered"}), ("traced depth 4", {"refraction": "traced", "trace_depth": 4})],
    "objects": [("single, no dynamic cubes", {"refraction": "single", "dynamic_cube": "off"}),
                ("single, dynamic cubes", {"refraction": "single", "dynamic_cube": "on"}),
                ("traced depth 4", {"refraction": "traced", "trace_depth": 4})],
}
SIZES = {"pixels": (128, 256, 512, 1024), "triangles": (32, 64, 128, 256, 512, 1024), "objects": (1, 2, 5, 10, 20, 50)}
QUICK_SIZES = {"pixels": (64, 128, 256), "triangles": (16, 32, 64, 128), "objects": (1, 2, 4, 8)}
FIXED_PX = 128          # the image size of the triangles and objects axes


def torus_scene(segments: int):
    """A glass torus with ``segments`` x ``segments / 2`` quads (``segments**2`` triangles)."""
    from .materials import Glass
    from .meshes import torus
    from .scene import Camera, Environment, Object, Scene
    m = torus(major=0.7, minor=0.3, segments=int(segments), rings=max(3, int(segments) // 2))
    return Scene(camera=Camera(eye=(0.0, 1.6, 3.2), fov_y=40.0), environment=Environment.procedural("studio"),
                 objects=[Object(m, Glass(ior=1.5), name="glass torus")])


def row_scene(n: int):
    """``n`` glass spheres of radius 0.3 in a row along x, all in view."""
    from .materials import Glass
    from .meshes import sphere
    from .scene import Camera, Environment, Object, Scene
    n = int(n)
    width = max(1.0, 0.8 * n)
    objs = []
    for i in range(n):
        t = np.eye(4)
        t[0, 3] = -0.5 * (width - 0.8) + 0.8 * i if n > 1 else 0.0
        objs.append(Object(sphere(radius=0.3, subdivisions=2), Glass(ior=1.5), transform=t, name=f"sphere {i}"))
    dist = 0.5 * width / math.tan(math.radians(20.0)) + 1.0
    return Scene(camera=Camera(eye=(0.0, 0.6, dist), fov_y=40.0), environment=Environment.procedural("studio"),
                 objects=objs)


def triangles_of(scene) -> int:
    return int(sum(len(o.mesh.faces) for o in scene.objects))


def _measure(renderer, scene, w, h, options, frames, max_s):
    """(first-frame ms, median ms of up to ``frames`` frames, stopping once ``max_s`` s are spent)."""
    t0 = time.perf_counter()
    img = renderer.render(scene, w, h, **options)
    first = (time.perf_counter() - t0) * 1e3
    if img is None or not np.all(np.isfinite(img)):
        raise ValueError(f"{options}: a non-finite image at {w}x{h}")
    times, spent = [], 0.0
    while len(times) < frames and (not times or spent < max_s):
        t = time.perf_counter()
        renderer.render(scene, w, h, **options)
        renderer.ctx.finish()
        times.append((time.perf_counter() - t) * 1e3)
        spent += times[-1] / 1e3
    return first, statistics.median(times)


def exponent(ns, ms) -> float:
    """The least-squares slope of log(ms) against log(n) over the upper half of the points
    (at least two): the ``k`` of ``ms ~ n^k`` once fixed costs stop dominating."""
    pts = sorted(zip(ns, ms))
    pts = pts[len(pts) // 2 - (1 if len(pts) % 2 == 0 and len(pts) > 2 else 0):] if len(pts) > 2 else pts
    if len(pts) < 2:
        return float("nan")
    x = np.log([p[0] for p in pts])
    y = np.log([max(p[1], 1e-6) for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def run(axes=AXES, quick=False, frames=3, max_s=2.0, sizes=None, progress=True, out_dir=None) -> dict:
    """Measure every rung of :data:`RUNGS` along ``axes``.

    Parameters
    ----------
    axes : sequence of {"pixels", "triangles", "objects"}
    quick : bool
        Smaller sizes (:data:`QUICK_SIZES`).
    frames : int
        Timed frames per point (fewer once ``max_s`` seconds are spent on it).
    sizes : dict, optional
        Sizes per axis, overriding the defaults (pixels: image side; triangles: the torus's
        segments, giving ``segments**2`` triangles; objects: the count).
    out_dir : path, optional
        Write ``scaling.csv``, ``scaling.md`` and ``scaling.png`` there.

    Returns
    -------
    dict
        ``{"rows": [...], "fits": [...]}``: one row per point (axis, rung, n, ms, first_ms,
        triangles, pixels, objects, note; ``ms`` None with the reason in ``note`` where a
        driver limit stopped the rung, e.g. the layered rung's fragment buffer at 1024^2) and
        one fit per rung and axis (axis, rung, exponent, superlinear).
    """
    from .renderer import Renderer
    bad = [a for a in axes if a not in AXES]
    if bad:
        raise ValueError(f"--scaling axes must be among {', '.join(AXES)}; got {', '.join(bad)}")
    if not (isinstance(frames, int) and frames >= 1):
        raise ValueError(f"frames must be an integer >= 1; got {frames!r}")
    sizes = {**(QUICK_SIZES if quick else SIZES), **(sizes or {})}
    renderer = Renderer()
    rows = []
    for axis in axes:
        for label, opts in RUNGS[axis]:
            limit = None                      # why this rung cannot go larger (a driver limit), once hit
            for s in sizes[axis]:
                if axis == "pixels":
                    from .scenes import glass_sphere
                    scene, w = glass_sphere(subdivisions=4), int(s)
                elif axis == "triangles":
                    scene, w = torus_scene(s), FIXED_PX
                else:
                    scene, w = row_scene(s), FIXED_PX
                tri = triangles_of(scene)
                n = {"pixels": w * w, "triangles": tri, "objects": len(scene.objects)}[axis]
                row = {"axis": axis, "rung": label, "n": n, "ms": None, "first_ms": None, "pixels": w * w,
                       "triangles": tri, "objects": len(scene.objects), "note": ""}
                rows.append(row)
                if limit is not None:
                    row["note"] = "not run: a smaller size already exceeded a limit"
                    continue
                if progress:
                    print(f"[bench --scaling] {axis}: {label} at {s}", file=sys.stderr, flush=True)
                try:
                    row["first_ms"], row["ms"] = _measure(renderer, scene, w, w, opts, frames, max_s)
                except (ValueError, RuntimeError, MemoryError) as e:   # a driver limit: say so, go on
                    limit = row["note"] = str(e).splitlines()[0][:300]
                    if progress:
                        print(f"[bench --scaling] {axis}: {label} at {s}: {limit}", file=sys.stderr, flush=True)
            renderer.cache.clear()          # the next rung starts with no meshes or BVHs of this one
    fits = []
    for axis in axes:
        for label, _ in RUNGS[axis]:
            rs = [r for r in rows if r["axis"] == axis and r["rung"] == label and r["ms"] is not None]
            k = exponent([r["n"] for r in rs], [r["ms"] for r in rs])
            fits.append({"axis": axis, "rung": label, "exponent": k, "superlinear": bool(k > SUPERLINEAR)})
    out = {"rows": rows, "fits": fits}
    if out_dir is not None:
        write_reports(out, Path(out_dir))
    return out


_UNIT = {"pixels": "pixels", "triangles": "triangles", "objects": "objects"}


def _tick(axis, n):
    if axis == "pixels":
        side = int(round(math.sqrt(n)))
        return f"{side}\u00b2"
    if n >= 1000:
        return f"{n / 1000:.1f}k" if n < 10_000 else f"{n / 1000:.0f}k" if n < 1_000_000 else f"{n / 1e6:.1f}M"
    return str(n)


def markdown(result) -> str:
    """The fits and the points as Markdown tables."""
    lines = ["| axis | rung | growth exponent k (ms ~ n^k) | |", "|---|---|---:|---|"]
    for f in result["fits"]:
        lines.append(f"| {f['axis']} | {f['rung']} | {f['exponent']:.2f} | "
                     f"{'**superlinear**' if f['superlinear'] else ''} |")
    lines += ["", "| axis | rung | n | ms (median) | first frame ms |", "|---|---|---:|---:|---:|"]
    for r in result["rows"]:
        if r["ms"] is None:
            lines.append(f"| {r['axis']} | {r['rung']} | {r['n']} | - | {r['note']} |")
        else:
            lines.append(f"| {r['axis']} | {r['rung']} | {r['n']} | {r['ms']:.1f} | {r['first_ms']:.0f} |")
    return "\n".join(lines) + "\n"


def from_csv(path) -> dict:
    """A result read back from ``scaling.csv`` (its fits recomputed), e.g. to redraw the plot."""
    import csv
    rows = []
    for r in csv.DictReader(open(path)):
        rows.append({**r, "n": int(r["n"]), "ms": float(r["ms"]) if r["ms"] else None,
                     "first_ms": float(r["first_ms"]) if r["first_ms"] else None,
                     "pixels": int(r["pixels"]), "triangles": int(r["triangles"]), "objects": int(r["objects"]),
                     "note": r.get("note", "")})
    fits = []
    for axis, rung in dict.fromkeys((r["axis"], r["rung"]) for r in rows):
        rs = [r for r in rows if r["axis"] == axis and r["rung"] == rung and r["ms"] is not None]
        k = exponent([r["n"] for r in rs], [r["ms"] for r in rs])
        fits.append({"axis": axis, "rung": rung, "exponent": k, "superlinear": bool(k > SUPERLINEAR)})
    return {"rows": rows, "fits": fits}


def write_reports(result, out: Path):
    import csv
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "scaling.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["axis", "rung", "n", "ms", "first_ms", "pixels", "triangles", "objects",
                                          "note"])
        w.writeheader()
        for r in result["rows"]:
            w.writerow(r)
    (out / "scaling.md").write_text("# glfx bench --scaling\n\n" + markdown(result))
    import matplotlib.pyplot as plt
    fig = plot_figure(result)
    fig.savefig(out / "scaling.png", dpi=110)
    plt.close(fig)


def plot_figure(result):
    """One log-log panel per axis: each rung's median frame time against n, its exponent in
    the legend (superlinear ones marked), and a dashed slope-1 guide."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter, NullLocator
    axes_ = list(dict.fromkeys(r["axis"] for r in result["rows"]))
    fig, axs = plt.subplots(1, max(1, len(axes_)), figsize=(5.6 * max(1, len(axes_)), 6.0), squeeze=False)
    fits = {(f["axis"], f["rung"]): f for f in result["fits"]}
    names = list(dict.fromkeys(r["rung"] for r in result["rows"]))
    colour = {name: f"C{i % 10}" for i, name in enumerate(names)}     # a rung keeps its colour in every panel
    for ax, axis in zip(axs[0], axes_):
        rungs = list(dict.fromkeys(r["rung"] for r in result["rows"] if r["axis"] == axis))
        lo = None
        for rung in rungs:
            rs = sorted((r for r in result["rows"] if r["axis"] == axis and r["rung"] == rung and r["ms"] is not None),
                        key=lambda r: r["n"])
            if not rs:
                continue
            f = fits[(axis, rung)]
            tag = ", superlinear" if f["superlinear"] else ""
            ax.plot([r["n"] for r in rs], [r["ms"] for r in rs], "o-", color=colour[rung],
                    label=f"{rung}: k = {f['exponent']:.2f}{tag}", lw=2.2 if f["superlinear"] else 1.4)
            lo = rs[0] if lo is None or rs[0]["ms"] < lo["ms"] else lo
        ns = sorted({r["n"] for r in result["rows"] if r["axis"] == axis})
        if lo is not None and len(ns) > 1:
            ax.plot(ns, [lo["ms"] * n / ns[0] for n in ns], "--", color="0.6", lw=1, label="slope 1 (linear)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_xticks(ns, [_tick(axis, n) for n in ns], fontsize=8)
        ax.set_xlabel({"pixels": "pixels per frame", "triangles": f"triangles (torus, {FIXED_PX}x{FIXED_PX})",
                       "objects": f"glass objects ({FIXED_PX}x{FIXED_PX})"}[axis])
        ax.set_ylabel("frame time, ms (median)")
        ax.set_title(f"cost against {_UNIT[axis]}", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=1, frameon=False)
    fig.suptitle("glfx bench --scaling: how each rung's frame time grows (log-log; k from the upper half)",
                 fontsize=10)
    fig.tight_layout()
    return fig
