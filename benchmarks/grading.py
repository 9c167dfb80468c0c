"""Benchmark the autograder: for every assignment the reference's score, the scaffold's score and
the latency per submission on one core; the memory of the grading tree; setup.sh's install time.

    python benchmarks/grading.py [--assignments fresnel refract ...] [--repeat 3] [--jobs 2] [--setup]
                                 [--out results.json] [--markdown benchmarks/grading.md]

For each assignment it grades, on CPU core 0 only (the grading process, its fork server and
every test child are pinned there), glfx's own answer as a student would submit it, the
untouched scaffold and a file that does not compile, with all public and hidden tests,
``--repeat`` times each, after the expected results are prepared. It reports the scores, the
median latency per submission, and the memory the sandbox budgets (the grading process's
peak, the fork server, a test child's baseline and the allowance each child gets out of the
platform's 768 MB). ``--jobs N`` also grades a folder of copies with ``glfx grade --batch``;
``--setup`` times setup.sh's Python step (a fresh virtual environment and the pinned
requirements, apt skipped) from a freshly built autograder zip.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

from glfx.grading import batch, compose, gradescope, registry
from glfx.grading.grader import Grader, sources
from glfx.grading.sandbox import Sandbox

def submissions(a, root: Path) -> dict:
    """glfx's answer, the scaffold and the scaffold with a syntax error (it reaches the compiler)."""
    out = {}
    broken = a.scaffold.read_text().replace("// TODO: your code here", "float x = ;", 1)
    for kind, text in (("reference", compose.reference_submission(a)), ("scaffold", a.scaffold.read_text()),
                       ("broken", broken)):
        d = root / a.name / kind
        d.mkdir(parents=True)
        (d / a.student_file).write_text(text)
        out[kind] = d
    return out


def bench_assignment(name, root, sandbox, repeat) -> dict:
    a = registry.get(name)
    g = Grader(a, sources(a), sandbox=sandbox)            # prepares the expected results (not timed)
    row = {"assignment": name, "tests": len(g.cases), "points": sum(c.points for c in g.cases)}
    for kind, d in submissions(a, root).items():
        times, score, died = [], None, 0
        for _ in range(repeat):
            t0 = time.perf_counter()
            rep = g.grade(d)
            times.append(time.perf_counter() - t0)
            score, died = rep.score, rep.children_died
        row[kind] = {"median_s": round(statistics.median(times), 3), "score": score, "children_died": died}
    return row


def bench_batch(name, root, jobs, copies) -> dict:
    a = registry.get(name)
    subs = root / "batch"
    for i in range(copies):
        d = subs / f"student{i:02d}"
        d.mkdir(parents=True)
        (d / a.student_file).write_text(compose.reference_submission(a))
    summary = batch.grade_batch(name, subs, jobs, root / "batch-results", sources(a))
    lat = [r["latency_s"] for r in summary["submissions"]]
    return {"assignment": name, "jobs": jobs, "submissions": copies, "wall_s": summary["wall_s"],
            "median_latency_s": statistics.median(lat), "max_latency_s": max(lat),
            "children_died": summary["children_died"]}


def bench_setup(name, root) -> dict:
    """Seconds setup.sh's Python step takes: a fresh venv and the pinned requirements (apt skipped)."""
    z = gradescope.package(name, root / "dist", Sandbox())
    src = root / "source"
    with zipfile.ZipFile(z) as f:
        f.extractall(src)
    venv = root / "venv"
    env = {**os.environ, "GLFX_SKIP_APT": "1", "AUTOGRADER_SOURCE": str(src), "GLFX_VENV": str(venv)}
    t0 = time.perf_counter()
    proc = subprocess.run(["bash", str(src / "setup.sh")], env=env, capture_output=True, text=True, timeout=1800)
    wall = time.perf_counter() - t0
    lock = [ln for ln in (src / "requirements.txt").read_text().splitlines() if ln and not ln.startswith("#")]
    size = sum(p.stat().st_size for p in venv.rglob("*") if p.is_file()) / 2 ** 20 if venv.exists() else 0.0
    return {"ok": proc.returncode == 0, "seconds": round(wall, 1), "packages": len(lock), "venv_mb": round(size, 1),
            "error": proc.stderr[-500:] if proc.returncode else ""}


def markdown(rows, memory, setup) -> str:
    lines = ["| assignment | tests | reference | scaffold | latency, reference | scaffold | does not compile |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['assignment']} | {r['tests']} | {r['reference']['score']:g} / {r['points']:g} | "
                     f"{r['scaffold']['score']:g} / {r['points']:g} | {r['reference']['median_s']:.2f} s | "
                     f"{r['scaffold']['median_s']:.2f} s | {r['broken']['median_s']:.2f} s |")
    lines.append("")
    lines.append(f"Memory (budget {memory['budget_mb']:g} MB): grading process {memory['parent_mb']:.0f} MB, fork server "
                 f"{memory['server_mb']:.0f} MB, a test child's baseline {memory['child_base_mb']:.0f} MB, margin "
                 f"{memory['margin_mb']:.0f} MB: each test child may allocate {memory['allowance_mb']:.0f} MB more; "
                 f"largest test child seen {memory['child_peak_mb']:.0f} MB.")
    if setup:
        lines.append(f"setup.sh, Python step (fresh venv, {setup['packages']} pinned packages, apt skipped): "
                     f"{setup['seconds']:.1f} s, {setup['venv_mb']:.0f} MB installed.")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--assignments", nargs="*", default=list(registry.ASSIGNMENTS))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=0, help="also run --batch with N workers (0: skip)")
    ap.add_argument("--copies", type=int, default=6, help="submissions in the batch run")
    ap.add_argument("--setup", action="store_true", help="also time setup.sh's Python step")
    ap.add_argument("--out", help="write the numbers as JSON here")
    ap.add_argument("--markdown", help="write the table as Markdown here")
    args = ap.parse_args(argv)
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})   # one core, inherited by children
    sandbox = Sandbox()
    rows = []
    with tempfile.TemporaryDirectory(prefix="glfx-bench-grading-") as tmp:
        for name in args.assignments:
            rows.append(bench_assignment(name, Path(tmp), sandbox, args.repeat))
            r = rows[-1]
            print(f"{name:<13} {r['tests']:>2} tests  reference {r['reference']['score']:g}/{r['points']:g} in "
                  f"{r['reference']['median_s']:5.2f} s  scaffold {r['scaffold']['score']:g}/{r['points']:g} in "
                  f"{r['scaffold']['median_s']:5.2f} s  broken {r['broken']['median_s']:5.2f} s", flush=True)
        memory = {**sandbox.measure(), "allowance_mb": sandbox.child_allowance_mb(),
                  "child_peak_mb": sandbox.children_peak_mb}
        print(f"memory: {json.dumps({k: round(v, 1) for k, v in memory.items()})}")
        os.sched_setaffinity(0, set(range(os.cpu_count() or 1)))
        batch_row = bench_batch(args.assignments[0], Path(tmp), args.jobs, args.copies) if args.jobs else None
        if batch_row:
            print(f"batch {batch_row['assignment']}: {batch_row['submissions']} submissions, {batch_row['jobs']} jobs, "
                  f"{batch_row['wall_s']:.1f} s; latency median {batch_row['median_latency_s']:.2f} s, "
                  f"max {batch_row['max_latency_s']:.2f} s")
        setup = bench_setup(args.assignments[0], Path(tmp)) if args.setup else None
        if setup:
            print(f"setup.sh Python step: {setup}")
    if args.out:
        Path(args.out).write_text(json.dumps({"assignments": rows, "memory": memory, "batch": batch_row,
                                              "setup": setup}, indent=1))
    if args.markdown:
        Path(args.markdown).write_text(markdown(rows, memory, setup))
    return 0


if __name__ == "__main__":
    sys.exit(main())
