"""Grade one submission: read and compose the student's file, compile it once, then run every
test in its own child process and score it.

The same code serves ``glfx check`` (public tests, detailed messages, images kept) and
``glfx grade`` (public and hidden tests, results.json). Nothing here raises because of what a
submission does: a missing file, a compile error, a hang or a crash all become scored results.
"""
from __future__ import annotations

import resource
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import compose, references, registry, scoring, spec
from .sandbox import Outcome, Sandbox

COMPILE_TEST = "Your file compiles"


@dataclass
class Sources:
    """Where an assignment's tests and expected results come from.

    Attributes
    ----------
    public : Path
        Public test file.
    hidden : Path or None
        Hidden test file (a checkout's ``grading/hidden`` or a grading bundle), or None.
    data : Path
        Folder of expected-result ``.npz`` files.
    build_missing : bool
        Compute missing expected results (False in a grading bundle, where all are shipped).
    """
    public: Path
    hidden: Path | None
    data: Path
    build_missing: bool = True

    def cases(self) -> list:
        out = spec.load(self.public)
        if self.hidden is not None:
            out += spec.load(self.hidden, hidden=True)
        return out


def sources(assignment, *, bundle=None, student_dir=None, hidden_root=None, include_hidden=True) -> Sources:
    """Test sources of ``assignment``: a grading bundle, an exported student folder, or a checkout."""
    if bundle is not None:
        b = Path(bundle)
        hidden = b / "hidden.toml"
        return Sources(b / "public.toml", hidden if hidden.is_file() and include_hidden else None, b / "data",
                       build_missing=False)
    if student_dir is not None and (Path(student_dir) / "tests.toml").is_file():
        return Sources(Path(student_dir) / "tests.toml", None, Path(student_dir) / "expected",
                       build_missing=not references.STUDENT_EDITION)
    hidden = assignment.hidden_tests(hidden_root) if include_hidden else None
    return Sources(assignment.public_tests, hidden, references.cache_root() / assignment.name)


@dataclass
class Report:
    """All results of one submission."""
    assignment: str
    submission: str
    results: list
    compile_output: str
    compiled: bool
    execution_time: float = 0.0
    parent_peak_mb: float = 0.0
    child_peak_mb: float = 0.0
    notes: list = field(default_factory=list)

    @property
    def score(self) -> float:
        return round(sum(r.score for r in self.results), 4)

    @property
    def max_score(self) -> float:
        return round(sum(r.max_score for r in self.results), 4)


def find_student_file(assignment, submission_dir) -> tuple[Path, str]:
    """The student's file in a submission folder, and a note if it was found by a looser rule."""
    d = Path(submission_dir)
    exact = d / assignment.student_file
    if exact.is_file():
        return exact, ""
    nested = sorted(p for p in d.rglob(assignment.student_file) if p.is_file())
    if nested:
        return nested[0], f"using {nested[0].relative_to(d)}"
    glsl = sorted(p for p in d.rglob("*.glsl") if p.is_file())
    if len(glsl) == 1:
        return glsl[0], f"no {assignment.student_file} in the submission; using {glsl[0].relative_to(d)}"
    return exact, ""


class Grader:
    """Grades submissions of one assignment.

    Parameters
    ----------
    assignment : Assignment or str
    sources : Sources, optional
        Default: the checkout's public and hidden tests (:func:`sources`).
    sandbox : Sandbox, optional
        Starts the test children; one is made if not given.
    detail : bool, default False
        Quote inputs and expected values of failing PUBLIC tests (never of hidden ones).
    keep_images : bool, default False
        Keep actual and expected arrays on the results (for check reports).
    timeout_s : float, optional
        Override every test's time limit (seconds).
    only : str, optional
        Run only the tests whose name contains this text (case-insensitive).
    """

    def __init__(self, assignment, sources_=None, *, sandbox=None, detail=False, keep_images=False, timeout_s=None,
                 only=None):
        self.assignment = registry.get(assignment) if isinstance(assignment, str) else assignment
        self.sources = sources_ or sources(self.assignment)
        self.sandbox = sandbox or Sandbox()
        self.detail, self.keep_images, self.timeout_s = detail, keep_images, timeout_s
        self.cases = [c for c in self.sources.cases() if not only or only.lower() in c.name.lower()]
        if not self.cases:
            raise ValueError(f"no test of {self.assignment.name} has {only!r} in its name")
        if self.sources.build_missing:
            references.build(self.assignment, self.cases, self.sources.data, self.sandbox)

    # ---- the steps
    def _limits(self, case):
        return (self.timeout_s or case.timeout_s), case.memory_mb

    def _prepare(self, submission_dir):
        a = self.assignment
        path, note = find_student_file(a, submission_dir)
        text = compose.read_student(path)
        comp = compose.compose(a, text, display=a.student_file)
        problems = [f"{a.student_file} does not define {f}(): it must define {sig}" for f, sig in
                    compose.missing_functions(a, text)]
        problems += [f"{f} must be declared `{want}`; your file declares `{got}`" for f, want, got in
                     compose.signature_mismatches(a, text)]
        return comp, [n for n in [note] if n] + problems

    def _compile(self, comp) -> Outcome:
        job = {"kind": "compile_chunk", "composition": comp}
        return self.sandbox.run(job, timeout_s=min(self.timeout_s or 20.0, 20.0), memory_mb=2048)

    def _job(self, case, data, comp):
        if case.kind == "scene":
            return references.scene_job(case, comp)
        ret, params = references.reference_signature(self.assignment, case.function)
        inputs = {k[3:]: v for k, v in data.items() if k.startswith("in_")}
        return {"kind": "function", "composition": comp, "function": case.function, "ret": ret,
                "params": params, "inputs": inputs}

    def _run_case(self, case, comp) -> scoring.Result:
        data = references.load(self.sources.data, self.assignment, case, check_key=self.sources.build_missing)
        if data is None:
            return scoring.Result(case.name, case.id, case.kind, 0.0, case.points,
                                  "0 points: grader error: this test's expected results are missing from the "
                                  "grading bundle (rebuild it with glfx grade --package)", case.visibility)
        timeout, memory = self._limits(case)
        outcome = self.sandbox.run(self._job(case, data, comp), timeout_s=timeout, memory_mb=memory)
        detail = self.detail and not case.hidden
        if case.kind == "scene":
            r = scoring.score_scene(case, data, outcome)
        else:
            r = scoring.score_function(self.assignment, case, data, outcome, detail=detail)
        if not self.keep_images or case.hidden:
            r.actual = r.expected = None
        return r

    def _safe_case(self, case, comp) -> scoring.Result:
        try:
            return self._run_case(case, comp)
        except Exception as e:  # noqa: BLE001 - a grader fault costs this test, and says so
            return scoring.Result(case.name, case.id, case.kind, 0.0, case.points,
                                  f"0 points: grader error ({type(e).__name__}: {e}); please tell the lecturer",
                                  case.visibility, 0.0, "grader_error")

    # ---- the whole submission
    def grade(self, submission_dir) -> Report:
        """Grade the submission in ``submission_dir``; never raises for the submission's sake.

        Parameters
        ----------
        submission_dir : path
            Folder holding the student's file (``assignment.student_file``; a single ``.glsl``
            file of another name, or one in a subfolder, is accepted with a note).

        Returns
        -------
        Report
            One scored :class:`~glfx.grading.scoring.Result` per test, the compile output, the
            wall-clock time and the peak memory of this process and of its test children.
        """
        t0 = time.perf_counter()
        a = self.assignment
        try:
            comp, notes = self._prepare(submission_dir)
        except compose.SubmissionError as e:
            return self._all_zero(submission_dir, str(e), t0)
        compiled = self._compile(comp)
        if compiled.status in ("compile_error", "crash", "memory", "timeout"):   # no test could run it either
            msg = compiled.message if compiled.status == "compile_error" else f"compiling it failed: {compiled.message}"
            return self._all_zero(submission_dir, msg, t0, notes)
        results = [self._safe_case(c, comp) for c in self.cases]
        ok = f"{a.student_file} compiles." + ("" if not notes else "\n" + "\n".join(notes))
        return self._report(submission_dir, results, ok, True, t0, notes)

    def _all_zero(self, submission_dir, message, t0, notes=()):
        why = message.splitlines()[0]
        results = [scoring.Result(c.name, c.id, c.kind, 0.0, c.points,
                                  f"0 points: not run, because {self.assignment.student_file} cannot be used: {why}",
                                  c.visibility, 0.0, "not_run") for c in self.cases]
        text = "\n".join([message, *notes])
        return self._report(submission_dir, results, text, False, t0, list(notes))

    def _report(self, submission_dir, results, compile_output, compiled, t0, notes):
        return Report(self.assignment.name, str(submission_dir), results, compile_output, compiled,
                      time.perf_counter() - t0,
                      resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, self.sandbox.children_peak_mb,
                      list(notes))


def compile_entry(report) -> dict:
    """The 0-point Gradescope test that shows whether the file compiled, and why not."""
    return {"name": COMPILE_TEST, "score": 0.0, "max_score": 0.0, "status": "passed" if report.compiled else "failed",
            "output": report.compile_output, "output_format": "text", "visibility": "visible"}
