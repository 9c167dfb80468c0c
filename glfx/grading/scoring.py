"""Scores from error bands (function tests) and SSIM bands (scene tests), with messages.

A function test's score is its points times the mean over its rows of each row's band
fraction: an error confined to part of the domain loses part of the points. A row's error is
counted beyond the exact answer's own sensitivity to its float32 inputs
(:func:`glfx.grading.references.sensitivity`), which is negligible except next to a singular
point such as the critical angle, where every float32 formulation differs from float64. A NaN or infinite
row earns nothing. A scene test earns the fraction of the first SSIM band it reaches. A test
of a function the student has not touched (its body is still the scaffold's placeholder)
earns 0. When a result misses, the message says by how much, and, if it matches a known
mistake (:mod:`glfx.grading.mistakes`, whose outputs are stored beside the expected ones),
what the mistake is. Messages of hidden tests never quote inputs or expected values.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

STATUS_TEXT = {
    "timeout": "0 points: {message}.",
    "crash": "0 points: {message}.",
    "memory": "0 points: the test {message} (the limit is {memory_mb} MiB).",
    "compile_error": "0 points: your file does not compile.\n{message}",
    "signature": "0 points: {message}.",
    "error": "0 points: the test could not run: {message}",
    "nan": "0 points: {message}. Your function returns NaN or infinity for some inputs this scene uses "
           "(the function tests show which).",
}


@dataclass
class Result:
    """One scored test, ready for results.json or a check report."""
    name: str
    id: str
    kind: str
    score: float
    max_score: float
    output: str
    visibility: str = "visible"
    wall_s: float = 0.0
    outcome: str = "ok"
    measured: float | None = None
    actual: object = field(default=None, repr=False)
    expected: object = field(default=None, repr=False)

    @property
    def passed(self) -> bool:
        return self.score >= self.max_score - 1e-9

    def gradescope(self) -> dict:
        return {"name": self.name, "score": round(self.score, 4), "max_score": self.max_score,
                "status": "passed" if self.passed else "failed", "output": self.output,
                "output_format": "text", "visibility": self.visibility}


def _points(case, frac):
    return round(case.points * frac, 4)


def failed(case, outcome) -> Result:
    """0 points for a test whose child did not deliver a result."""
    text = STATUS_TEXT.get(outcome.status, "0 points: {message}").format(message=outcome.message.rstrip("."),
                                                                       memory_mb=case.memory_mb)
    return Result(case.name, case.id, case.kind, 0.0, case.points, text, case.visibility, outcome.wall_s,
                  outcome.status)


def _wrapped_error(got, exp, wrap):
    err = np.abs(got - exp)
    if wrap and err.ndim == 2:
        for i, p in enumerate(wrap[:err.shape[1]]):
            if p > 0:
                d = np.mod(got[:, i] - exp[:, i] + p / 2, p) - p / 2
                err[:, i] = np.abs(d)
    return err.reshape(len(err), -1).max(-1)


def _fmt(a):
    a = np.asarray(a, np.float64)
    if a.ndim == 0:
        return f"{float(a):.6g}"
    return "(" + ", ".join(f"{x:.6g}" for x in a.ravel()) + ")"


def _row_text(data, row, got, exp):
    ins = ", ".join(f"{k[3:]}={_fmt(v[row])}" for k, v in data.items() if k.startswith("in_"))
    return f"at {ins}: expected {_fmt(exp[row])}, got {_fmt(got[row])}"


def hint(assignment, case, data, got) -> str:
    """The message of the first known mistake the results match, or ''.

    The mistakes' outputs over the test's inputs come with the expected data (``mistake__NAME``)."""
    exp = data["expected"]
    tol = max(10 * case.full_tolerance, 1e-4)
    flat = got.reshape(len(got), -1)
    if len(got) > 1 and np.all(flat == flat[:1]):
        return ("Hint: your function returns the same value for every input: a constant cannot be right "
                "here. A loop that never ends does this too: the compiler drops the code after it.")
    wrong = _wrapped_error(np.nan_to_num(got, nan=1e30), exp, case.wrap) > tol    # the rows a hint must explain
    if not wrong.any():
        return ""
    best = None                      # the mistake that explains the wrong rows and agrees on the most rows
    for i, m in enumerate(assignment.mistakes_of(case.function)):
        key = f"mistake__{m.twin}"
        if key not in data:
            continue
        want = np.asarray(data[key], np.float64).reshape(exp.shape)
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            both_nan = (~np.isfinite(want) & ~np.isfinite(got)).reshape(len(got), -1).all(-1)
            near = _wrapped_error(np.nan_to_num(got, nan=-1e30), np.nan_to_num(want, nan=1e30), case.wrap) <= tol
        agree = both_nan | near
        if agree[wrong].mean() >= 0.9 and (best is None or agree.mean() > best[0]):
            best = (agree.mean(), m)
    return "Hint: " + best[1].message if best else ""


def untouched(case, functions) -> Result:
    """0 points for a test of a function still as the scaffold left it."""
    names = ", ".join(f"{f}()" for f in functions)
    return Result(case.name, case.id, case.kind, 0.0, case.points,
                  f"0 points: {names} {'is' if len(functions) == 1 else 'are'} still the scaffold's placeholder "
                  "(the TODO): write the function first.", case.visibility, 0.0, "placeholder")


def score_function(assignment, case, data, outcome, *, detail: bool) -> Result:
    """Score a function test. ``detail`` (public tests) quotes the worst row's inputs."""
    if outcome.status != "ok":
        return failed(case, outcome)
    exp = np.asarray(data["expected"], np.float64)
    got = np.asarray(outcome.value, np.float64)
    r = Result(case.name, case.id, case.kind, 0.0, case.points, "", case.visibility, outcome.wall_s, "ok",
               actual=got, expected=exp)
    if got.shape != exp.shape:
        r.output = f"0 points: {case.function} returned shape {got.shape}; expected {exp.shape}."
        return r
    rows = got.reshape(len(got), -1)
    bad = ~np.isfinite(rows).all(-1)
    slack = np.asarray(data["slack"], np.float64) if "slack" in data else 0.0
    with np.errstate(invalid="ignore"):
        raw = _wrapped_error(np.where(np.isfinite(got), got, 0.0), exp, case.wrap)
        err = np.where(bad, np.inf, np.maximum(raw - slack, 0.0))
    frac = float(case.row_fractions(err).mean())
    worst = float(err.max())
    r.score, r.measured = _points(case, frac), worst
    tol = case.full_tolerance
    inside = int((err <= tol).sum())
    head = f"{r.score:g}/{case.points:g} points: {inside} of {len(got)} rows within {tol:g} (full marks)"
    head += f", largest error {worst:.3g}." if np.isfinite(worst) else "."
    if bad.any():
        first = int(np.argmax(bad))
        head += (f" {int(bad.sum())} of {len(got)} results are NaN or infinite and earn nothing"
                 + (f" (first {_row_text(data, first, got, exp)})" if detail else "") + ": a NaN usually "
                 "comes from sqrt or log of a negative number, 0/0, or normalize(vec3(0)).")
    if frac < 1.0:
        bands = ", ".join(f"<= {t:g}: {f:.0%}" for t, f in case.bands)
        head += f" Each row earns the band its error falls in ({bands}; beyond: 0)."
        if detail and np.isfinite(err).any():
            worst_row = int(np.where(np.isfinite(err), err, -1.0).argmax())
            head += f"\nWorst row {_row_text(data, worst_row, got, exp)}."
        h = hint(assignment, case, data, got)
        head += ("\n" + h) if h else ""
    r.output = head
    return r


def score_scene(case, data, outcome) -> Result:
    """Score a scene test by SSIM against glfx's own render (CONVENTIONS.md settings)."""
    from .. import metrics
    if outcome.status != "ok":
        return failed(case, outcome)
    exp = np.asarray(data["expected"], np.float32)
    got = np.asarray(outcome.value, np.float32)
    r = Result(case.name, case.id, case.kind, 0.0, case.points, "", case.visibility, outcome.wall_s, "ok",
               actual=got, expected=exp)
    if got.shape != exp.shape:
        r.output = f"0 points: the render has shape {got.shape}; expected {exp.shape}."
        return r
    bad = ~np.isfinite(got).all(-1)
    if bad.any():
        r.output = (f"0 points: {int(bad.sum())} of {bad.size} pixels are NaN or infinite: your function returns "
                    "NaN or infinity for some inputs this scene uses (run the function tests to find which).")
        return r
    s = metrics.ssim(got, exp, exposure=case.exposure)
    frac = case.band_fraction(s)
    r.score, r.measured = _points(case, frac), s
    r.output = f"{r.score:g}/{case.points:g} points: SSIM {s:.4f} against glfx's own render " \
               f"(full marks need >= {case.full_tolerance:g})."
    if frac < 1.0:
        bands = ", ".join(f">= {t:g}: {f:.0%}" for t, f in case.ssim_bands)
        r.output += f" Bands: {bands}. Largest pixel difference {metrics.max_abs(got, exp):.3g} (linear)."
    return r
