"""Benchmark the autograder: latency per submission on one core, and peak memory.

    python benchmarks/grading.py [--assignments fresnel refract ...] [--repeat 3] [--jobs 2]

For each assignment it grades, on CPU core 0 only (the grading process, its fork server and
every test child are pinned there), the reference solution, the scaffold and a broken file,
with all public and hidden tests, ``--repeat`` times each, after the expected results are
prepared. It reports the median latency per submission and the peak resident memory of the
grading process, of its fork server and of the largest test child, and their sum (an upper
bound of the grading tree's peak: pages they share are counted in each). Gradescope's default
limit is 768 MB. With ``--jobs N`` it also grades a folder of copies with ``glfx grade --batch``.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

from glfx import shaderlib
from glfx.grading import batch, registry
from glfx.grading.grader import Grader, sources
from glfx.grading.sandbox import Sandbox

BROKEN = "float this_does_not_compile( {\n"


def vm_hwm_mb(pid="self") -> float:
    """Peak resident set of a process, MiB (Linux /proc VmHWM)."""
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return 0.0


def forkserver_pid():
    from multiprocessing import forkserver
    return getattr(forkserver._forkserver, "_forkserver_pid", None)


def submissions(a, root: Path) -> dict:
    """The reference solution, the scaffold and a file that does not compile."""
    out = {}
    for kind, text in (("reference", (shaderlib.SHADER_ROOT / a.chunk).read_text()),
                       ("scaffold", a.scaffold.read_text()), ("broken", BROKEN)):
        d = root / a.name / kind
        d.mkdir(parents=True)
        (d / a.student_file).write_text(text)
        out[kind] = d
    return out


def bench_assignment(name, root, sandbox, repeat) -> dict:
    a = registry.get(name)
    g = Grader(a, sources(a), sandbox=sandbox)            # prepares the expected results (not timed)
    row = {"assignment": name, "tests": len(g.cases)}
    for kind, d in submissions(a, root).items():
        times, score = [], None
        for _ in range(repeat):
            t0 = time.perf_counter()
            rep = g.grade(d)
            times.append(time.perf_counter() - t0)
            score = f"{rep.score:g}/{rep.max_score:g}"
        row[kind] = {"median_s": round(statistics.median(times), 3), "score": score}
    return row


def bench_batch(name, root, jobs, copies) -> dict:
    a = registry.get(name)
    subs = root / "batch"
    for i in range(copies):
        d = subs / f"student{i:02d}"
        d.mkdir(parents=True)
        shutil.copy(shaderlib.SHADER_ROOT / a.chunk, d / a.student_file)
    summary = batch.grade_batch(name, subs, jobs, root / "batch-results", sources(a))
    lat = [r["latency_s"] for r in summary["submissions"]]
    return {"assignment": name, "jobs": jobs, "submissions": copies, "wall_s": summary["wall_s"],
            "median_latency_s": statistics.median(lat), "max_latency_s": max(lat),
            "worker_peak_mb": max(r["worker_peak_mb"] for r in summary["submissions"]),
            "child_peak_mb": max(r["child_peak_mb"] for r in summary["submissions"])}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--assignments", nargs="*", default=list(registry.ASSIGNMENTS))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=0, help="also run --batch with N workers (0: skip)")
    ap.add_argument("--copies", type=int, default=6, help="submissions in the batch run")
    ap.add_argument("--out", help="write the numbers as JSON here")
    args = ap.parse_args(argv)
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})   # one core, inherited by children
    sandbox = Sandbox()
    rows = []
    with tempfile.TemporaryDirectory(prefix="glfx-bench-grading-") as tmp:
        for name in args.assignments:
            rows.append(bench_assignment(name, Path(tmp), sandbox, args.repeat))
            r = rows[-1]
            print(f"{name:<13} {r['tests']:>2} tests  reference {r['reference']['median_s']:5.2f} s "
                  f"({r['reference']['score']})  scaffold {r['scaffold']['median_s']:5.2f} s  "
                  f"broken {r['broken']['median_s']:5.2f} s", flush=True)
        memory = {"parent_peak_mb": round(vm_hwm_mb(), 1), "forkserver_peak_mb": round(vm_hwm_mb(forkserver_pid()), 1),
                  "child_peak_mb": round(sandbox.children_peak_mb, 1)}
        memory["sum_mb"] = round(sum(memory.values()), 1)
        print(f"peak RSS: grading process {memory['parent_peak_mb']} MB, "
              f"fork server {memory['forkserver_peak_mb']} MB, largest test child {memory['child_peak_mb']} MB; "
              f"sum {memory['sum_mb']} MB (limit 768 MB)")
        os.sched_setaffinity(0, set(range(os.cpu_count() or 1)))
        batch_row = bench_batch(args.assignments[0], Path(tmp), args.jobs, args.copies) if args.jobs else None
        if batch_row:
            print(f"batch {batch_row['assignment']}: {batch_row['submissions']} submissions, {batch_row['jobs']} jobs, "
                  f"{batch_row['wall_s']:.1f} s; latency median {batch_row['median_latency_s']:.2f} s, "
                  f"max {batch_row['max_latency_s']:.2f} s")
    if args.out:
        Path(args.out).write_text(json.dumps({"assignments": rows, "memory": memory, "batch": batch_row}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
