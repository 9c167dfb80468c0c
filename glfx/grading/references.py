"""Expected results: the float64 twin over each function test's inputs, glfx's own render of
each scene test. They are computed once into ``.npz`` files (one per test) and reused while
the test, glfx's reference chunk and the glfx version stay the same.

Public expected results go beside the scaffold (``glfx assignment export``); hidden ones only
into the grading bundle (``glfx grade --package``); ``glfx check`` and a lecturer's local
``glfx grade`` compute missing ones into a cache folder. A student edition ships the public
ones (``glfx/data/expected/<name>/``), since it has neither the reference chunks nor the twins.

A function test's file also holds the output of every known mistake of its function over the
same inputs (``mistake__<twin name>``), so hints need no mistake code where the file is used.
A scene's expected image is rendered with glfx's own chunk of the assignment and the stand-ins
of every other assignment (:func:`glfx.grading.compose.standins`), as the submission's is.
"""
from __future__ import annotations

import hashlib
import os
import re
import shutil
import warnings
from pathlib import Path

import numpy as np

from . import compose, registry, spec
from ..version import __version__

#: A student edition (``glfx assignment edition``) has scaffolds for chunks: it cannot make references.
STUDENT_EDITION = (Path(__file__).resolve().parent.parent / "data" / "STUDENT_EDITION").exists()
_PARAM = re.compile(r"^\s*(?:in\s+|const\s+)*([A-Za-z_]\w*)\s+([A-Za-z_]\w*)\s*$")


def reference_signature(assignment, function: str):
    """``(return type, [(type, name), ...])`` of assigned ``function`` as the scaffold declares it."""
    heads = compose.scaffold_signatures(assignment)
    if function not in heads:
        raise spec.SpecError(f"assignment {assignment.name}: {function}() is not one of its functions "
                             f"({', '.join(assignment.functions)})")
    head = heads[function]
    ret = head.split()[0]
    inner = head[head.index("(") + 1:head.rindex(")")].strip()
    params = []
    for p in filter(None, (s.strip() for s in inner.split(","))):
        m = _PARAM.match(p)
        if not m:
            raise spec.SpecError(f"cannot read parameter {p!r} of {function}")
        params.append((m.group(1), m.group(2)))
    return ret, params


def cache_root() -> Path:
    """``$GLFX_CACHE`` or ``$XDG_CACHE_HOME/glfx`` (default ``~/.cache/glfx``), ``/grading``."""
    from ..diskcache import root
    return root() / "grading"


def shipped_root() -> Path:
    """Where a student edition keeps the public tests' expected results."""
    return Path(__file__).resolve().parent.parent / "data" / "expected"


def expected_key(assignment, test) -> str:
    """Hash of everything an expected result depends on."""
    h = hashlib.sha1()
    scoring_only = ("points", "visibility", "timeout_s", "memory_mb", "name", "functions", "bands", "ssim_bands")
    fields = {k: v for k, v in vars(test).items() if k not in scoring_only}
    h.update(repr(sorted(fields.items())).encode())
    h.update(compose.reference_source(assignment.chunk).encode())
    if test.kind == "scene":
        h.update(repr(sorted(compose.standins(assignment.name).items())).encode())
    else:
        h.update(repr([(m.twin, m.message) for m in assignment.mistakes_of(test.function)]).encode())
        h.update((Path(__file__).parent / "mistakes.py").read_bytes())
    h.update(f"{__version__} slack 2".encode())
    return h.hexdigest()[:20]


def path_for(data_dir, test) -> Path:
    return Path(data_dir) / f"{test.id}.npz"


def load(data_dir, assignment, test, *, check_key=True) -> dict | None:
    """The stored expected data of ``test``, or None when missing or stale."""
    p = path_for(data_dir, test)
    if not p.is_file():
        return None
    with np.load(p, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    if check_key and str(data.get("key", "")) != expected_key(assignment, test):
        return None
    return data


def sensitivity(fn, args, expected, wrap=(), rho=spec.INPUT_TOLERANCE) -> np.ndarray:
    """Per row, how far the exact answer moves when any one input component changes by the
    fraction ``rho`` of itself (a test's ``input_tolerance``; an exact 0 stays 0, so conventions
    such as "t = 0: no face" or a pole's u = 0.5 are not blurred): the part of an error that
    reflects the inputs' precision, not the formula. A row's error counts beyond it
    (:func:`glfx.grading.scoring.score_function`). It is ``rho`` times the derivative where the
    answer is smooth, and large only next to a singular point (the critical angle)."""
    from .scoring import _wrapped_error
    slack = np.zeros(len(expected))
    for i, a in enumerate(args):
        a = np.asarray(a, np.float64)
        for j in range(a.shape[-1] if a.ndim > 1 else 1):
            for sign in (-1.0, 1.0):
                b = a.copy()
                if a.ndim > 1:
                    b[:, j] += sign * rho * a[:, j]
                else:
                    b += sign * rho * a
                try:
                    moved = np.asarray(fn(*args[:i], b, *args[i + 1:]), np.float64).reshape(expected.shape)
                except (ValueError, FloatingPointError):   # moved out of the twin's domain: no slack that way
                    continue
                d = _wrapped_error(np.nan_to_num(moved, nan=0.0), np.nan_to_num(expected, nan=0.0), wrap)
                slack = np.maximum(slack, np.where(np.isfinite(d), d, 0.0))
    return slack


def function_expected(assignment, test) -> dict:
    """Inputs, twin outputs, their sensitivity to the inputs and the known mistakes' outputs of
    a function test (no GL needed)."""
    ret, params = reference_signature(assignment, test.function)
    inputs = spec.make_inputs(test, params)
    fn = registry.twin(test.function)
    args = [inputs[p] for _, p in params]
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        expected = np.asarray(fn(*args), np.float64)
        out = {**{f"in_{k}": v for k, v in inputs.items()}, "expected": expected,
               "slack": sensitivity(fn, args, expected, test.wrap, test.input_tolerance)}
        for m in assignment.mistakes_of(test.function):
            try:
                out[f"mistake__{m.twin}"] = np.asarray(m.fn()(*args), np.float64).reshape(expected.shape)
            except (ValueError, TypeError, LookupError):
                continue
    return out


def scene_job(test, composition=None, assignment=None) -> dict:
    """The child job that renders ``test``: ``composition`` (a student's) or glfx's own chunk of
    ``assignment``, with stand-ins for every other assignment."""
    name = assignment.name if assignment is not None else getattr(composition, "assignment", "")
    return {"kind": "scene", "composition": composition, "scene": test.scene, "scene_params": test.params,
            "options": test.options, "size": test.size, "standins": compose.standins(name) if name else {}}


def build(assignment, tests, data_dir, sandbox, *, force=False, reuse=None) -> list:
    """Make sure every test in ``tests`` has expected data in ``data_dir``.

    Scene references are rendered with glfx's own chunk in a child process; with ``reuse`` (a
    folder such as the cache), an up-to-date file there is copied instead. Returns the paths
    written. A reference that cannot be made is a lecturer's error: RuntimeError.

    Parameters
    ----------
    assignment : Assignment
    tests : list of Case
    data_dir : path
        Folder of ``<test id>.npz`` files (created if needed).
    sandbox : Sandbox
        Renders scene references in child processes.
    force : bool, default False
        Recompute even up-to-date files.
    reuse : path, optional
        A folder whose up-to-date files are copied instead of recomputed.
    """
    data_dir = Path(data_dir)
    data_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for t in tests:
        if not force and load(data_dir, assignment, t) is not None:
            continue
        if not force and reuse is not None and load(reuse, assignment, t) is not None:
            shutil.copy(path_for(reuse, t), path_for(data_dir, t))
            written.append(path_for(data_dir, t))
            continue
        if STUDENT_EDITION:
            raise RuntimeError("this is a student edition of glfx (its assigned chunks are scaffolds), so it cannot "
                               f"compute the expected results of {t.name!r}: use the expected/ folder that "
                               "`glfx assignment export` wrote, or install the regular glfx")
        if t.kind == "function":
            data = function_expected(assignment, t)
        else:
            out = sandbox.run(scene_job(t, None, assignment), timeout_s=max(t.timeout_s, 60.0), trusted=True)
            if out.status != "ok":
                raise RuntimeError(f"reference render of test {t.name!r} failed ({out.status}): {out.message}")
            if not np.all(np.isfinite(out.value)):
                raise RuntimeError(f"reference render of test {t.name!r} has non-finite pixels")
            data = {"expected": out.value}
        data["key"] = np.array(expected_key(assignment, t))
        p = path_for(data_dir, t)
        tmp = p.with_name(f".{p.name}.{os.getpid()}.tmp.npz")   # a reader never sees half a file
        np.savez_compressed(tmp, **data)
        os.replace(tmp, p)
        written.append(p)
    return written
