"""Run one test in a child process with a wall-clock limit; kill it when the limit passes.

Children come from a multiprocessing fork server that has imported glfx once (no GL context
is ever made there), so a child starts in milliseconds, makes its own EGL context, runs one
job (:func:`glfx.grading.runner.child_main`) and exits. Whatever the child does (an endless
shader loop, a driver crash, running out of memory) the parent gets an :class:`Outcome`.

Memory: the grading process, its fork server and the one child running at a time share the
platform's memory (``[grading] memory_mb``, 768 MB on Gradescope). Before the first job the
sandbox measures what the three hold (resident sets, counted in full even where pages are
shared, so the sum is an upper bound) and what a child needs to make its GL context; every
child may then allocate only what is left, less a margin (:meth:`Sandbox.child_allowance_mb`),
enforced in the child by ``RLIMIT_DATA``. A macro bomb or a huge array then fails inside its
own child, and the child's death is counted (:attr:`Sandbox.deaths`).
"""
from __future__ import annotations

import multiprocessing as mp
import pickle
import time
from dataclasses import dataclass

MAX_RESULT_BYTES = 16 << 20
_PRELOAD = ["glfx.grading.runner"]
MARGIN_MB = 48            # kept free under the budget: the grading process's own growth, page tables
MIN_CHILD_MB = 96         # below this no test can run: the budget is too small for the platform
TRUSTED_MB = 1024         # what a job that runs no student's code may allocate at least
DIED = ("crash", "memory", "timeout")


@dataclass
class Outcome:
    """What became of one child.

    Attributes
    ----------
    status : str
        ``ok``, ``compile_error``, ``signature``, ``error``, ``memory``, ``timeout`` or ``crash``.
    value : object
        The job's result when ``ok`` (an array), else None.
    message : str
        Why it failed, in words for a student.
    wall_s : float
        Wall-clock seconds from starting the child to its end (or its kill).
    peak_rss_mb : float
        The child's peak resident memory when it reported it, else 0.
    vm : dict
        The child's memory figures at its end (:func:`glfx.grading.runner.vm_status`).
    exitcode : int or None
        The child's exit code (negative: the signal that ended it) when it died.
    """
    status: str
    value: object = None
    message: str = ""
    wall_s: float = 0.0
    peak_rss_mb: float = 0.0
    vm: dict = None
    exitcode: int | None = None


class Sandbox:
    """Starts test children. One per grading process (each batch worker has its own).

    Parameters
    ----------
    method : {"forkserver", "spawn"}, default "forkserver"
        How children start; ``spawn`` is slower (each child imports glfx) but works everywhere.
    silence : bool, default True
        Send the children's stdout and stderr to /dev/null.
    memory_mb : int, optional
        The memory this grading process tree may use (default: Gradescope's 768 MB); each child's
        allowance is sized from it.
    """

    def __init__(self, method: str = "forkserver", silence: bool = True, memory_mb: int | None = None):
        from .spec import PLATFORM_MEMORY_MB
        if method not in mp.get_all_start_methods():
            method = "spawn"
        self.method = method
        self.ctx = mp.get_context(method)
        if method == "forkserver":
            self.ctx.set_forkserver_preload(_PRELOAD)
        self.silence = silence
        self.budget_mb = float(memory_mb or PLATFORM_MEMORY_MB)
        self.children_peak_mb = 0.0
        self.deaths: dict = {}              # outcome status -> count of children that died so
        self._baseline = None               # what a child holds once its GL context exists

    # ---- memory
    def server_pid(self):
        """The fork server's process id (None before it starts, or without a fork server)."""
        if self.method != "forkserver":
            return None
        from multiprocessing import forkserver
        return getattr(forkserver._forkserver, "_forkserver_pid", None)

    def measure(self) -> dict:
        """Resident memory, MiB, of this process (its peak), the fork server and a fresh child
        with its GL context made (measured once by running one), and the child allowance."""
        from .runner import vm_status
        if self._baseline is None:
            out = self._spawn({"kind": "baseline"}, timeout_s=120.0, memory_mb=max(self.budget_mb, 512.0))
            if out.status != "ok":
                raise RuntimeError(f"the grading sandbox cannot start a test process ({out.status}): {out.message}")
            self._baseline = out.vm
        me = vm_status()
        server = vm_status(self.server_pid()) if self.server_pid() else {}
        return {"parent_mb": max(me.get("VmHWM", 0.0), me.get("VmRSS", 0.0)), "server_mb": server.get("VmRSS", 0.0),
                "child_base_mb": self._baseline.get("VmRSS", 0.0), "margin_mb": MARGIN_MB,
                "budget_mb": self.budget_mb}

    def child_allowance_mb(self) -> float:
        """New memory a child may allocate: the budget less this process, the fork server, a child's
        own baseline and the margin. A RuntimeError when that leaves less than :data:`MIN_CHILD_MB`."""
        m = self.measure()
        left = m["budget_mb"] - m["parent_mb"] - m["server_mb"] - m["child_base_mb"] - MARGIN_MB
        if left < MIN_CHILD_MB:
            raise RuntimeError(f"[grading] memory_mb = {self.budget_mb:g} leaves {left:.0f} MB for a test process "
                               f"(grader {m['parent_mb']:.0f} MB, fork server {m['server_mb']:.0f} MB, a child's GL "
                               f"context {m['child_base_mb']:.0f} MB): at least {MIN_CHILD_MB} MB are needed")
        return left

    def warm(self) -> float:
        """Start the fork server now (it imports glfx once); returns the seconds it took."""
        out = self._spawn({"kind": "noop"}, timeout_s=120.0, memory_mb=1024)
        self.measure()
        return out.wall_s

    def run(self, job: dict, timeout_s: float, memory_mb: float | None = None, trusted: bool = False) -> Outcome:
        """Run ``job`` in a fresh child; at most ``timeout_s`` seconds of wall clock.

        Parameters
        ----------
        job : dict
            What :func:`glfx.grading.runner.run_job` runs (``kind`` and its fields).
        timeout_s : float
            Wall-clock limit in seconds, > 0; the child is killed when it passes. Its CPU time
            is limited to one second more.
        memory_mb : float, optional
            Lower the child's memory allowance to this (MiB); it never exceeds
            :meth:`child_allowance_mb`.
        trusted : bool, default False
            The job runs no student's code (a reference render, a lecturer's calibration): it
            gets at least :data:`TRUSTED_MB`, whatever the budget leaves.
        """
        try:
            allowance = self.child_allowance_mb()
        except RuntimeError:
            if not trusted:
                raise
            allowance = TRUSTED_MB
        if trusted:
            allowance = max(allowance, TRUSTED_MB)
        if memory_mb:
            allowance = min(allowance, float(memory_mb))
        out = self._spawn(job, timeout_s, allowance)
        if out.status in ("crash", "memory"):
            out.message = _crash_message(out.exitcode, job.get("kind"), allowance) if out.status == "crash" else \
                f"{out.message} (a test may allocate {allowance:.0f} MB)"
        if out.status in DIED:
            self.deaths[out.status] = self.deaths.get(out.status, 0) + 1
        return out

    @property
    def children_died(self) -> int:
        """How many children were killed or died (time, memory, crash) so far."""
        return sum(self.deaths.values())

    def _spawn(self, job: dict, timeout_s: float, memory_mb: float) -> Outcome:
        from .runner import child_main
        job = {**job, "memory_mb": memory_mb, "cpu_s": timeout_s + 1, "silence": self.silence}
        recv, send = self.ctx.Pipe(duplex=False)
        proc = self.ctx.Process(target=child_main, args=(send, job), daemon=True)
        t0 = time.perf_counter()
        proc.start()
        send.close()
        try:
            return self._collect(proc, recv, timeout_s, t0)
        finally:
            recv.close()
            if proc.is_alive():
                proc.kill()
            proc.join(5)

    def _collect(self, proc, recv, timeout_s, t0) -> Outcome:
        ready = recv.poll(timeout_s)
        wall = time.perf_counter() - t0
        if not ready:
            proc.kill()
            return Outcome("timeout", message=f"stopped after {timeout_s:g} s (the time limit): an endless or very "
                                              "long loop, or far too much work per pixel", wall_s=wall)
        try:
            out = pickle.loads(recv.recv_bytes(MAX_RESULT_BYTES))
        except (EOFError, OSError):
            proc.join(5)
            return Outcome("crash", message=_crash_message(proc.exitcode), wall_s=time.perf_counter() - t0,
                           exitcode=proc.exitcode)
        self.children_peak_mb = max(self.children_peak_mb, out.get("peak_rss_mb", 0.0))
        return Outcome(out["status"], out.get("value"), out.get("message", ""), time.perf_counter() - t0,
                       out.get("peak_rss_mb", 0.0), out.get("vm") or {})


def _crash_message(code, kind=None, allowance_mb=None) -> str:
    import signal
    limit = f" (a test may allocate {allowance_mb:.0f} MB)" if allowance_mb else ""
    if code is not None and code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        if name == "SIGXCPU":
            return "stopped: it used more CPU time than the limit (an endless or very long loop)"
        if kind == "compile_chunk":
            return (f"the GLSL compiler died ({name}) compiling your file: often an enormous array, a macro that "
                    f"expands without end, or more memory than a test may use{limit}")
        if name in ("SIGKILL", "SIGSEGV", "SIGABRT", "SIGBUS"):
            return (f"the GL driver or the test process died ({name}) while running your shader: often "
                    f"out-of-bounds array indexing, enormous arrays or loops, or running out of memory{limit}")
        return f"the test process died ({name}) while running your shader"
    return f"the test process ended (exit code {code}) without a result"
