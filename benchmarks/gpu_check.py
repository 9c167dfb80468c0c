"""glfx on whatever GL device this machine has, held to llvmpipe: one prepared run.

    python benchmarks/gpu_check.py [--out gpu-check] [--zink] [--env KEY=VALUE ...]
                                   [--pytest-args "-x -q tests/test_x.py"] [--skip-tests]
                                   [--reference DIR] [--bench-size 96] [--timeout 3000]

1. probes the device (renderer, version, vendor, EGL) in a fresh process, and the reference:
   Mesa llvmpipe forced by ``LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe`` (and, where glvnd
   lists Mesa's EGL vendor file, ``__EGL_VENDOR_LIBRARY_FILENAMES`` pointing at it only);
2. runs the whole test suite on the device (``GLFX_REQUIRE_GL=1``, a JUnit XML of the results);
3. runs the tour and the quick bench on the device and on llvmpipe, each in its own process;
4. compares every tour figure and every bench rung image with llvmpipe's (SSIM with the
   CONVENTIONS settings on the 8-bit sRGB files; the figures that are plots compare as pictures)
   and the bench errors against each ladder's reference on both devices;
5. writes ``report.md`` and ``report.json``: renderer strings, timings (suite, tour, each figure,
   each rung), per-figure SSIM worst first, and what fell below ``--min-ssim``.

``--zink`` runs the device side on Mesa's second front end, zink over the lavapipe Vulkan driver
(``apt-get install mesa-vulkan-drivers``; zink takes a CPU Vulkan device only with
``LIBGL_ALWAYS_SOFTWARE=1``): a machine without a GPU proves the script with it. ``--reference DIR``
reuses the llvmpipe side of an earlier run. Exit code: 0 when the suite passed and every image is
at or above ``--min-ssim``, 1 otherwise.
"""
from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
MESA_EGL_VENDOR = "/usr/share/glvnd/egl_vendor.d/50_mesa.json"
ZINK_ENV = {"GALLIUM_DRIVER": "zink", "LIBGL_ALWAYS_SOFTWARE": "1"}


# ----------------------------------------------------------------------------- environments

def reference_env(base: dict) -> dict:
    """``base`` with Mesa llvmpipe forced (and no zink)."""
    env = {k: v for k, v in base.items() if k not in ("GALLIUM_DRIVER", "MESA_LOADER_DRIVER_OVERRIDE",
                                                       "__EGL_VENDOR_LIBRARY_FILENAMES")}
    env.update({"LIBGL_ALWAYS_SOFTWARE": "1", "GALLIUM_DRIVER": "llvmpipe"})
    if os.path.isfile(MESA_EGL_VENDOR):
        env["__EGL_VENDOR_LIBRARY_FILENAMES"] = MESA_EGL_VENDOR
    return env


def device_env(base: dict, extra: dict, zink: bool) -> dict:
    env = dict(base)
    if zink:
        env.update(ZINK_ENV)
        if not env.get("XDG_RUNTIME_DIR"):     # the Vulkan loader's WSI layers want one
            d = Path(tempfile.gettempdir()) / f"glfx-xdg-{os.getuid()}"
            d.mkdir(mode=0o700, exist_ok=True)
            env["XDG_RUNTIME_DIR"] = str(d)
    env.update(extra)
    return env


def run_py(code: str, env: dict, timeout: float, cwd=ROOT):
    """Run ``code`` in a fresh interpreter; returns (seconds, last JSON line printed, stderr tail)."""
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", code], env=env, cwd=cwd, capture_output=True, text=True,
                       timeout=timeout)
    secs = time.perf_counter() - t0
    out = None
    for line in reversed(r.stdout.splitlines()):
        if line.startswith("{") or line.startswith("["):
            out = json.loads(line)
            break
    if r.returncode != 0 or out is None:
        raise RuntimeError(f"child failed (exit {r.returncode}): {r.stderr.strip()[-1500:]}")
    return secs, out, r.stderr[-2000:]


PROBE = "import json; from glfx import context; i = context.info(); print(json.dumps(i))"
TOUR = ("import json; from glfx import tour; rows = tour.run({out!r}, "
        "progress=False); print(json.dumps(rows))")
BENCH = ("import json; from glfx import bench; rows = bench.run(None, width={size}, height={size}, frames=3, "
         "quick=True, out_dir={out!r}, progress=False); print(json.dumps(rows, default=str))")


def probe(env, timeout):
    _, info, _ = run_py(PROBE, env, timeout)
    return info


def run_side(name, env, out: Path, size, timeout, log):
    """Tour and quick bench on one device into ``out/tour`` and ``out/bench``."""
    log(f"[{name}] tour ...")
    tour_s, tour_rows, _ = run_py(TOUR.format(out=str(out / "tour")), env, timeout)
    log(f"[{name}] tour: {len(tour_rows)} figures in {tour_s:.1f} s; bench ...")
    bench_s, bench_rows, _ = run_py(BENCH.format(size=size, out=str(out / "bench")), env, timeout)
    log(f"[{name}] bench: {len(bench_rows)} rungs in {bench_s:.1f} s")
    side = {"tour_s": tour_s, "tour": tour_rows, "bench_s": bench_s, "bench": bench_rows}
    (out / "side.json").write_text(json.dumps(side, indent=1, default=str))
    return side


# ----------------------------------------------------------------------------- the suite

def run_suite(env, out: Path, pytest_args, timeout, log):
    xml = out / "junit.xml"
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", f"--junitxml={xml}", *pytest_args]
    log(f"[device] test suite: {' '.join(shlex.quote(c) for c in cmd[3:])}")
    t0 = time.perf_counter()
    try:
        r = subprocess.run(cmd, env={**env, "GLFX_REQUIRE_GL": "1"}, cwd=ROOT, capture_output=True, text=True,
                           timeout=timeout)
        code, tail = r.returncode, (r.stdout + r.stderr)[-4000:]
    except subprocess.TimeoutExpired as e:
        code, tail = -9, f"timed out after {timeout} s\n" + str(e.stdout or "")[-3000:]
    secs = time.perf_counter() - t0
    (out / "pytest.log").write_text(tail)
    res = {"exit": code, "seconds": secs, "summary": _summary_line(tail), "failed": []}
    if xml.is_file():
        root = ET.parse(xml).getroot()
        for tc in root.iter("testcase"):
            bad = tc.find("failure") if tc.find("failure") is not None else tc.find("error")
            if bad is not None:
                res["failed"].append({"test": f"{tc.get('classname')}::{tc.get('name')}",
                                      "message": (bad.get("message") or "")[:300]})
        suites = [root] if root.tag == "testsuite" else list(root.iter("testsuite"))
        res["counts"] = {k: sum(int(s.get(k, 0)) for s in suites) for k in ("tests", "failures", "errors", "skipped")}
    log(f"[device] test suite: {res['summary']} in {secs:.0f} s")
    return res


def _summary_line(text):
    for line in reversed(text.splitlines()):
        if " passed" in line or " failed" in line or " error" in line:
            return line.strip("= ").strip()
    return text.strip().splitlines()[-1] if text.strip() else "no output"


# ----------------------------------------------------------------------------- comparison

def image_ssim(a_path: Path, b_path: Path):
    """SSIM of two 8-bit image files (sRGB, compared as displayed), with CONVENTIONS' settings."""
    import imageio.v3 as iio
    from skimage.metrics import structural_similarity

    from glfx.metrics import SSIM_SETTINGS
    a = iio.imread(a_path)[..., :3].astype(np.float64) / 255.0
    b = iio.imread(b_path)[..., :3].astype(np.float64) / 255.0
    if a.shape != b.shape:
        return None, f"shapes differ {a.shape} vs {b.shape}"
    extra = {}
    if min(a.shape[:2]) < 11:
        extra["win_size"] = max(3, min(a.shape[:2]) - (1 - min(a.shape[:2]) % 2))
    s = float(structural_similarity(a, b, **SSIM_SETTINGS, **extra))
    return s, f"max abs {float(np.abs(a - b).max()):.3f}"


def compare(dev: Path, ref: Path, dev_side, ref_side):
    """Per image: SSIM of the device's file against llvmpipe's (tour figures and bench rungs)."""
    rows = []
    ref_tour = {(r["lesson"], r["key"]): r for r in ref_side["tour"]}
    for r in dev_side["tour"]:
        rr = ref_tour.get((r["lesson"], r["key"]))
        row = {"kind": "figure", "name": f"{r['lesson']}/{r['key']}", "ms": r["ms"],
               "ref_ms": rr["ms"] if rr else None, "error": r["error"] or (rr or {}).get("error")}
        if r["file"] and rr and rr["file"]:
            row["ssim"], row["detail"] = image_ssim(dev / "tour" / r["file"], ref / "tour" / rr["file"])
        rows.append(row)
    ref_bench = {(r["ladder"], r["rung"]): r for r in ref_side["bench"]}
    per_ladder: dict = {}
    for r in dev_side["bench"]:
        i = per_ladder.setdefault(r["ladder"], 0)
        per_ladder[r["ladder"]] = i + 1
        rr = ref_bench.get((r["ladder"], r["rung"]))
        row = {"kind": "bench", "name": f"{r['ladder']}/{r['rung']}", "ms": r["ms"],
               "ref_ms": rr["ms"] if rr else None, "rel_rmse": r["rel_rmse"],
               "ref_rel_rmse": rr["rel_rmse"] if rr else None, "error": None}
        a, b = dev / "bench" / "images" / r["ladder"] / f"{i:02d}.png", ref / "bench" / "images" / r["ladder"] / f"{i:02d}.png"
        if a.is_file() and b.is_file():
            row["ssim"], row["detail"] = image_ssim(a, b)
        rows.append(row)
    return rows


# ----------------------------------------------------------------------------- report

def report_md(result, min_ssim) -> str:
    d, r = result["device"], result["reference"]
    lines = ["# glfx GPU check", "",
             f"- device: **{d.get('renderer')}**, {d.get('version')} ({d.get('vendor')}; EGL {d.get('egl_vendor')})",
             f"- reference: {r.get('renderer')}, {r.get('version')}",
             f"- device environment: {' '.join(f'{k}={v}' for k, v in result['device_env'].items()) or '(as found)'}",
             f"- run {result['when']}, {result['seconds']:.0f} s in all", ""]
    s = result.get("suite")
    if s:
        lines += ["## Test suite on the device", "",
                  f"{s['summary']} (exit {s['exit']}) in {s['seconds']:.0f} s", ""]
        for f in s["failed"][:40]:
            lines.append(f"- FAILED `{f['test']}`: {f['message']}")
        if s["failed"]:
            lines.append("")
    t = result["timings"]
    lines += ["## Timings (s, each side in its own process)", "", "| step | device | llvmpipe | ratio |", "|---|---:|---:|---:|"]
    for k in ("tour_s", "bench_s"):
        dv, rv = t["device"].get(k), t["reference"].get(k)
        lines.append(f"| {k[:-2]} | {dv:.1f} | {rv:.1f} | {dv / rv:.2f} |" if dv and rv else f"| {k[:-2]} | {dv} | {rv} | |")
    rows = result["images"]
    scored = [x for x in rows if x.get("ssim") is not None]
    low = [x for x in scored if x["ssim"] < min_ssim]
    lines += ["", f"## Images against llvmpipe: {len(scored)} compared, {len(low)} below SSIM {min_ssim}", "",
              "| image | SSIM | detail | device ms | llvmpipe ms | rel. RMSE device / llvmpipe |",
              "|---|---:|---|---:|---:|---|"]
    for x in sorted(rows, key=lambda x: (x.get("ssim") is None, x.get("ssim") or 0.0)):
        rel = (f"{x['rel_rmse']:.3g} / {x['ref_rel_rmse']:.3g}" if x.get("rel_rmse") is not None
               and x.get("ref_rel_rmse") is not None else "")
        ssim = f"{x['ssim']:.4f}" if x.get("ssim") is not None else "-"
        det = x.get("detail") or (f"error: {x['error']}" if x.get("error") else "")
        ref_ms = f"{x['ref_ms']:.0f}" if x.get("ref_ms") is not None else "-"
        lines.append(f"| {x['kind']} {x['name']} | {ssim} | {det} | {x['ms']:.0f} | {ref_ms} | {rel} |")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- main

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="gpu-check", help="output folder (default gpu-check)")
    ap.add_argument("--zink", action="store_true", help="device side on zink over lavapipe (no GPU needed)")
    ap.add_argument("--env", action="append", default=[], metavar="KEY=VALUE", help="extra device environment")
    ap.add_argument("--pytest-args", default="", help="arguments for pytest (default: the whole suite)")
    ap.add_argument("--skip-tests", action="store_true", help="no test suite, only the tour and the bench")
    ap.add_argument("--reference", help="reuse the llvmpipe side of an earlier run (its DIR/reference)")
    ap.add_argument("--bench-size", type=int, default=96, help="bench image size (default 96)")
    ap.add_argument("--min-ssim", type=float, default=0.98, help="flag images below this SSIM (default 0.98)")
    ap.add_argument("--timeout", type=float, default=3600, help="seconds per step (default 3600)")
    a = ap.parse_args(argv)
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    t_all = time.perf_counter()

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    extra = dict(kv.split("=", 1) for kv in a.env)
    base = {k: v for k, v in os.environ.items() if k not in ("GLFX_REQUIRE_GL",)}
    denv, renv = device_env(base, extra, a.zink), reference_env(base)
    result = {"when": time.strftime("%Y-%m-%d %H:%M:%S"),
              "device_env": {k: denv[k] for k in sorted(set(ZINK_ENV) | set(extra) | {"XDG_RUNTIME_DIR"})
                             if k in denv and denv.get(k) != base.get(k)}}
    result["device"] = probe(denv, a.timeout)
    log(f"[device] {result['device']['renderer']} ({result['device']['version']})")
    ref_dir = Path(a.reference).resolve() if a.reference else out / "reference"
    if a.reference:
        ref_side = json.loads((ref_dir / "side.json").read_text())
        result["reference"] = json.loads((ref_dir / "probe.json").read_text())
    else:
        ref_dir.mkdir(parents=True, exist_ok=True)
        result["reference"] = probe(renv, a.timeout)
        (ref_dir / "probe.json").write_text(json.dumps(result["reference"]))
    log(f"[reference] {result['reference']['renderer']}")
    if "llvmpipe" not in str(result["reference"]["renderer"]) or "zink" in str(result["reference"]["renderer"]):
        log("warning: the reference is not plain llvmpipe; Mesa may not be installed beside the GPU driver")
    if not a.skip_tests:
        result["suite"] = run_suite(denv, out, shlex.split(a.pytest_args), a.timeout, log)
    dev_dir = out / "device"
    dev_dir.mkdir(exist_ok=True)
    dev_side = run_side("device", denv, dev_dir, a.bench_size, a.timeout, log)
    if not a.reference:
        ref_side = run_side("llvmpipe", renv, ref_dir, a.bench_size, a.timeout, log)
    result["timings"] = {"device": {k: dev_side[k] for k in ("tour_s", "bench_s")},
                         "reference": {k: ref_side[k] for k in ("tour_s", "bench_s")}}
    result["images"] = compare(dev_dir, ref_dir, dev_side, ref_side)
    result["seconds"] = time.perf_counter() - t_all
    (out / "report.json").write_text(json.dumps(result, indent=1, default=str))
    md = report_md(result, a.min_ssim)
    (out / "report.md").write_text(md)
    print(md)
    low = [x for x in result["images"] if x.get("ssim") is not None and x["ssim"] < a.min_ssim]
    failed = result.get("suite", {}).get("exit", 0) != 0
    missing = [x for x in result["images"] if x.get("error")]
    return 1 if (failed or low or missing) else 0


if __name__ == "__main__":
    sys.exit(main())
