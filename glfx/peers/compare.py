"""Accuracy against time beside a peer: Mitsuba's time-to-SSIM curve, its converged reference
(cached on disk), its seed-to-seed noise floor, and pyrender's opaque frame as the raster floor.

``glfx bench --peers`` calls :func:`peer_for_ladder` for each ladder after timing its rungs; the
figures are measured in the same run, one process after the other (never at the same time, so
neither steals the other's cores).

* **Curve** (:func:`curve`): Mitsuba at 1, 2, 4, ... samples per pixel up to a budget, each
  render timed after a warm-up (its kernels compiled), each scored by SSIM (CONVENTIONS.md)
  against the truth: Mitsuba's own converged reference where one is made, else the ladder's
  reference. :func:`time_to_ssim` reads off the time to reach a target (log-log interpolation
  between the two renders that bracket it).
* **Reference** (:func:`reference`): two independent renders of ``spp`` samples (seeds 1 and 2);
  their mean is the truth and the SSIM between the two is the noise floor (the truth's own
  noise is below it). Cached in ``<cache>/peers/refs`` by a fingerprint of the scene, the
  image size, the samples and the conversion's version, so a later run only times glfx.
* **Raster floor** (:func:`pyrender_frame_ms`): the scene's meshes drawn opaque by pyrender's
  OffscreenRenderer (one light, no transmission): what a frame costs before any glass effect.
"""
from __future__ import annotations

import hashlib
import math
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .install import cache_dir, cache_dirs

CONVERSION_VERSION = 1
"""Bumped whenever the conversion or the sampling changes what a cached reference holds."""
TARGETS = (0.95, 0.98, 0.99)
"""SSIM levels whose time :func:`curve` reports."""
REFERENCE_SEEDS = (1, 2)


# ----------------------------------------------------------------------------- fingerprint

def _material_state(m) -> str:
    items = sorted((k, v) for k, v in vars(m).items() if not k.startswith("_") or k == "_nd")
    return type(m).__name__ + repr(items)


def fingerprint(scene, width, height, **settings) -> str:
    """A hash of everything that decides a Mitsuba image of ``scene``: camera, environment,
    meshes, transforms, materials, nesting, lights, image size and ``settings``."""
    h = hashlib.sha1()
    c = scene.camera
    h.update(repr((c.eye, c.target, c.up, c.fov_y, int(width), int(height), CONVERSION_VERSION,
                   sorted(settings.items()))).encode())
    env = scene.environment
    h.update(f"{env.kind}:{env.name}".encode())
    if env.data is not None:
        h.update(np.ascontiguousarray(env.data).tobytes())
    index = {id(o): k for k, o in enumerate(scene.objects)}
    for o in scene.objects:
        h.update(np.ascontiguousarray(o.mesh.vertices, np.float64).tobytes())
        h.update(np.ascontiguousarray(o.mesh.faces, np.int64).tobytes())
        h.update(np.ascontiguousarray(o.mesh.vertex_normals, np.float64).tobytes())
        h.update(np.asarray(o.transform, np.float64).tobytes())
        inside = getattr(o, "inside", None)
        h.update(repr((_material_state(o.material), None if inside is None else index.get(id(inside)))).encode())
    for li in scene.lights:
        h.update(repr((li.direction, li.color)).encode())
    return h.hexdigest()[:20]


# ----------------------------------------------------------------------------- reference

@dataclass
class PeerReference:
    """Mitsuba's converged image of a scene: the mean of two independent renders.

    Attributes
    ----------
    image : (H, W, 3) float32
        The mean of ``a`` and ``b``.
    a, b : (H, W, 3) float32
        The two renders (seeds 1 and 2).
    floor_ssim : float
        SSIM(a, b): the seed-to-seed noise floor at ``spp``.
    spp : int
        Samples per pixel of each render.
    ms : list of float
        Their render times (in the run that made them).
    cached : bool
        Read from the cache rather than rendered now.
    path : Path
    versions : list of str
    """
    image: np.ndarray
    a: np.ndarray
    b: np.ndarray
    floor_ssim: float
    spp: int
    ms: list
    cached: bool
    path: Path
    versions: list = field(default_factory=list)


def reference(scene, width: int, height: int, spp: int = 2048, *, pixel: str = "centre", lighting: str = "auto",
              env_height=None, max_depth=None, refresh: bool = False, progress=None) -> PeerReference:
    """Mitsuba's converged reference of ``scene`` (two seeds of ``spp``), from the cache or made now.

    Parameters
    ----------
    scene : glfx.Scene
    width, height : int
        Pixels.
    spp : int, default 2048
        Samples per pixel of each of the two renders.
    pixel, lighting, env_height, max_depth
        As in :func:`glfx.peers.sweep`.
    refresh : bool, default False
        Render again even if the cache holds it.
    progress : callable, optional

    Returns
    -------
    PeerReference
    """
    from .. import metrics
    from .convert import ENV_HEIGHT
    from .mitsuba import sweep
    env_height = env_height or ENV_HEIGHT
    key = fingerprint(scene, width, height, spp=int(spp), pixel=pixel, lighting=lighting, env_height=int(env_height),
                      max_depth=max_depth, seeds=REFERENCE_SEEDS)
    path = next((d / "peers" / "refs" / f"{key}.npz" for d in cache_dirs() if (d / "peers" / "refs" / f"{key}.npz").exists()),
                cache_dir() / "peers" / "refs" / f"{key}.npz")
    if path.exists() and not refresh:
        z = np.load(path, allow_pickle=False)
        return PeerReference(image=z["image"], a=z["a"], b=z["b"], floor_ssim=float(z["floor_ssim"]), spp=int(z["spp"]),
                             ms=[float(x) for x in z["ms"]], cached=True, path=path,
                             versions=[str(v) for v in z["versions"]])
    if progress:
        progress(f"[peers] Mitsuba reference: 2 x {spp} spp at {width}x{height} (cached afterwards in {path.parent})")
    r = sweep(scene, width, height, [spp, spp], list(REFERENCE_SEEDS), pixel=pixel, lighting=lighting,
              env_height=env_height, max_depth=max_depth, progress=progress)
    a, b = r.images
    image = ((a.astype(np.float64) + b) / 2).astype(np.float32)
    floor = metrics.ssim(a, b)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, image=image, a=a, b=b, floor_ssim=floor, spp=spp, ms=np.asarray(r.ms),
                        versions=np.asarray(r.versions))
    tmp.replace(path)
    return PeerReference(image=image, a=a, b=b, floor_ssim=floor, spp=spp, ms=list(r.ms), cached=False, path=path,
                         versions=r.versions)


# ----------------------------------------------------------------------------- curve

@dataclass
class PeerCurve:
    """Mitsuba's error against time on one scene, measured in this run.

    Attributes
    ----------
    spp : list of int
        Samples per pixel of each point.
    ms : list of float
        Median wall time per render at that spp, milliseconds (warm kernels).
    ssim, rel_rmse : list of float
        Mean SSIM and relative RMSE against the truth over the point's repeats.
    truth : str
        What the errors are measured against.
    compile_ms, load_ms : float
        The warm-up render (kernel compilation) and the scene's conversion and loading.
    to_target : dict
        SSIM target -> milliseconds to reach it (None when the budget ran out first).
    images : dict
        spp -> the first render at that spp (for the report's pictures).
    versions : list of str
    """
    spp: list
    ms: list
    ssim: list
    rel_rmse: list
    truth: str
    compile_ms: float = 0.0
    load_ms: float = 0.0
    to_target: dict = field(default_factory=dict)
    images: dict = field(default_factory=dict)
    versions: list = field(default_factory=list)


def time_to_ssim(ms, ssim, target: float):
    """Milliseconds for a curve to reach SSIM ``target``: log-log interpolation of ``1 - SSIM``
    against time between the last point below it and the first at or above it.

    Returns
    -------
    float or None
        None when no point reaches the target.
    """
    pts = sorted(zip(ms, ssim))
    for k, (t, s) in enumerate(pts):
        if s >= target:
            if k == 0:
                return float(t)
            t0, s0 = pts[k - 1]
            e0, e1, et = (max(1.0 - x, 1e-9) for x in (s0, s, target))
            if s0 >= s or e0 <= e1:
                return float(t)
            f = math.log(e0 / et) / math.log(e0 / e1)
            return float(math.exp(math.log(t0) + f * (math.log(t) - math.log(t0))))
    return None


def frame_timer(renderer, rung, width: int, height: int):
    """A callable timing one frame of a bench rung as ``glfx bench`` does (render, then
    ``ctx.finish()``, wall clock), in milliseconds; the rung is rendered once here to warm up."""
    from .. import context
    ctx = renderer.ctx

    def once():
        if rung.render is not None:
            return rung.render()
        return renderer.render(rung.scene, width, height, **rung.options)
    once()

    def timed():
        with context.use(ctx):
            t0 = time.perf_counter()
            once()
            ctx.finish()
            return (time.perf_counter() - t0) * 1e3
    return timed


def curve(scene, width: int, height: int, truth, *, truth_label: str = "reference", budget: int = 256,
          rounds: int = 3, time_limit_s: float = 30.0, timers=None, pixel: str = "centre", lighting: str = "auto",
          env_height=None, max_depth=None, progress=None):
    """Mitsuba's time-to-SSIM curve, spp 1, 2, 4, ... up to ``budget``, interleaved with glfx's frames.

    Each of ``rounds`` rounds times one frame of every entry of ``timers`` and then renders
    every spp level once with Mitsuba (a new seed each time), so glfx and Mitsuba are timed
    under the same load; times are medians over the rounds, SSIM the mean.

    Parameters
    ----------
    scene : glfx.Scene
    width, height : int
    truth : (H, W, 3) array
        The image errors are measured against.
    truth_label : str
        What ``truth`` is, for the report.
    budget : int, default 256
        Largest samples per pixel.
    rounds : int, default 3
        Repetitions of every measurement.
    time_limit_s : float, default 30
        Levels after the first render that took longer than this are dropped (first round).
    timers : dict, optional
        name -> callable returning one frame's milliseconds (:func:`frame_timer`).
    pixel, lighting, env_height, max_depth
        As in :func:`glfx.peers.sweep`.

    Returns
    -------
    (PeerCurve, dict)
        The curve, and name -> median milliseconds of each timer.
    """
    from .. import metrics
    from .convert import ENV_HEIGHT
    from .mitsuba import Session
    if int(budget) < 1 or int(rounds) < 1:
        raise ValueError(f"budget and rounds must be >= 1; got {budget}, {rounds}")
    levels = [1 << k for k in range(int(math.log2(int(budget))) + 1)]
    timers = timers or {}
    truth = np.asarray(truth, np.float32)
    ms = {s: [] for s in levels}
    ssim = {s: [] for s in levels}
    rel = {s: [] for s in levels}
    images, rung_ms = {}, {k: [] for k in timers}
    seed = 1000
    with Session(scene, width, height, pixel=pixel, lighting=lighting, env_height=env_height or ENV_HEIGHT,
                 max_depth=max_depth, progress=progress) as sess:
        for r in range(int(rounds)):
            for name, fn in timers.items():
                rung_ms[name].append(fn())
            for s in list(levels):
                img, t = sess.render(s, seed)
                seed += 1
                ms[s].append(t)
                ssim[s].append(metrics.ssim(img, truth))
                rel[s].append(metrics.relative_rmse(img, truth))
                images.setdefault(s, img)
                if r == 0 and t > 1e3 * time_limit_s:
                    levels = levels[:levels.index(s) + 1]
                    break
        out = PeerCurve(levels, [statistics.median(ms[s]) for s in levels], [float(np.mean(ssim[s])) for s in levels],
                        [float(np.mean(rel[s])) for s in levels], truth_label, compile_ms=sess.compile_ms,
                        load_ms=sess.load_ms, images={s: images[s] for s in levels}, versions=sess.versions)
    out.to_target = {t: time_to_ssim(out.ms, out.ssim, t) for t in TARGETS}
    return out, {k: statistics.median(v) for k, v in rung_ms.items()}


# ----------------------------------------------------------------------------- raster floor

def pyrender_frame_ms(scene, width: int, height: int, frames: int = 9):
    """Median milliseconds of an opaque pyrender frame of the scene's meshes (read back), or None
    when pyrender is not installed (``pip install "glfx[test]"``).

    Every object is drawn as an opaque grey metallic-roughness surface under one directional
    light, with pyrender's default 4x MSAA, colour and depth read back: the cost of a
    rasterised frame before any transmission effect.
    """
    try:
        from ..compat_pyrender import camera_pose, import_pyrender
        pr = import_pyrender()
    except ImportError:
        return None
    near, far = scene.clip_planes()
    s = pr.Scene(bg_color=[0.0, 0.0, 0.0, 0.0], ambient_light=[0.2, 0.2, 0.2])
    for o in scene.objects:
        mat = pr.MetallicRoughnessMaterial(baseColorFactor=[0.7, 0.7, 0.7, 1.0], roughnessFactor=0.5)
        s.add(pr.Mesh.from_trimesh(o.mesh, material=mat, smooth=True), pose=o.transform)
    s.add(pr.DirectionalLight(intensity=3.0), pose=camera_pose(scene.camera))
    s.add(pr.PerspectiveCamera(yfov=math.radians(scene.camera.fov_y), aspectRatio=width / height, znear=near,
                               zfar=far), pose=camera_pose(scene.camera))
    r = pr.OffscreenRenderer(width, height)
    try:
        r.render(s)
        times = []
        for _ in range(int(frames)):
            t0 = time.perf_counter()
            r.render(s)
            times.append((time.perf_counter() - t0) * 1e3)
    finally:
        r.delete()
    return statistics.median(times)


# ----------------------------------------------------------------------------- bench

#: Ladders whose reference averages several rays per pixel: Mitsuba samples the pixel's square.
PIXEL_FOR = {"envmap": "box"}
#: What each ladder's peer comparison means, where it needs saying.
NOTES = {
    "dispersion": "Mitsuba's RGB mode has one index per interface: it renders once per channel's index "
                  "(glfx's dispersion='rgb'); the ladder's reference is 64 wavelengths",
    "sss": "Mitsuba: volumetric path tracing of the same medium behind the same boundary, lit by the light "
           "only; the ladder's reference is glfx's own random walk, sss='traced'",
    "sss-torus": "Mitsuba: volumetric path tracing of the same medium behind the same boundary, lit by the light "
                 "only; the ladder's reference is glfx's own random walk, sss='traced'",
    "envmap": "Mitsuba samples each pixel's square (box filter), like the ladder's 4x4-ray reference",
}


@dataclass
class LadderPeer:
    """What ``glfx bench --peers`` measured for one ladder beside its rungs.

    ``rung_ms`` holds each rung's median frame time re-measured in rounds interleaved with
    Mitsuba's renders (same load for both); ``rung_ssim`` each rung's SSIM against Mitsuba's
    reference when one was made; ``load`` the 1-minute load average before and after.
    """
    ladder: str
    curve: PeerCurve = None
    reference: PeerReference = None
    pyrender_ms: float = None
    note: str = ""
    skipped: str = ""
    rung_ssim: dict = field(default_factory=dict)
    rung_ms: dict = field(default_factory=dict)
    load: tuple = ()


def ladder_scene(rungs):
    """The scene the ladder's rungs render, or None when they render something else (maps, callables)."""
    scenes = [r.scene for r in rungs if r.scene is not None]
    if not scenes or any(r.scene is None for r in rungs):
        return None
    return scenes[0]


def _load():
    try:
        import os
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return float("nan")


def peer_for_ladder(key, reference_image, rungs, rung_images, width, height, *, renderer=None, budget=256,
                    reference_spp=0, rounds=3, time_limit_s=30.0, progress=None) -> LadderPeer:
    """Mitsuba beside one ladder: its curve against the truth (interleaved with the rungs' frames),
    its reference when ``reference_spp`` > 0 (and each rung's SSIM against it), pyrender's
    opaque frame.

    Parameters
    ----------
    key : str
        The ladder.
    reference_image : (H, W, 3) array
        The ladder's own reference (the truth when ``reference_spp`` is 0).
    rungs : list of Rung
    rung_images : list of (H, W, 3) arrays
        Each rung's image, in order.
    width, height : int
    renderer : glfx.renderer.Renderer, optional
        The bench's renderer: the rungs are timed again, interleaved with Mitsuba.
    budget : int, default 256
        Largest spp of the curve.
    reference_spp : int, default 0
        Samples per pixel of each of Mitsuba's two reference renders (0: no Mitsuba reference).
    rounds : int, default 3
        Interleaved rounds (:func:`curve`).
    time_limit_s : float
        See :func:`curve`.
    progress : callable, optional
    """
    from .. import metrics
    scene = ladder_scene(rungs)
    out = LadderPeer(key, note=NOTES.get(key, ""))
    if scene is None:
        out.skipped = "its rungs do not render a scene (maps or images): nothing for Mitsuba to render"
        return out
    if np.asarray(reference_image).ndim != 3:
        out.skipped = "its reference is not a radiance image"
        return out
    pixel = PIXEL_FOR.get(key, "centre")
    truth, label = reference_image, "the ladder's reference"
    if reference_spp:
        out.reference = reference(scene, width, height, reference_spp, pixel=pixel, progress=progress)
        truth, label = out.reference.image, f"Mitsuba, 2 x {reference_spp} spp"
        out.rung_ssim = {r.name: metrics.ssim(img, truth) for r, img in zip(rungs, rung_images)}
        out.rung_ssim[LADDER_REFERENCE] = metrics.ssim(reference_image, truth)
    timers = {} if renderer is None else {r.name: frame_timer(renderer, r, width, height) for r in rungs}
    before = _load()
    out.curve, out.rung_ms = curve(scene, width, height, truth, truth_label=label, budget=budget, rounds=rounds,
                                   time_limit_s=time_limit_s, timers=timers, pixel=pixel, progress=progress)
    out.pyrender_ms = pyrender_frame_ms(scene, width, height)
    out.load = (before, _load())
    return out


LADDER_REFERENCE = "(the ladder's reference)"


def markdown(peers: list, rows: list) -> str:
    """The peers' section of ``bench.md``: per ladder, Mitsuba's curve and the rungs beside it."""
    lines = ["## Peers: Mitsuba 3 beside the rungs", ""]
    for p in peers:
        lines += [f"### {p.ladder}", ""]
        if p.skipped:
            lines += [f"Not compared: {p.skipped}.", ""]
            continue
        c = p.curve
        if p.note:
            lines += [p.note + ".", ""]
        ver = f"{c.versions[0]}, drjit {c.versions[1]}" if len(c.versions) > 1 else "?"
        lines += [f"Mitsuba {ver} (llvm_ad_rgb, one sample per pixel centre per spp), warm-up {c.compile_ms:.0f} ms, "
                  f"scene load {c.load_ms:.0f} ms. Errors against {c.truth}. Times are medians of rounds in which "
                  "every rung's frame and every Mitsuba render alternate (same load for both)"
                  + (f"; load average {p.load[0]:.1f} before, {p.load[1]:.1f} after." if p.load else ".")]
        if p.reference is not None:
            r = p.reference
            lines += [f"Reference: 2 x {r.spp} spp ({'cached' if r.cached else 'rendered in this run'}, "
                      f"{r.path.name}); seed-to-seed noise floor SSIM {r.floor_ssim:.4f}."]
        if p.pyrender_ms is not None:
            lines += [f"Raster floor: pyrender's opaque frame of the same meshes {p.pyrender_ms:.2f} ms."]
        lines += ["", "| Mitsuba spp | ms | SSIM | rel. RMSE |", "|---:|---:|---:|---:|"]
        lines += [f"| {s} | {t:.1f} | {q:.4f} | {e:.3g} |" for s, t, q, e in zip(c.spp, c.ms, c.ssim, c.rel_rmse)]
        reach = ", ".join(f"SSIM {t}: " + (f"{v:.0f} ms" if v is not None else f"not within {c.spp[-1]} spp")
                          for t, v in c.to_target.items())
        lines += ["", f"Time for Mitsuba to reach {reach}.", ""]
        lines += rung_table(p, rows) + [""]
    return "\n".join(lines)


def rung_table(p, rows) -> list:
    """Markdown rows: each rung's frame time, SSIM and time relative to Mitsuba's time to 0.98."""
    t98 = p.curve.to_target.get(0.98)
    vs = "SSIM vs Mitsuba" if p.rung_ssim else "SSIM vs the ladder's reference"
    out = [f"| rung | ms (interleaved) | {vs} | ms / Mitsuba's time to SSIM 0.98 |", "|---|---:|---:|---:|"]
    for r in rows:
        if r["ladder"] != p.ladder:
            continue
        ms = p.rung_ms.get(r["rung"], r["ms"])
        q = p.rung_ssim.get(r["rung"], r["ssim"]) if p.rung_ssim else r["ssim"]
        ratio = f"{ms / t98:.3g}" if t98 else "-"
        out.append(f"| {r['rung']} | {ms:.1f} | {q:.4f} | {ratio} |")
    if LADDER_REFERENCE in p.rung_ssim:
        out.append(f"| {LADDER_REFERENCE} | - | {p.rung_ssim[LADDER_REFERENCE]:.4f} | - |")
    return out


def csv_rows(peers: list) -> list:
    """One row per curve point: ladder, peer, spp, ms, ssim, rel_rmse, truth."""
    out = []
    for p in peers:
        if p.curve is None:
            continue
        for s, t, q, e in zip(p.curve.spp, p.curve.ms, p.curve.ssim, p.curve.rel_rmse):
            out.append({"ladder": p.ladder, "peer": "mitsuba", "spp": s, "ms": t, "ssim": q, "rel_rmse": e,
                        "truth": p.curve.truth})
    return out


def write_reports(rows, out: Path, regs=None):
    """Append the peers' section to ``bench.md``; write ``peers.csv`` and ``peers.png``."""
    import csv
    peers = rows.peers
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "bench.md", "a") as f:
        f.write("\n" + markdown(peers, rows) + "\nPlot: peers.png (1 - SSIM against time, glfx's rungs and Mitsuba's "
                "curve on the same axes).\n")
    with open(out / "peers.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=("ladder", "peer", "spp", "ms", "ssim", "rel_rmse", "truth"))
        w.writeheader()
        for r in csv_rows(peers):
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    plot(rows, out / "peers.png", regs)


def plot(rows, path, regs=None):
    """Write :func:`plot_figure` to ``path`` (PNG); None when no ladder has a Mitsuba curve."""
    import matplotlib.pyplot as plt
    fig = plot_figure(rows, regs)
    if fig is None:
        return None
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_figure(rows, regs=None):
    """1 - SSIM against time per ladder: the rungs (against Mitsuba's reference where there is
    one; the Pareto front joined, the dominated rungs hollow, each by number with a key under the
    panel), Mitsuba's curve by spp, its noise floor and pyrender's opaque frame."""
    import textwrap

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import LogLocator, NullFormatter, StrMethodFormatter

    from ..figure_layout import numbered_key, pareto_front, place_labels
    peers = [p for p in rows.peers if p.curve is not None]
    if not peers:
        return None
    cols = min(3, len(peers))
    nrow = (len(peers) + cols - 1) // cols
    fig, axes = plt.subplots(nrow, cols, figsize=(5.2 * cols, 4.0 * nrow), squeeze=False)
    panels = []                      # per ladder: its axes, peer, rungs, their times and errors
    for ax, p in zip(axes.ravel(), peers):
        rs = [r for r in rows if r["ladder"] == p.ladder]
        key = "ssim_mitsuba" if p.rung_ssim else "ssim"
        panels.append((ax, p, rs, [p.rung_ms.get(r["rung"], r["ms"]) for r in rs],
                       [max(1.0 - r[key], 1e-5) for r in rs]))
    for ax, p, rs, x, y in panels:
        front = pareto_front(x, y)
        others = [k for k in range(len(rs)) if k not in front]
        ax.plot([x[k] for k in front], [y[k] for k in front], "o-", color="tab:blue", lw=1,
                label="glfx Pareto front (best error for its time)")
        if others:
            ax.plot([x[k] for k in others], [y[k] for k in others], "o", mfc="none", color="0.5",
                    label="glfx rung, dominated")
        c = p.curve
        ax.plot(c.ms, [max(1.0 - q, 1e-5) for q in c.ssim], "s--", color="tab:red", label="Mitsuba 3 (spp 1, 2, 4, ...)")
        if p.reference is not None:
            ax.axhline(max(1.0 - p.reference.floor_ssim, 1e-5), color="tab:red", lw=0.8, ls=":",
                       label=f"Mitsuba seed-to-seed floor ({p.reference.spp} spp)")
        ax.axhline(0.02, color="grey", lw=0.6, ls="-.", label="SSIM 0.98")
        if p.pyrender_ms is not None:
            ax.axvline(p.pyrender_ms, color="tab:green", lw=0.9, label=f"pyrender opaque frame {p.pyrender_ms:.1f} ms")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(StrMethodFormatter("{x:g}"))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("time per image, ms")
        ax.set_ylabel("1 - SSIM vs " + ("Mitsuba's reference" if p.rung_ssim else "the ladder's reference"))
        title = regs[p.ladder].title if regs and p.ladder in regs else p.ladder
        ax.set_title(textwrap.fill(title, 52), fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6, loc="best")
    for ax in axes.ravel()[len(peers):]:
        ax.axis("off")
    # the rungs by number in order of time, with a key under the panel; Mitsuba's points by spp; each
    # label where it overlaps no other label or point (as the bench plot places them)
    keys = [numbered_key([r["rung"] for r in rs], x, y, 70) for _, _, rs, x, y in panels]   # (numbers, key)
    lines = max((key.count("\n") + 1 for _, key in keys), default=0)
    fig.set_figheight(fig.get_figheight() + 0.13 * lines * nrow)
    for (ax, *_), (_, key) in zip(panels, keys):
        ax.annotate(key, xy=(0.0, 0.0), xycoords=("axes fraction", ax.xaxis.label), xytext=(0, -3),
                    textcoords="offset points", fontsize=6, ha="left", va="top", color="0.25")
    fig.tight_layout()
    for (ax, p, rs, x, y), (numbers, _) in zip(panels, keys):
        c = p.curve
        points = list(zip(x, y)) + [(t, max(1.0 - q, 1e-5)) for t, q in zip(c.ms, c.ssim)]
        _, texts = place_labels(ax, points, numbers + [f"{s} spp" for s in c.spp], fontsize=6)
        for t in texts:
            if t.get_text().endswith("spp"):
                t.set_color("tab:red")
    return fig


def log(msg):
    print(msg, file=sys.stderr, flush=True)
