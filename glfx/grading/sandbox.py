"""Run one test in a child process with a wall-clock limit; kill it when the limit passes.

Children come from a multiprocessing fork server that has imported glfx once (no GL context
is ever made there), so a child starts in milliseconds, makes its own EGL context, runs one
job (:func:`glfx.grading.runner.child_main`) and exits. Whatever the child does (an endless
shader loop, a driver crash, running out of memory) the parent gets an :class:`Outcome`.
"""
from __future__ import annotations

import multiprocessing as mp
import pickle
import time
from dataclasses import dataclass

MAX_RESULT_BYTES = 64 << 20
_PRELOAD = ["glfx.grading.runner"]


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
    """
    status: str
    value: object = None
    message: str = ""
    wall_s: float = 0.0
    peak_rss_mb: float = 0.0


class Sandbox:
    """Starts test children. One per grading process (each batch worker has its own).

    Parameters
    ----------
    method : {"forkserver", "spawn"}, default "forkserver"
        How children start; ``spawn`` is slower (each child imports glfx) but works everywhere.
    silence : bool, default True
        Send the children's stdout and stderr to /dev/null.
    """

    def __init__(self, method: str = "forkserver", silence: bool = True):
        if method not in mp.get_all_start_methods():
            method = "spawn"
        self.ctx = mp.get_context(method)
        if method == "forkserver":
            self.ctx.set_forkserver_preload(_PRELOAD)
        self.silence = silence
        self.children_peak_mb = 0.0

    def warm(self) -> float:
        """Start the fork server now (it imports glfx once); returns the seconds it took."""
        return self.run({"kind": "noop"}, timeout_s=120.0, memory_mb=2048).wall_s

    def run(self, job: dict, timeout_s: float, memory_mb: int) -> Outcome:
        """Run ``job`` in a fresh child; at most ``timeout_s`` seconds of wall clock.

        Parameters
        ----------
        job : dict
            What :func:`glfx.grading.runner.run_job` runs (``kind`` and its fields).
        timeout_s : float
            Wall-clock limit in seconds, > 0; the child is killed when it passes. Its CPU time
            is limited to one second more.
        memory_mb : int
            Address-space limit of the child, MiB (llvmpipe needs about 600).
        """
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
            return Outcome("crash", message=_crash_message(proc.exitcode), wall_s=time.perf_counter() - t0)
        self.children_peak_mb = max(self.children_peak_mb, out.get("peak_rss_mb", 0.0))
        return Outcome(out["status"], out.get("value"), out.get("message", ""), time.perf_counter() - t0,
                       out.get("peak_rss_mb", 0.0))


def _crash_message(code) -> str:
    import signal
    if code is not None and code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        if name == "SIGXCPU":
            return "stopped: it used more CPU time than the limit (an endless or very long loop)"
        if name in ("SIGKILL", "SIGSEGV", "SIGABRT", "SIGBUS"):
            return (f"the GL driver or the test process died ({name}) while running your shader: often "
                    "out-of-bounds array indexing, enormous arrays or loops, or running out of memory")
        return f"the test process died ({name}) while running your shader"
    return f"the test process ended (exit code {code}) without a result"
