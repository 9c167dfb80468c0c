"""What runs inside a test's child process: limits first, then one function test or one render.

:func:`child_main` is the child's entry point (see :mod:`glfx.grading.sandbox`). It caps its
own address space, CPU time and file size, turns core dumps off, sends stdout and stderr to
``/dev/null`` (so nothing a driver prints reaches a student or the results), asks llvmpipe to
render on this thread only, applies the student's composed chunk, runs the job and sends one
pickled dict back. Any Python exception becomes a message; a crash or a hang is seen by the
parent as a dead or silent child.
"""
from __future__ import annotations

import os
import pickle
import resource
import time

import numpy as np

import glfx.planner  # noqa: F401  (preloaded by the fork server: children start warm)
import glfx.renderer  # noqa: F401
from .. import glsl, shaderlib
from ..errors import ShaderError
from ..renderer import RenderError
from . import compose, scenes

MAX_MESSAGE = 6000


class SignatureError(Exception):
    """The student's file lacks an assigned function or declares it differently."""


def _limit(which, value):
    _, hard = resource.getrlimit(which)
    value = value if hard == resource.RLIM_INFINITY else min(value, hard)
    resource.setrlimit(which, (value, hard))


def apply_limits(memory_mb: int, cpu_s: float) -> None:
    """Address space, CPU seconds, file size and core dumps of this process."""
    _limit(resource.RLIMIT_AS, int(memory_mb) << 20)
    _limit(resource.RLIMIT_CPU, int(cpu_s) + 1)
    _limit(resource.RLIMIT_FSIZE, 16 << 20)
    _limit(resource.RLIMIT_CORE, 0)


def _silence():
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.dup2(null, 2)
    os.close(null)


def peak_rss_mb() -> float:
    """This process's peak resident set, MiB (Linux VmHWM)."""
    try:
        for line in open("/proc/self/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


# ----------------------------------------------------------------------------- jobs

def _types(params):
    return [t for t, _ in params]


def _student_signature(function, ref_ret, ref_params):
    try:
        sig = glsl.signature(function)
    except KeyError:
        raise SignatureError(f"your file does not define {function}(); it must define "
                          f"{ref_ret} {function}({', '.join(t + ' ' + p for t, p in ref_params)})") from None
    if sig.ret != ref_ret or _types(sig.params) != _types(ref_params):
        raise SignatureError(f"{function} must be declared {ref_ret} {function}("
                          f"{', '.join(t + ' ' + p for t, p in ref_params)}); your file declares "
                          f"{sig.ret} {function}({', '.join(t + ' ' + p for t, p in sig.params)})")
    return sig


def run_function(job) -> np.ndarray:
    """Evaluate the (student's) function over the job's inputs, mapped by position."""
    sig = _student_signature(job["function"], job["ret"], job["params"])
    arrays = {p_student: job["inputs"][p_ref] for (_, p_student), (_, p_ref) in zip(sig.params, job["params"])}
    return np.asarray(glsl.evaluate(job["function"], **arrays), np.float32)


def run_scene(job) -> np.ndarray:
    """Render the job's scene with its options."""
    from ..renderer import render
    scene = scenes.build(job["scene"], **job["scene_params"])
    w, h = job["size"]
    if callable(scene):                      # not a Scene: a caustic map (glfx.grading.scenes)
        return np.asarray(scene(w, h, **job["options"]), np.float32)
    return np.asarray(render(scene, width=w, height=h, **job["options"]), np.float32)


def run_compile_chunk(job) -> None:
    """Compile the composed chunk alone (nothing is executed, so an endless loop cannot hang it)."""
    from .. import context
    text = f'#version 430 core\n#include "{job["composition"].chunk}"\nvoid main() {{ gl_Position = vec4(0.0); }}\n'
    stage = shaderlib.expand("<compile check>", text=text)
    shaderlib.compile_stages(context.get(), {"vertex": stage})


def run_noop(job) -> None:
    """Nothing: starting one child warms the fork server up."""


RUNNERS = {"function": run_function, "scene": run_scene, "compile_chunk": run_compile_chunk, "noop": run_noop}


def run_job(job) -> dict:
    """Run one job in this process and describe the outcome (never raises)."""
    comp = job.get("composition")
    t0 = time.perf_counter()
    try:
        shaderlib.clear_overrides()              # a student edition must not leak into references
        if comp is not None:
            shaderlib.override(comp.chunk, comp.text, display=comp.display)
        value = RUNNERS[job["kind"]](job)
        out = {"status": "ok", "value": value}
    except ShaderError as e:
        out = {"status": "compile_error",
               "message": compose.explain(e, comp) if comp is not None else str(e)}
    except RenderError as e:
        out = {"status": "nan", "message": str(e)}
    except SignatureError as e:
        out = {"status": "signature", "message": str(e)}
    except MemoryError:
        out = {"status": "memory", "message": "ran out of memory"}
    except Exception as e:  # noqa: BLE001 - whatever a submission provokes is reported, not raised
        out = {"status": "error", "message": f"{type(e).__name__}: {e}"}
    finally:
        shaderlib.clear_overrides()
    if "message" in out:
        out["message"] = out["message"][:MAX_MESSAGE]
    out["wall_s"] = time.perf_counter() - t0
    out["peak_rss_mb"] = peak_rss_mb()
    return out


def child_main(conn, job) -> None:
    """Entry point of a test's child process."""
    os.environ["LP_NUM_THREADS"] = "0"          # llvmpipe renders on this thread: one core, killable
    os.environ["MESA_SHADER_CACHE_DISABLE"] = "true"
    apply_limits(job["memory_mb"], job["cpu_s"])
    if job.get("silence", True):
        _silence()
    out = run_job(job)
    try:
        conn.send_bytes(pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL))
    except MemoryError:
        conn.send_bytes(pickle.dumps({"status": "memory", "message": "ran out of memory sending the result"}))
    conn.close()
