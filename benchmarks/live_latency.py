"""Latency and frame rate of glfx.live in a real browser (JupyterLab + headless Chromium).

For a 512x512 glass sphere at the single-interface rung and at the traced rung:

* knob latency: a key press on the ior slider (focused) to the first new frame drawn on the
  page's canvas (``performance.now()`` in the page at the keydown and at the draw), N presses;
* frame rate while dragging the ior slider (there and back over most of the room its thumb has,
  never pinned at an end) and while orbiting the view (pointer moves every
  16 ms for 3 s, dispatched in the page as a real mouse sends them; ``--playwright-mouse``
  drives playwright's mouse instead, whose moves each wait for the browser's round trip, so
  input arrives at only 15-30 moves a second): frames drawn per second, and their sizes;
  also the moves the page received.

    python benchmarks/live_latency.py [--presses 15] [--out benchmarks/live.md]

Needs the lab and browser-test extras and Debian's chromium. Other jobs on the machine slow the
kernel: the load average before and after is printed with the figures.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))
import browser_harness as bh  # noqa: E402

CELLS = [
    "import glfx\nsingle = glfx.live(glfx.scenes.glass_sphere(), controls=['ior'])\nsingle",
    "traced = glfx.live(glfx.scenes.glass_sphere(), refraction='traced', trace_depth=4, controls=['ior'])\ntraced",
]


def _pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))] if xs else float("nan")


def settle(b, vid, timeout=180):
    t0 = time.time()
    while time.time() - t0 < timeout:
        i = b.info(vid)
        if i["quality"] == "full":
            time.sleep(0.4)
            if b.info(vid)["seq"] == i["seq"]:
                return i
        time.sleep(0.1)
    raise RuntimeError("view did not settle")


def knob_latency(b, vid, presses):
    p = b.page
    p.evaluate("() => { window.__glfx_keys = []; document.addEventListener('keydown', "
               "() => window.__glfx_keys.push(performance.now()), true); }")
    out = []
    for i in range(presses):
        settle(b, vid)
        handle = b.control(vid, "ior")     # found again: the view may have been re-created
        handle.scroll_into_view_if_needed()
        handle.focus()
        n = len(b.frames(vid))
        p.keyboard.press("ArrowRight" if i % 2 == 0 else "ArrowLeft")
        t_key = p.evaluate("() => window.__glfx_keys[window.__glfx_keys.length - 1]")
        t0 = time.time()
        while time.time() - t0 < 30:
            new = [f for f in b.frames(vid)[n:] if f["t"] >= t_key]
            if new:
                out.append((new[0]["t"] - t_key, new[0]["w"]))
                break
            time.sleep(0.005)
    return out


IN_PAGE = True      # --playwright-mouse: playwright's own mouse moves (each waits for a round trip)


def knob_room(b, handle):
    """How far the knob's thumb can move (px, signed: towards the longer side of its track),
    so that a drag there and back never pins it at an end, where moving changes nothing."""
    return handle.evaluate("""t => { const r = t.parentElement.querySelector('.glfx-knob-rail')
        || t.parentElement; const a = r.getBoundingClientRect(), b = t.getBoundingClientRect();
        const x = b.left + b.width / 2, left = x - a.left, right = a.right - x;
        return right >= left ? right : -left; }""")


def drag_rate(b, vid, find, dx, dy, seconds=3.0, start=None, back=False):
    settle(b, vid)
    element = find()         # after settling: the view may have been re-created meanwhile
    if callable(dx):
        dx = dx(element)
    n = len(b.frames(vid))
    b.page.evaluate("() => { if (window.__glfx_mv === undefined) window.addEventListener('pointermove', "
                    "() => window.__glfx_mv++, true); window.__glfx_mv = 0; }")
    if IN_PAGE:
        t0, t1 = b.drag_in_page(element, dx, dy, duration_ms=seconds * 1000, interval_ms=16, start=start,
                                back=back)
    elif back:
        n = int(seconds * 1000 / 32)
        b.drag(element, dx, dy, steps=n, interval_ms=16, start=start)   # two drags: a pause between
        t0, t1 = b.drag(element, -dx, -dy, steps=n, interval_ms=16, start=start)
    else:
        t0, t1 = b.drag(element, dx, dy, steps=int(seconds * 1000 / 16), interval_ms=16, start=start)
    frames = [f for f in b.frames(vid)[n:] if t0 <= f["t"] <= t1]
    gaps = [b_["t"] - a_["t"] for a_, b_ in zip(frames, frames[1:])]
    moves = b.page.evaluate("() => window.__glfx_mv")
    return {"fps": 1e3 * len(frames) / (t1 - t0), "frames": len(frames), "ms": t1 - t0,
            "moves_per_s": 1e3 * moves / (t1 - t0),
            "sizes": sorted({f["w"] for f in frames}), "max_gap_ms": max(gaps) if gaps else None}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--presses", type=int, default=15)
    ap.add_argument("--out", default=str(HERE / "live.md"))
    ap.add_argument("--playwright-mouse", action="store_true",
                    help="drag with playwright's mouse (every move waits for the browser: 15-30 moves a second "
                         "here) instead of pointer events the page sends every 16 ms, as a real mouse does")
    ap.add_argument("--budget-ms", type=float, default=None,
                    help="the views' budget_ms (default: glfx.live's)")
    a = ap.parse_args(argv)
    global IN_PAGE
    IN_PAGE = not a.playwright_mouse
    miss = bh.missing()
    if miss:
        print("missing: " + ", ".join(miss), file=sys.stderr)
        return 2
    import nbformat
    load0 = os.getloadavg()
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        nb = nbformat.v4.new_notebook()
        budget = "" if a.budget_ms is None else f", budget_ms={a.budget_ms!r}"
        nb.cells = [nbformat.v4.new_code_cell(c.replace("controls=['ior']", "controls=['ior']" + budget))
                    for c in CELLS]
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        nbformat.write(nb, Path(tmp) / "live_bench.ipynb")
        with bh.Lab(tmp) as lab, bh.Browser() as b:
            b.open_notebook(lab, "live_bench.ipynb")
            b.run_all(timeout=600)
            vids = b.wait_views(2, timeout=300)
            for name, vid in zip(("single interface", "traced (depth 4)"), vids):
                settle(b, vid)
                lat = knob_latency(b, vid, a.presses if name.startswith("single") else max(5, a.presses // 3))
                # there and back over 0.8 of the room the thumb has: never pinned at the end
                knob = drag_rate(b, vid, lambda: b.control(vid, "ior"), lambda h: 0.8 * knob_room(b, h), 0, back=True)
                orbit = drag_rate(b, vid, lambda: b.canvas(vid), 300, 60, start=(0.2, 0.4))
                kernel = b.info(vid)["state"].get("ms")
                rows[name] = {"latency_ms": [round(x, 1) for x, _ in lat], "latency_sizes": sorted({w for _, w in lat}),
                              "knob_drag": knob, "orbit_drag": orbit, "settled_render_ms": kernel}
                print(name, json.dumps(rows[name]), flush=True)
            b.page.screenshot(path=str(Path(tmp) / "bench.png"))
    load1 = os.getloadavg()
    lines = ["# glfx.live in the browser: knob latency and frame rate",
             "",
             f"`python benchmarks/live_latency.py` on {os.cpu_count()} CPU cores, llvmpipe, 512x512, JupyterLab + "
             f"headless Chromium; load average {load0[0]:.1f} before, {load1[0]:.1f} after (other jobs share the "
             "CPU). Drags: " + ("pointer events sent by the page every 16 ms" if IN_PAGE else "playwright's mouse")
             + " (moves/s: what the page received).", "",
             "| rung | knob to first frame, median (p90) | while dragging the slider | while orbiting | "
             "settled frame (kernel) |", "|---|---:|---:|---:|---:|"]
    for name, r in rows.items():
        lat = r["latency_ms"]
        k, o = r["knob_drag"], r["orbit_drag"]
        lines.append(f"| {name} | {statistics.median(lat):.0f} ms ({_pct(lat, 0.9):.0f} ms) at "
                     f"{'/'.join(map(str, r['latency_sizes']))} px | {k['fps']:.1f} fps at "
                     f"{'/'.join(map(str, k['sizes']))} px ({k['moves_per_s']:.0f} moves/s) | {o['fps']:.1f} fps at "
                     f"{'/'.join(map(str, o['sizes']))} px ({o['moves_per_s']:.0f} moves/s) "
                     f"| {r['settled_render_ms']} ms |")
    text = "\n".join(lines) + "\n"
    Path(a.out).write_text(text)
    (Path(a.out).with_suffix(".json")).write_text(json.dumps({"load": [load0, load1], "rows": rows}, indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
