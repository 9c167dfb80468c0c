"""The ``glfx`` command line: tour | render | plan | bench | peers | view | slides | doctor | check | grade | assignment.

Every subcommand is headless (EGL, no window). Exit codes: 0 success, 1 failure (a render or a
capability failed), 2 bad usage (unknown scene, bad option, unreadable file).
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from .errors import ContextError


class UsageError(Exception):
    """Bad arguments: reported on stderr with exit code 2."""


# ----------------------------------------------------------------------------- helpers

def parse_value(text: str):
    """A render-option value from the command line: int, then float, then true/false, else the string."""
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    return text


def toml_hints(msg: str) -> str:
    """A message about a scene read from a .toml file, with its Python-API hints said in TOML."""
    import re
    return re.sub(r"glfx\.Scene\(lights=\[glfx\.Light\(direction=\(([^)]*)\)\)\]\)",
                  lambda m: f"a light to the scene file: [[lights]] with direction = [{m.group(1)}]", msg)


def parse_options(items) -> dict:
    """``["k=v", ...]`` to ``{k: value}``."""
    out = {}
    for item in items or ():
        key, sep, val = item.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"--option expects key=value, got {item!r}")
        out[key.strip()] = parse_value(val.strip())
    return out


def load_scene(spec: str):
    """``(scene, options, label)`` from a TOML scene file or a built-in scene name."""
    from .scenefile import resolve
    try:
        return resolve(spec)
    except (FileNotFoundError, ValueError) as e:
        raise UsageError(str(e)) from None


def _plan(scene, options):
    from .planner import plan
    try:
        return plan(scene, **options)
    except ValueError as e:
        raise UsageError(str(e)) from None


def stats_line(img) -> str:
    """min / max / mean of the finite values and the NaN and inf counts of a linear image."""
    import numpy as np
    a = np.asarray(img, np.float64)
    fin = a[np.isfinite(a)]
    nan, inf = int(np.isnan(a).sum()), int(np.isinf(a).sum())
    if fin.size == 0:
        return f"shape {a.shape}: no finite values, {nan} NaN, {inf} inf"
    return (f"shape {a.shape}, linear min {fin.min():.4g} max {fin.max():.4g} mean {fin.mean():.4g}, "
            f"{nan} NaN, {inf} inf")


def write_image(path: Path, img, exposure=0.0, operator="clip") -> Path:
    """Write a linear image (:func:`glfx.imageio.write_image`): ``.npy``/``.exr``/``.hdr`` keep linear
    values, ``.png``/``.jpg`` are exposed, tone-mapped and sRGB-encoded."""
    from . import imageio as gio
    try:
        return gio.write_image(path, img, exposure=exposure, operator=operator)
    except ValueError as e:
        raise UsageError(str(e)) from None


def read_image(path: Path):
    """Read an image for ``glfx view``; a ``.npy`` may hold NaN or inf (they are counted, not refused)."""
    import numpy as np
    from . import imageio as gio
    try:
        if path.suffix.lower() != ".npy" or not path.is_file():
            return gio.read_image(path)
        img = gio.read_npy(path)
    except (ValueError, FileNotFoundError) as e:
        raise UsageError(str(e)) from None
    if img.dtype.kind != "f" or img.ndim not in (2, 3) or (img.ndim == 3 and img.shape[-1] not in (3, 4)):
        raise UsageError(f"{path}: expected a float (H, W) or (H, W, 3|4) image; got {img.dtype} {img.shape}")
    img = img if img.ndim == 3 else np.repeat(img[..., None], 3, -1)
    return np.ascontiguousarray(img[..., :3], np.float32)


# ----------------------------------------------------------------------------- subcommands

def cmd_tour(a):
    from . import tour
    try:
        rows = tour.run(a.out, lessons=a.lesson or None, progress=not a.quiet)
    except tour.LessonNotFound as e:
        print(f"glfx tour: {e}", file=sys.stderr)
        return 2
    failed = [r for r in rows if r["error"]]
    print(f"wrote {len(rows) - len(failed)} figure(s) and {Path(a.out) / 'index.html'}")
    for r in failed:
        print(f"FAILED {r['lesson']}/{r['key']}: {r['error']}", file=sys.stderr)
    if not rows:
        print("no figures are registered (glfx/figures/)", file=sys.stderr)
        return 1
    return 1 if failed else 0


def _render(scene, options, width, height):
    from .renderer import default_renderer
    p = _plan(scene, options)
    t0 = time.perf_counter()
    try:
        img = default_renderer().render(scene, width, height, plan=p)
    except ValueError as e:
        raise UsageError(str(e)) from None
    return img, p, (time.perf_counter() - t0) * 1e3


def cmd_render(a):
    from .imageio import WRITERS
    out = Path(a.out or f"{Path(a.scene).stem}.png")
    if out.suffix.lower() not in WRITERS:
        raise UsageError(f"cannot write {out}: use one of {', '.join(WRITERS)}")
    scene, options, label = load_scene(a.scene)
    options.update(parse_options(a.option))
    img, p, ms = _render(scene, options, a.width, a.height)
    write_image(out, img, a.exposure, a.operator)
    opts = ", ".join(f"{k}={v!r}" for k, v in options.items()) or "defaults"
    print(f"rendered {label} at {a.width}x{a.height} with options {opts} in {ms:.0f} ms "
          f"({len(p.passes)} passes: {', '.join(p.names())})")
    print(f"image: {stats_line(img)}")
    print(f"wrote {out}" + (f" (exposure {a.exposure:+g}, {a.operator} tone map, sRGB)" if out.suffix.lower() in (".png", ".jpg", ".jpeg")
                             else " (linear radiance)"))
    return 0


def cmd_plan(a):
    scene, options, label = load_scene(a.scene)
    options.update(parse_options(a.option))
    p = _plan(scene, options)
    print(f"plan for {label}:")
    print(p.explain())
    return 0


def cmd_bench(a):
    from . import bench
    if a.replot:
        if a.ladders or a.scene or a.peers or a.scaling:
            raise UsageError("--replot draws a bench.csv again: give no ladders, --scene, --peers or --scaling with it")
        try:
            png = bench.replot(a.replot, Path(a.out) / "bench.png" if a.out else None)
        except (OSError, ValueError) as e:
            raise UsageError(f"--replot {a.replot}: {e}") from None
        print(f"wrote {png}")
        return 0
    a.out = a.out or "glfx-bench"
    if a.scaling:
        from . import bench_scaling
        if a.ladders or a.scene or a.peers:
            raise UsageError("--scaling measures its own scenes and rungs: give no ladders, --scene or --peers with it")
        try:
            result = bench_scaling.run([x.strip() for x in a.scaling.split(",") if x.strip()], quick=a.quick,
                                       frames=a.frames, out_dir=a.out)
        except ValueError as e:
            raise UsageError(str(e)) from None
        print(bench_scaling.markdown(result))
        out = Path(a.out)
        print(f"wrote {out / 'scaling.csv'}, {out / 'scaling.md'} and {out / 'scaling.png'}")
        return 0
    scene = load_scene(a.scene)[0] if a.scene else None
    peers = None
    if a.peers:
        ref_spp = a.peer_spp if a.peer_spp is not None else (2048 if a.scene else 0)
        peers = {"budget": a.peer_budget, "reference_spp": ref_spp, "time_limit_s": a.peer_seconds,
                 "rounds": a.peer_rounds}
    try:
        rows = bench.run(a.ladders or None, width=a.width, height=a.height, frames=a.frames,
                         quick=a.quick, out_dir=a.out, scene=scene, peers=peers, interleave=a.interleave)
    except ValueError as e:
        raise UsageError(str(e)) from None
    except RuntimeError as e:           # PeerUnavailable says what is missing and how to get it
        print(f"glfx bench --peers: {e}", file=sys.stderr)
        return 1
    if not rows:
        print("no ladders are registered (glfx/ladders/)", file=sys.stderr)
        return 1
    print(bench.markdown(rows, a.width, a.height, a.frames, bench.load_ladders()))
    out = Path(a.out)
    if rows.peers:
        from .peers import compare
        print(compare.markdown(rows.peers, rows))
        print(f"wrote {out / 'bench.csv'}, {out / 'bench.md'}, {out / 'bench.png'}, {out / 'peers.csv'} and "
              f"{out / 'peers.png'}")
        return 0
    print(f"wrote {out / 'bench.csv'}, {out / 'bench.md'} and {out / 'bench.png'}")
    return 0


def cmd_peers(a):
    from . import peers
    if a.action == "setup":
        try:
            p = peers.setup()
        except peers.PeerUnavailable as e:
            print(f"glfx peers setup: {e}", file=sys.stderr)
            return 1
        return 0 if p["ok"] else 1
    if a.action == "status":
        p = peers.probe()
        print(f"Mitsuba: {p.get('mitsuba', 'not installed')}, drjit: {p.get('drjit', '-')}, "
              f"libLLVM: {p['libllvm'] or 'none >= 16 found'}")
        print("ready" if p["ok"] else p["problem"])
        return 0 if p["ok"] else 1
    if not a.scene:
        raise UsageError("glfx peers render needs a SCENE (a .toml file or a built-in scene name)")
    from .imageio import WRITERS
    out = Path(a.out or f"{Path(a.scene).stem}-mitsuba.png")
    if out.suffix.lower() not in WRITERS:
        raise UsageError(f"cannot write {out}: use one of {', '.join(WRITERS)}")
    scene, _, label = load_scene(a.scene)
    try:
        r = peers.sweep(scene, a.width, a.height, [a.spp], [a.seed], warmup=False, pixel=a.pixel)
    except peers.PeerUnavailable as e:
        print(f"glfx peers render: {e}", file=sys.stderr)
        return 1
    write_image(out, r.images[0], a.exposure, a.operator)
    print(f"Mitsuba {r.versions[0]} rendered {label} at {a.width}x{a.height}, {a.spp} spp, in {r.ms[0]:.0f} ms "
          f"(scene load {r.load_ms:.0f} ms{', 3 renders: one per channel index' if r.channels == 3 else ''})")
    print(f"image: {stats_line(r.images[0])}")
    print(f"wrote {out}")
    return 0


def cmd_slides(a):
    from . import slides
    if a.slide:
        try:
            print(slides.describe(slides.get(a.slide)))
        except KeyError as e:
            raise UsageError(e.args[0]) from None
    else:
        print(slides.text())
    gone = slides.missing()
    if gone and a.check:
        print(f"{len(gone)} path(s) of the map are missing: {', '.join(gone)}", file=sys.stderr)
        return 1
    return 0


def cmd_view(a):
    from .imageio import READERS
    if a.window:
        from .live.window import main as window_main
        big = (a.width, a.height) == (256, 256)   # the defaults: a lecture room wants more
        return window_main(a.input, width=512 if big else a.width, height=512 if big else a.height,
                           options=parse_options(a.option),
                           max_seconds=a.seconds)
    p = Path(a.input)
    if p.suffix.lower() in READERS:
        img = read_image(p)
        label = str(p)
        default_out = p.with_suffix(".png") if p.suffix.lower() != ".png" else p.with_name(p.stem + "_view.png")
    else:
        scene, options, label = load_scene(a.input)
        options.update(parse_options(a.option))
        img, _, ms = _render(scene, options, a.width, a.height)
        label = f"{label} rendered at {a.width}x{a.height} in {ms:.0f} ms"
        default_out = Path(f"{p.stem}.png")
    print(f"{label}: {stats_line(img)}")
    import numpy as np
    from . import metrics
    out = metrics.save_png(Path(a.out) if a.out else default_out, img, a.exposure, a.operator)
    bad = int((~np.isfinite(img)).any(-1).sum())
    print(f"wrote {out} (exposure {a.exposure:+g}, {a.operator} tone map, sRGB"
          + (f"; {bad} NaN/inf pixel(s) shown in magenta)" if bad else ")"))
    return 0


def cmd_doctor(a):
    import platform
    from . import context
    print(f"python    {platform.python_version()} ({sys.executable})")
    for mod in ("moderngl", "glcontext", "numpy", "trimesh", "skimage", "imageio"):
        print(f"{mod:<10}{_version(mod)}")
    print("HDR I/O   " + ", ".join(f"{k}: {v}" for k, v in hdr_readers().items()))
    try:
        ctx = context.default()
    except Exception as e:  # noqa: BLE001 - the doctor reports whatever stops the context
        print(f"\nno OpenGL context: {e}", file=sys.stderr)
        says_why = any(w in str(e) for w in ("offers OpenGL", "forked", "zink", context.INSTALL_HINT))
        if not says_why:   # not a driver that is there but too old, not a fork: EGL or Mesa is missing
            print(context.INSTALL_HINT, file=sys.stderr)
        return 1
    info = context.info(ctx)
    print(f"renderer  {info['renderer']}\nversion   {info['version']} (GLSL {info['glsl']})\n"
          f"vendor    {info['vendor']}\nEGL       {info['egl_vendor'] or 'unknown'}\n"
          f"max texture {info['max_texture_size']}, max viewport {info['max_viewport']}")
    rows = context.capabilities(ctx)
    for name, ok, detail in rows:
        print(f"  [{'ok' if ok else 'MISSING'}] {name}" + ("" if ok else f": {detail}"))
    missing = [r for r in rows if not r[1]]
    print("all capabilities present" if not missing else f"{len(missing)} capability(ies) missing")
    return 1 if missing else 0


def _version(mod):
    import importlib
    try:
        m = importlib.import_module(mod)
    except Exception:  # noqa: BLE001
        return "not installed"
    return getattr(m, "__version__", "installed")


def hdr_readers() -> dict:
    """Which maintained readers of .exr and .hdr files can be imported."""
    import importlib.util
    return {".exr (OpenEXR)": "yes" if importlib.util.find_spec("OpenEXR") else "no",
            ".hdr (imagecodecs)": "yes" if importlib.util.find_spec("imagecodecs") else "no"}


GRADING = {"check": "run an assignment's public tests on a submission",
           "grade": "grade submissions (the autograder)",
           "assignment": "list, scaffold or package assignments"}


def run_grading(name: str, argv) -> int:
    """Hand ``argv`` to ``glfx.grading.cli.<name>_main`` (imported only when asked for)."""
    from .grading import cli as gcli
    return int(getattr(gcli, f"{name}_main")(list(argv)) or 0)


# ----------------------------------------------------------------------------- parser

def _size_args(p, default=256):
    p.add_argument("--width", type=_positive_int, default=default, help=f"pixels (default {default})")
    p.add_argument("--height", type=_positive_int, default=default, help=f"pixels (default {default})")


def _positive_int(s):
    try:
        v = int(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of pixels, got {s!r}") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {v}")
    return v


def _finite_float(s):
    try:
        v = float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of stops, got {s!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"exposure must be a finite number of stops, got {s!r} "
                                         "(nan or inf would make every pixel black or white)")
    return v


def _tone_args(p):
    p.add_argument("--exposure", type=_finite_float, default=0.0, help="stops applied before tone mapping (default 0)")
    p.add_argument("--operator", choices=("clip", "reinhard"), default="clip", help="tone map for PNG output")


def _option_arg(p):
    p.add_argument("-o", "--option", action="append", default=[], metavar="KEY=VALUE",
                   help="render option, e.g. refraction=single or wavelengths=16 (repeatable)")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="glfx", description="Teach transmittance effects with small GLSL programs "
                                 "on a headless EGL context.")
    from .version import __version__
    ap.add_argument("--version", action="version", version=f"glfx {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser("tour", help="render every lesson's figures into a gallery (index.html)")
    p.add_argument("--out", default="glfx-tour", help="output folder (default glfx-tour)")
    p.add_argument("--lesson", action="append", help="only this lesson (repeatable): a number (2), a slug (02_refraction) or a word (refraction)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    p.set_defaults(fn=cmd_tour)

    p = sub.add_parser("render", help="render a scene file or a built-in scene to .png/.npy/.exr/.hdr")
    p.add_argument("scene", help="a .toml scene file or a built-in scene name (sphere, prism, ...)")
    p.add_argument("--out", help="output image (default SCENE.png)")
    _size_args(p)
    _option_arg(p)
    _tone_args(p)
    p.set_defaults(fn=cmd_render)

    p = sub.add_parser("plan", help="explain the passes a render of a scene will run, and why")
    p.add_argument("scene", help="a .toml scene file or a built-in scene name")
    _option_arg(p)
    p.set_defaults(fn=cmd_plan)

    p = sub.add_parser("bench", help="time each rung of the accuracy ladders and measure its error")
    p.add_argument("ladders", nargs="*", metavar="LADDER", help="ladders to run (default: all)")
    p.add_argument("--quick", action="store_true", help="fewer, cheaper rungs")
    _size_args(p, 128)
    p.add_argument("--frames", type=_positive_int, default=5, help="timed frames per rung (default 5)")
    p.add_argument("--interleave", action="store_true",
                   help="time every rung once per round, --frames rounds, so all medians and ratios are "
                        "measured under the same load (a shared machine)")
    p.add_argument("--out", default=None, help="output folder (default glfx-bench)")
    p.add_argument("--scene", help="measure the ladders on this scene (a built-in name such as knot, or a .toml "
                                   "file) instead of their own; ladders that take one: refraction")
    p.add_argument("--peers", action="store_true",
                   help="also render with Mitsuba 3 (pip install 'glfx[peers]'; glfx peers setup) and plot its "
                        "time-to-SSIM curve beside the rungs, with pyrender's opaque frame as the raster floor")
    p.add_argument("--peer-budget", type=_positive_int, default=256, metavar="SPP",
                   help="largest samples per pixel of Mitsuba's curve (default 256)")
    p.add_argument("--peer-spp", type=int, default=None, metavar="SPP",
                   help="samples per pixel of each of Mitsuba's two reference renders (cached; default 2048 with "
                        "--scene, else 0: the curve is measured against the ladder's reference)")
    p.add_argument("--peer-rounds", type=_positive_int, default=3, metavar="N",
                   help="rounds of every rung's frame alternating with every Mitsuba render, for medians "
                        "measured under the same load (default 3)")
    p.add_argument("--peer-seconds", type=float, default=30.0, metavar="S",
                   help="stop doubling Mitsuba's spp once one render takes longer than this (default 30)")
    p.add_argument("--scaling", nargs="?", const="pixels,triangles,objects", metavar="AXES",
                   help="instead of the ladders: how each rung's frame time grows with pixels (128^2-1024^2), "
                        "triangles (1k-1M) and objects (1-50), and which choices are superlinear "
                        "(AXES: a comma-separated subset; default all; --quick: smaller sizes)")
    p.add_argument("--replot", metavar="CSV",
                   help="measure nothing: draw the plot of a bench.csv again (to bench.png beside it, or in --out)")
    p.set_defaults(fn=cmd_bench)

    p = sub.add_parser("peers", help="Mitsuba 3 as a peer renderer: setup (fetch libLLVM >= 16), status, render")
    p.add_argument("action", choices=("setup", "status", "render"))
    p.add_argument("scene", nargs="?", help="render: a .toml scene file or a built-in scene name")
    p.add_argument("--out", help="render: image to write (default SCENE-mitsuba.png)")
    p.add_argument("--spp", type=_positive_int, default=64, help="render: samples per pixel (default 64)")
    p.add_argument("--seed", type=int, default=1, help="render: random seed (default 1)")
    p.add_argument("--pixel", choices=("centre", "box"), default="centre",
                   help="render: every sample at the pixel centre (glfx's ray; default) or over the pixel's square")
    _size_args(p, 320)
    _tone_args(p)
    p.set_defaults(fn=cmd_peers)

    p = sub.add_parser("view", help="tone-map an image (.npy/.exr/.hdr) or render a scene to PNG, with stats; "
                       "--window: a live desktop window")
    p.add_argument("input", help="an image file, a .toml scene file or a built-in scene name")
    p.add_argument("--out", help="PNG to write")
    p.add_argument("--window", action="store_true", help="open a live window (a scene, a lesson such as "
                   "02_refraction, or your assignment folder: hot reload on save); needs glfw and a display")
    p.add_argument("--seconds", type=float, default=None, help=argparse.SUPPRESS)  # tests: close after this long
    _size_args(p)
    _option_arg(p)
    _tone_args(p)
    p.set_defaults(fn=cmd_view)

    p = sub.add_parser("slides", help="the lecture as a map: each slide's chunks, twins, effect, options, "
                       "reference, ladder, figures, lesson, assignment and tests")
    p.add_argument("slide", nargs="?", help="one slide (envmap, refraction, fresnel, ...; default: all)")
    p.add_argument("--check", action="store_true", help="exit 1 when a path of the map is missing")
    p.set_defaults(fn=cmd_slides)

    p = sub.add_parser("doctor", help="check the OpenGL context and every capability the lessons need")
    p.set_defaults(fn=cmd_doctor)

    for name, text in GRADING.items():  # their arguments are parsed by glfx.grading.cli
        sub.add_parser(name, help=text, add_help=False)
    return ap


def main(argv=None) -> int:
    """Entry point of the ``glfx`` command; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in GRADING:
        return run_grading(argv[0], argv[1:])
    # "--exposure -inf": argparse would take "-inf" for an option; glue the value to its flag
    argv = [f"{a}={argv[i + 1]}" if a == "--exposure" and i + 1 < len(argv) and argv[i + 1].startswith("-")
            else a for i, a in enumerate(argv)
            if not (i > 0 and argv[i - 1] == "--exposure" and a.startswith("-"))]
    ap = build_parser()
    args = ap.parse_args(argv)
    import warnings
    show = warnings.showwarning

    def plain(message, category, filename, lineno, file=None, line=None):   # no Python file paths
        print(f"glfx {args.command}: warning: {message}", file=sys.stderr)
    warnings.showwarning = plain
    try:
        return args.fn(args)
    except UsageError as e:
        msg = str(e)
        if str(getattr(args, "scene", "") or getattr(args, "input", "") or "").endswith(".toml"):
            msg = toml_hints(msg)
        print(f"glfx {args.command}: error: {msg}", file=sys.stderr)
        return 2
    except ContextError as e:
        print(f"glfx {args.command}: {e}", file=sys.stderr)
        return 1
    finally:
        warnings.showwarning = show


if __name__ == "__main__":
    sys.exit(main())
