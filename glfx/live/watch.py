"""Run something again whenever a file is saved: ``glfx check --watch`` (the public tests in a
terminal) and the desktop viewer's hot reload use it.

Polling the files' modification times (every 0.25 s) needs no extra package and works on any
file system, including the network mounts students' home folders often live on.
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path


def mtimes(paths) -> tuple:
    out = []
    for p in paths:
        try:
            out.append(os.stat(p).st_mtime_ns)
        except OSError:
            out.append(-1)
    return tuple(out)


def watch(run, paths, *, interval=0.25, max_runs=None, out=sys.stdout, clear=None) -> int:
    """Call ``run()`` now and after every save of one of ``paths``, until Ctrl-C.

    Parameters
    ----------
    run : callable
        Returns an exit code; its output goes to the terminal.
    paths : list of path
    interval : float, default 0.25
        Seconds between polls.
    max_runs : int, optional
        Stop after this many runs (tests).
    clear : bool, optional
        Clear the terminal before each run (default: when ``out`` is a terminal).

    Returns
    -------
    int
        The exit code of the last run.
    """
    paths = [Path(p) for p in paths]
    clear = out.isatty() if clear is None and hasattr(out, "isatty") else bool(clear)
    runs, rc = 0, 0
    seen = mtimes(paths)
    try:
        while True:
            if clear:
                out.write("\x1b[2J\x1b[H")
            t0 = time.perf_counter()
            try:
                rc = int(run() or 0)
            except Exception as e:  # noqa: BLE001 - a watch loop reports and goes on
                print(f"error: {type(e).__name__}: {e}", file=out)
                rc = 1
            runs += 1
            names = ", ".join(str(p) for p in paths)
            print(f"[{time.strftime('%H:%M:%S')}] run {runs} took {time.perf_counter() - t0:.1f} s; "
                  f"watching {names} for changes (Ctrl-C to stop)", file=out, flush=True)
            if max_runs is not None and runs >= max_runs:
                return rc
            while True:
                time.sleep(interval)
                now = mtimes(paths)
                if now != seen:
                    seen = now
                    time.sleep(0.05)          # let the editor finish writing
                    seen = mtimes(paths)
                    break
    except KeyboardInterrupt:
        print("stopped watching", file=out)
        return rc
