"""Grade a folder of submissions with N worker processes.

Each worker is a process of its own with its own fork server; it grades one submission at a
time, and each of that submission's tests runs in a child with its own EGL context, so at most
N GL contexts exist at once. Expected results are prepared once, before the workers start.
Every submission gets a results.json of its own and a line in ``summary.json`` with its score
and latency (wall-clock seconds from the start of its grading to its results).
"""
from __future__ import annotations

import json
import multiprocessing as mp
import time
from pathlib import Path

from . import gradescope
from .grader import Grader


def submissions(root) -> list:
    """The submission folders directly inside ``root``, sorted by name."""
    root = Path(root)
    if not root.is_dir():
        raise ValueError(f"--batch {root}: not a folder of submissions")
    subs = sorted(p for p in root.iterdir() if p.is_dir() and not p.name.startswith("."))
    if not subs:
        raise ValueError(f"--batch {root}: no submission folders inside")
    return subs


def _grade_one(grader, sub: Path, results_dir: Path) -> dict:
    t0 = time.perf_counter()
    died = 0
    try:
        report = grader.grade(sub)
        data = gradescope.results(report)
        peak, died = (report.parent_peak_mb, report.child_peak_mb), report.children_died
    except Exception as e:  # noqa: BLE001 - one broken grading must not stop the batch
        data, peak = gradescope.failure(f"{type(e).__name__}: {e}", grader.assignment.name), (0.0, 0.0)
    gradescope.write(results_dir / f"{sub.name}.json", data)
    return {"submission": sub.name, "score": gradescope.total_score(data),
            "max_score": sum(t["max_score"] for t in data["tests"]), "latency_s": round(time.perf_counter() - t0, 3),
            "worker_peak_mb": round(peak[0], 1), "child_peak_mb": round(peak[1], 1), "children_died": died}


def _worker(assignment, sources, timeout_s, todo, done, results_dir, memory_mb):
    from .sandbox import Sandbox
    grader = Grader(assignment, sources, timeout_s=timeout_s, sandbox=Sandbox(memory_mb=memory_mb))
    grader.sandbox.warm()                     # latency is then the submission's own
    while True:
        item = todo.get()
        if item is None:
            return
        done.put(_grade_one(grader, Path(item), Path(results_dir)))


def _collect(done, workers, n, progress):
    import queue
    rows = []
    while len(rows) < n:
        try:
            rows.append(done.get(timeout=2.0))
        except queue.Empty:
            if not any(w.is_alive() for w in workers):
                break
            continue
        if progress:
            progress(rows[-1])
    return rows


def grade_batch(assignment, root, jobs: int, results_dir, sources, *, timeout_s=None, progress=None,
                memory_mb=None) -> dict:
    """Grade every submission folder in ``root`` with ``jobs`` workers.

    Parameters
    ----------
    assignment : str
        Assignment name.
    root : path
        Folder whose subfolders are the submissions.
    jobs : int
        Worker processes, >= 1 (more than the submissions is pointless).
    results_dir : path
        Receives ``<submission>.json`` (Gradescope results) and ``summary.json``.
    sources : Sources
        Tests and expected results (:func:`glfx.grading.grader.sources`).
    timeout_s : float, optional
        Per-test time limit in seconds, overriding the test files.
    progress : callable, optional
        Called with each submission's row as it finishes.
    memory_mb : int, optional
        Memory for all the workers together (default: ``[grading] memory_mb`` per worker, as if
        each graded on its own machine); each worker's sandbox gets an equal share.

    Returns
    -------
    dict
        ``{"submissions": [...per-submission rows...], "wall_s": ..., "jobs": ...}``, also written
        to ``results_dir/summary.json``.
    """
    if jobs < 1:
        raise ValueError(f"--jobs must be >= 1; got {jobs}")
    subs = submissions(root)
    results_dir = Path(results_dir)
    results_dir.mkdir(parents=True, exist_ok=True)
    Grader(assignment, sources)                    # prepares every expected result once
    from . import spec
    n = min(jobs, len(subs))
    memory_mb = memory_mb or spec.load_settings(sources.public).memory_mb * n   # each worker: one machine's worth
    ctx = mp.get_context("spawn")
    todo, done = ctx.Queue(), ctx.Queue()
    t0 = time.perf_counter()
    workers = [ctx.Process(target=_worker, args=(assignment, sources, timeout_s, todo, done, str(results_dir),
                                                 memory_mb // n)) for _ in range(n)]
    for w in workers:
        w.start()
    for s in subs:
        todo.put(str(s))
    for _ in workers:
        todo.put(None)
    rows = _collect(done, workers, len(subs), progress)
    for w in workers:
        w.join()
    for s in {s.name for s in subs} - {r["submission"] for r in rows}:   # a worker died under it
        data = gradescope.failure("the grading worker died", assignment)
        gradescope.write(results_dir / f"{s}.json", data)
        rows.append({"submission": s, "score": 0.0, "max_score": 0.0, "latency_s": None,
                     "worker_peak_mb": None, "child_peak_mb": None, "children_died": None, "worker_died": True})
    rows.sort(key=lambda r: r["submission"])
    summary = {"assignment": assignment, "jobs": jobs, "wall_s": round(time.perf_counter() - t0, 3),
               "children_died": sum(r.get("children_died") or 0 for r in rows),
               "workers_died": sum(1 for r in rows if r.get("worker_died")), "submissions": rows}
    (results_dir / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary
