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

from .install import cache_dir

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
    path = cache_dir() / "peers" / "refs" / f"{key}.npz"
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


def curve(scene, width: int, height: int, truth, *, truth_label: str = "reference", budget: int = 256,
          repeats: int = 2, time_limit_s: float = 30.0, pixel: str = "centre", lighting: str = "auto",
          env_height=None, max_depth=None, progress=None) -> PeerCurve:
    """Mitsuba's time-to-SSIM curve: spp 1, 2, 4, ... up to ``budget``, ``repeats`` seeds each.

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
    repeats : int, default 2
        Independent renders per spp (seeds 1000, 1001, ...); time is their median, SSIM their mean.
    time_limit_s : float, default 30
        Stop doubling once one render took longer than this.
    pixel, lighting, env_height, max_depth
        As in :func:`glfx.peers.sweep`.

    Returns
    -------
    PeerCurve
    """
    from .. import metrics
    from .convert import ENV_HEIGHT
    from .mitsuba import sweep
    if int(budget) < 1 or int(repeats) < 1:
        raise ValueError(f"budget and repeats must be >= 1; got {budget}, {repeats}")
    levels = [1 << k for k in range(int(math.log2(int(budget))) + 1)]
    spp = [s for s in levels for _ in range(int(repeats))]
    seeds = [1000 + k for k in range(len(spp))]
    r = sweep(scene, width, height, spp, seeds, pixel=pixel, lighting=lighting, env_height=env_height or ENV_HEIGHT,
              max_depth=max_depth, progress=progress, time_limit_s=time_limit_s)
    truth = np.asarray(truth, np.float32)
    out = PeerCurve([], [], [], [], truth_label, compile_ms=r.compile_ms, load_ms=r.load_ms, versions=r.versions)
    for s in dict.fromkeys(r.spp):
        idx = [k for k, x in enumerate(r.spp) if x == s]
        out.spp.append(s)
        out.ms.append(statistics.median(float(r.ms[k]) for k in idx))
        out.ssim.append(float(np.mean([metrics.ssim(r.images[k], truth) for k in idx])))
        out.rel_rmse.append(float(np.mean([metrics.relative_rmse(r.images[k], truth) for k in idx])))
        out.images[s] = r.images[idx[0]]
    out.to_target = {t: time_to_ssim(out.ms, out.ssim, t) for t in TARGETS}
    return out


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
           "only; the ladder's reference is glfx's float64 dipole",
    "envmap": "Mitsuba samples each pixel's square (box filter), like the ladder's 4x4-ray reference",
}


@dataclass
class LadderPeer:
    """What ``glfx bench --peers`` measured for one ladder beside its rungs."""
    ladder: str
    curve: PeerCurve = None
    reference: PeerReference = None
    pyrender_ms: float = None
    note: str = ""
    skipped: str = ""
    rung_ssim: dict = field(default_factory=dict)      # rung name -> SSIM against Mitsuba's reference


def ladder_scene(rungs):
    """The scene the ladder's rungs render, or None when they render something else (maps, callables)."""
    scenes = [r.scene for r in rungs if r.scene is not None]
    if not scenes or any(r.scene is None for r in rungs):
        return None
    return scenes[0]


def peer_for_ladder(key, reference_image, rungs, rung_images, width, height, *, budget=256, reference_spp=0,
                    time_limit_s=30.0, progress=None) -> LadderPeer:
    """Mitsuba beside one ladder: its curve against the truth, its reference (when
    ``reference_spp`` > 0, also each rung's SSIM against it) and pyrender's opaque frame.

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
    budget : int, default 256
        Largest spp of the curve.
    reference_spp : int, default 0
        Samples per pixel of each of Mitsuba's two reference renders (0: no Mitsuba reference).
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
        out.rung_ssim["(the ladder's reference)"] = metrics.ssim(reference_image, truth)
    out.curve = curve(scene, width, height, truth, truth_label=label, budget=budget, pixel=pixel,
                      time_limit_s=time_limit_s, progress=progress)
    out.pyrender_ms = pyrender_frame_ms(scene, width, height)
    return out


def markdown(peers: list, rows: list) -> str:
    """The peers' section of ``bench.md``."""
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
        lines += [f"Mitsuba {ver} (llvm_ad_rgb), warm-up {c.compile_ms:.0f} ms, scene load {c.load_ms:.0f} ms; "
                  f"errors against {c.truth}."]
        if p.reference is not None:
            r = p.reference
            lines += [f"Reference: 2 x {r.spp} spp ({'cached' if r.cached else 'rendered in this run'}, "
                      f"{r.path.name}); seed-to-seed noise floor SSIM {r.floor_ssim:.4f}."]
        if p.pyrender_ms is not None:
            lines += [f"Raster floor: pyrender's opaque frame {p.pyrender_ms:.2f} ms."]
        lines += ["", "| Mitsuba spp | ms | SSIM | rel. RMSE |", "|---:|---:|---:|---:|"]
        lines += [f"| {s} | {t:.1f} | {q:.4f} | {e:.3g} |" for s, t, q, e in zip(c.spp, c.ms, c.ssim, c.rel_rmse)]
        reach = ", ".join(f"SSIM {t}: " + (f"{v:.0f} ms" if v is not None else f"not within {c.spp[-1]} spp")
                          for t, v in c.to_target.items())
        lines += ["", f"Time for Mitsuba to reach {reach}.", ""]
        if p.rung_ssim:
            t98 = c.to_target.get(0.98)
            lines += ["| rung | ms | SSIM vs Mitsuba | ms / Mitsuba's time to 0.98 |", "|---|---:|---:|---:|"]
            for r in rows:
                if r["ladder"] == p.ladder and r["rung"] in p.rung_ssim:
                    ratio = f"{r['ms'] / t98:.3g}" if t98 else "-"
                    lines.append(f"| {r['rung']} | {r['ms']:.2f} | {p.rung_ssim[r['rung']]:.4f} | {ratio} |")
            lines += [f"| (the ladder's reference) | - | {p.rung_ssim['(the ladder' + chr(39) + 's reference)']:.4f} | - |",
                      ""]
    return "\n".join(lines)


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


def pareto_front(x, y) -> list:
    """Indices of the points no other point beats in both x and y (smaller is better), by x."""
    order = sorted(range(len(x)), key=lambda k: (x[k], y[k]))
    front, best = [], float("inf")
    for k in order:
        if y[k] < best:
            front.append(k)
            best = y[k]
    return front


def plot(rows, path, regs=None):
    """1 - SSIM against time per ladder: the rungs (against Mitsuba's reference where there is
    one), Mitsuba's curve, its noise floor and pyrender's opaque frame."""
    import textwrap

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import LogLocator, NullFormatter, StrMethodFormatter
    peers = [p for p in rows.peers if p.curve is not None]
    if not peers:
        return None
    cols = min(3, len(peers))
    nrow = (len(peers) + cols - 1) // cols
    fig, axes = plt.subplots(nrow, cols, figsize=(5.2 * cols, 4.0 * nrow), squeeze=False)
    for ax, p in zip(axes.ravel(), peers):
        rs = [r for r in rows if r["ladder"] == p.ladder]
        key = "ssim_mitsuba" if p.rung_ssim else "ssim"
        x = [r["ms"] for r in rs]
        y = [max(1.0 - r[key], 1e-5) for r in rs]
        ax.plot(x, y, "o", color="tab:blue", label="glfx rungs")
        front = pareto_front(x, y)
        ax.plot([x[k] for k in front], [y[k] for k in front], "-", color="tab:blue", lw=1, alpha=0.6,
                label="glfx Pareto front")
        for r, xi, yi in zip(rs, x, y):
            ax.annotate(r["rung"], (xi, yi), fontsize=6, xytext=(3, 3), textcoords="offset points")
        c = p.curve
        ax.plot(c.ms, [max(1.0 - q, 1e-5) for q in c.ssim], "s--", color="tab:red", label="Mitsuba 3 (spp 1, 2, 4, ...)")
        for s, t, q in zip(c.spp, c.ms, c.ssim):
            ax.annotate(f"{s}", (t, max(1.0 - q, 1e-5)), fontsize=6, color="tab:red", xytext=(2, -8),
                        textcoords="offset points")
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
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def log(msg):
    print(msg, file=sys.stderr, flush=True)
