"""Error bands derived from correct work: a family of correct float32 formulations of each
assigned function, measured on the function tests through :func:`glfx.glsl.evaluate`.

Correct GLSL can be written many ways (``acos`` or ``atan`` for a latitude, the sin/tan or the
cosine form of Fresnel, Cook and Torrance's form, ``exp2``...), and the driver's own functions
differ from float64 (llvmpipe: ``acos`` by up to 1.6e-4 rad, ``asin`` by 3.9e-4). A band tighter
than that fails correct work. The family lives beside the hidden tests
(``grading/hidden/<name>/correct/*.glsl``, never shipped to students) with glfx's own answer;
:func:`measure` runs every member over every function test in child processes and reports each
test's worst error; :func:`suggested_band` is that error times :data:`MARGIN` (room for other
drivers, whose trigonometry GLSL leaves unspecified), rounded up to 1, 2 or 5 times a power of
ten, and never below :data:`FLOOR`. ``glfx grade --calibrate NAME`` prints the table; the test
suite holds every test's full-marks band at or above the suggestion, and every member of the
family to full marks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import compose, references, registry, scoring

MARGIN = 4.0
FLOOR = 1e-5


@dataclass
class Row:
    """One function test measured over the family."""
    test: str
    function: str
    band: float                 # the test's full-marks band
    worst: float                # the family's largest error
    worst_by: str               # which formulation made it
    errors: dict                # formulation -> largest error beyond the inputs' tolerance
    raw: dict                   # formulation -> largest error against float64
    fractions: dict             # formulation -> fraction of the test's points it earns

    @property
    def suggested(self) -> float:
        return suggested_band(self.worst)

    @property
    def margin(self) -> float:
        return self.band / self.worst if self.worst > 0 else math.inf


def suggested_band(worst: float) -> float:
    """:data:`MARGIN` times ``worst``, rounded up to 1, 2 or 5 times a power of ten, >= :data:`FLOOR`."""
    x = max(MARGIN * float(worst), FLOOR)
    e = math.floor(math.log10(x))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0 ** e >= x * (1 - 1e-12):
            return m * 10.0 ** e
    return 10.0 ** (e + 1)


def family(assignment, hidden_root=None) -> dict:
    """``{name: GLSL text}``: glfx's own answer and every file in ``<hidden>/<name>/correct/``."""
    out = {"reference": compose.reference_submission(assignment)}
    root = Path(hidden_root) if hidden_root else registry.hidden_root_default()
    folder = root / assignment.name / "correct" if root else None
    if folder is not None and folder.is_dir():
        for p in sorted(folder.glob("*.glsl")):
            out[p.stem] = p.read_text()
    return out


def evaluate(assignment, text, cases, data_dir, sandbox, name="formulation") -> dict:
    """``{test id: outputs}`` of one formulation over the function tests ``cases`` (one child)."""
    comp = compose.compose_text(assignment, text, f"{name}.glsl")
    tests = []
    for c in cases:
        data = references.load(data_dir, assignment, c)
        ret, params = references.reference_signature(assignment, c.function)
        tests.append({"id": c.id, "function": c.function, "ret": ret, "params": params,
                      "inputs": {k[3:]: v for k, v in data.items() if k.startswith("in_")}})
    out = sandbox.run({"kind": "functions", "composition": comp, "tests": tests,
                       "standins": compose.standins(assignment.name)}, timeout_s=120.0, trusted=True)
    if out.status != "ok":
        raise RuntimeError(f"{assignment.name}/{name}: {out.status}: {out.message}")
    return out.value


def measure(assignment, sandbox, *, hidden_root=None, include_hidden=True, texts=None) -> list:
    """Measure every function test of ``assignment`` over its family of correct formulations.

    Parameters
    ----------
    assignment : Assignment or str
    sandbox : Sandbox
    hidden_root : path, optional
        Folder of hidden tests (and of the family).
    include_hidden : bool, default True
        Measure the hidden tests too.
    texts : dict, optional
        ``{name: GLSL}`` to measure instead of :func:`family`.

    Returns
    -------
    list of Row
    """
    from .grader import sources
    a = registry.get(assignment) if isinstance(assignment, str) else assignment
    src = sources(a, hidden_root=hidden_root, include_hidden=include_hidden)
    cases = [c for c in src.cases() if c.kind == "function"]
    references.build(a, cases, src.data, sandbox)
    texts = texts or family(a, hidden_root)
    outputs = {name: evaluate(a, t, cases, src.data, sandbox, name) for name, t in texts.items()}
    rows = []
    for c in cases:
        data = references.load(src.data, a, c)
        errs, raw, frac = {}, {}, {}
        for name, got in outputs.items():
            e = scoring._wrapped_error(np.asarray(got[c.id], np.float64), np.asarray(data["expected"], np.float64),
                                       c.wrap)
            raw[name] = float(np.where(np.isfinite(e), e, np.inf).max())
            e = np.maximum(e - np.asarray(data["slack"], np.float64), 0.0)
            errs[name] = float(np.where(np.isfinite(e), e, np.inf).max())
            frac[name] = float(c.row_fractions(np.where(np.isfinite(e), e, np.inf)).mean())
        worst_by = max(errs, key=errs.get)
        rows.append(Row(c.name, c.function, c.full_tolerance, errs[worst_by], worst_by, errs, raw, frac))
    return rows


def table(rows) -> str:
    """The rows as a Markdown table: each formulation's largest error against float64, and beyond
    the test's input tolerance (the one scored) after the slash; the band; the derived band."""
    names = list(rows[0].errors) if rows else []
    head = ("| test | " + " | ".join(names) + " | band | derived |\n|---|" + "---:|" * len(names) + "---:|---:|\n")
    body = "".join(f"| {r.test} | " + " | ".join(f"{r.raw[n]:.2g} / {r.errors[n]:.2g}" for n in names)
                   + f" | {r.band:g} | {r.suggested:g} |\n" for r in rows)
    return head + body

