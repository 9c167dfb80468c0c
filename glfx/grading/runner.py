"""What runs inside a test's child process: limits first, then one function test or one render.

:func:`child_main` is the child's entry point (see :mod:`glfx.grading.sandbox`). It caps the
memory it may still allocate (``RLIMIT_DATA``: every private writable mapping, the heap, the
driver's and the compiler's allocations) at the allowance the sandbox sized from the
platform's memory, with an address-space backstop; it caps CPU time and file size, turns core
dumps off, sends stdout and stderr to ``/dev/null`` (so nothing a driver prints reaches a
student or the results), asks llvmpipe to render on this thread only, installs the chunks of
the job (the student's sealed composition, and stand-ins for every other assignment), runs
the job and sends one pickled dict back. Any Python exception becomes a message; a crash or a
hang is seen by the parent as a dead or silent child.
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


AS_SLACK_MB = 768   # address space for the GL driver's libraries (file mappings; not counted as memory used)


def vm_status(pid="self") -> dict:
    """``{field: MiB}`` of /proc/PID/status (VmData, VmSize, VmRSS, VmHWM, RssAnon, RssFile)."""
    out = {}
    try:
        for line in open(f"/proc/{pid}/status"):
            key = line.split(":", 1)[0]
            if key.startswith(("Vm", "Rss")) and line.rstrip().endswith("kB"):
                out[key] = int(line.split()[1]) / 1024
    except OSError:
        pass
    return out


def apply_limits(memory_mb: float, cpu_s: float) -> None:
    """Memory still allowed (MiB of new private memory), CPU seconds, file size and core dumps.

    ``RLIMIT_DATA`` bounds the private writable mappings (heap, anonymous mmap) at what this
    process has now plus ``memory_mb``; the address space at the same plus :data:`AS_SLACK_MB`
    for the driver's libraries."""
    st = vm_status()
    data, size = st.get("VmData", 0.0), st.get("VmSize", 0.0)
    _limit(resource.RLIMIT_DATA, int((data + memory_mb) * (1 << 20)))
    _limit(resource.RLIMIT_AS, int((size + memory_mb + AS_SLACK_MB) * (1 << 20)))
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


def run_functions(job) -> dict:
    """Several function tests of one composition in one process (the calibration of the bands)."""
    out = {}
    for t in job["tests"]:
        out[t["id"]] = run_function({**t, "composition": job["composition"]})
    return out


def run_scene(job) -> np.ndarray:
    """Render the job's scene with its options."""
    from ..renderer import render
    scene = scenes.build(job["scene"], **job["scene_params"])
    w, h = job["size"]
    if callable(scene):                      # not a Scene: a caustic map (glfx.grading.scenes)
        return np.asarray(scene(w, h, **job["options"]), np.float32)
    return np.asarray(render(scene, width=w, height=h, **job["options"]), np.float32)


def compile_check_source(comp, signatures) -> str:
    """A vertex stage that includes the composed chunk and calls every assigned function on
    inputs (not constants, so nothing is folded away): a function only declared, or one that
    calls what the chunk does not define, fails to link here, before any test runs."""
    decl, calls = [], []
    for k, (f, (ret, params)) in enumerate(sorted(signatures.items())):
        args = []
        for j, (typ, _) in enumerate(params):
            decl.append(f"in {typ} glfx_in_{k}_{j};")
            args.append(f"glfx_in_{k}_{j}")
        calls.append(f"    glfx_check += float(length({f}({', '.join(args)})));")
    return "\n".join(["#version 430 core", f'#include "{comp.chunk}"', *decl, "void main() {",
                      "    float glfx_check = 0.0;", *calls, "    gl_Position = vec4(glfx_check);", "}"]) + "\n"


def run_compile_chunk(job) -> None:
    """Compile and link the composed chunk alone (nothing is executed, so an endless loop cannot hang it)."""
    from .. import context
    stage = shaderlib.expand("<compile check>", text=compile_check_source(job["composition"], job["signatures"]))
    shaderlib.compile_stages(context.get(), {"vertex": stage})


def run_noop(job) -> None:
    """Nothing: starting one child warms the fork server up."""


def run_baseline(job) -> None:
    """Make the GL context and compile one trivial program: what every test child holds anyway."""
    from .. import context
    stage = shaderlib.expand("<baseline>", text="#version 430 core\nvoid main() { gl_Position = vec4(0.0); }\n")
    shaderlib.compile_stages(context.get(), {"vertex": stage})


RUNNERS = {"function": run_function, "functions": run_functions, "scene": run_scene, "compile_chunk": run_compile_chunk, "noop": run_noop,
           "baseline": run_baseline}


def install(job) -> None:
    """The job's chunks: stand-ins for the other assignments, the student's sealed composition
    (or, for a reference, glfx's own chunk) for its own. Any earlier override is dropped first,
    so a student edition or a lesson's override cannot leak into a test."""
    shaderlib.clear_overrides()
    for chunk, text in job.get("standins", {}).items():
        shaderlib.override(chunk, text, display=f"glfx's stand-in for {chunk}")
    comp = job.get("composition")
    if comp is not None:
        comp.install()


def run_job(job) -> dict:
    """Run one job in this process and describe the outcome (never raises)."""
    comp = job.get("composition")
    t0 = time.perf_counter()
    try:
        install(job)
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
    out["vm"] = vm_status()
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
