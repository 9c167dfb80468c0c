"""Grade one submission: read, check and compose the student's file, compile it once, then run
every test in its own child process and score it.

The same code serves ``glfx check`` (public tests, detailed messages, images kept) and
``glfx grade`` (public and hidden tests, results.json). Nothing here raises because of what a
submission does: a missing file, a compile error, a hang or a crash all become scored results.

The tests shown to students before the deadline (``visibility = "visible"``) run first, and
:meth:`Grader.grade` can hand their results over before any other test starts: nothing a
hidden test does (its time, a crash, a grader killed under it) can change what is visible.
"""
from __future__ import annotations

import resource
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import compose, references, registry, scoring, source, spec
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
    children_died: int = 0
    visible_time: float = 0.0
    finished: bool = True

    @property
    def score(self) -> float:
        return round(sum(r.score for r in self.results), 4)

    @property
    def max_score(self) -> float:
        return round(sum(r.max_score for r in self.results), 4)


def find_student_file(assignment, submission_dir) -> tuple[Path, str]:
    """The student's file in a submission folder, and a note if it was found by a looser rule
    (see :func:`glfx.grading.source.find`)."""
    path, _, note = source.find(assignment, submission_dir)
    return path, note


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
        self.settings = spec.load_settings(self.sources.public)
        self.sandbox = sandbox or Sandbox(memory_mb=self.settings.memory_mb)
        self.detail, self.keep_images, self.timeout_s = detail, keep_images, timeout_s
        self.cases = [c for c in self.sources.cases() if not only or only.lower() in c.name.lower()]
        if not self.cases:
            raise ValueError(f"no test of {self.assignment.name} has {only!r} in its name")
        for c in self.cases:
            unknown = [f for f in (c.function,) if c.kind == "function" and f not in self.assignment.functions]
            unknown += [f for f in c.functions if f not in self.assignment.functions]
            if unknown:
                raise spec.SpecError(f"test {c.name!r}: {unknown[0]} is not one of {self.assignment.name}'s functions "
                                     f"({', '.join(self.assignment.functions)})")
        self.standins = compose.standins(self.assignment.name)
        self.signatures = {f: references.reference_signature(self.assignment, f) for f in self.assignment.functions}
        if self.sources.build_missing:
            references.build(self.assignment, self.cases, self.sources.data, self.sandbox)

    # ---- the steps
    def _limits(self, case):
        return (self.timeout_s or case.timeout_s), (case.memory_mb or None)

    def _prepare(self, submission_dir):
        a = self.assignment
        student = source.load(a, submission_dir, forbid=self.settings.forbid)
        missing = compose.missing_functions(a, student.code)
        if missing:
            raise source.SubmissionError("; ".join(f"{student.display} does not define {f}(): it must define {sig}"
                                                   f" {{ ... }}" for f, sig in missing))
        wrong = compose.signature_mismatches(a, student.code)
        if wrong:
            raise source.SubmissionError("; ".join(f"{f} must be declared `{want}`; {student.display} declares "
                                                   f"`{got}`" for f, want, got in wrong))
        return compose.compose(a, student), list(student.notes)

    def _compile(self, comp) -> Outcome:
        job = {"kind": "compile_chunk", "composition": comp, "signatures": self.signatures, "standins": {}}
        return self.sandbox.run(job, timeout_s=min(self.timeout_s or 20.0, 20.0))

    def _job(self, case, data, comp):
        if case.kind == "scene":
            return references.scene_job(case, comp, self.assignment)
        ret, params = self.signatures[case.function]
        inputs = {k[3:]: v for k, v in data.items() if k.startswith("in_")}
        return {"kind": "function", "composition": comp, "function": case.function, "ret": ret,
                "params": params, "inputs": inputs, "standins": self.standins}

    def _run_case(self, case, comp) -> scoring.Result:
        data = references.load(self.sources.data, self.assignment, case, check_key=self.sources.build_missing)
        if data is None:
            return scoring.Result(case.name, case.id, case.kind, 0.0, case.points,
                                  "0 points: grader error: this test's expected results are missing from the "
                                  "grading bundle (rebuild it with glfx grade --package)", case.visibility)
        idle = [f for f in ((case.function,) if case.kind == "function" else
                            (case.functions or self.assignment.functions)) if f in comp.untouched]
        if idle:
            return scoring.untouched(case, idle)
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
    def grade(self, submission_dir, on_visible=None) -> Report:
        """Grade the submission in ``submission_dir``; never raises for the submission's sake.

        Parameters
        ----------
        submission_dir : path
            Folder holding the student's file (``assignment.student_file``; a single ``.glsl``
            file of another name, or one in a subfolder, is accepted with a note).
        on_visible : callable, optional
            Called with a :class:`Report` (``finished = False``) once the compile step and every
            visible test are scored, before any other test runs; the tests not yet run appear in
            it with 0 points.

        Returns
        -------
        Report
            One scored :class:`~glfx.grading.scoring.Result` per test, in the order of the test
            files, the compile output, the wall-clock time, the peak memory of this process and
            of its test children, and how many children died.
        """
        t0 = time.perf_counter()
        deaths0 = self.sandbox.children_died
        try:
            comp, notes = self._prepare(submission_dir)
        except source.SubmissionError as e:
            return self._all_zero(submission_dir, str(e), t0, deaths0=deaths0)
        compiled = self._compile(comp)
        if compiled.status != "ok":                 # whatever went wrong, no test could run it either
            msg = compiled.message if compiled.status == "compile_error" else \
                f"compiling it failed ({compiled.status}): {compiled.message}"
            return self._all_zero(submission_dir, msg, t0, notes, deaths0)
        ok = f"{comp.display} compiles." + ("" if not notes else "\n" + "\n".join(notes))
        results = {}
        visible = [c for c in self.cases if c.visibility == "visible"]
        for c in visible:
            results[c.id] = self._safe_case(c, comp)
        t_visible = time.perf_counter() - t0
        rest = [c for c in self.cases if c.visibility != "visible"]
        if on_visible is not None and rest:
            pending = {c.id: scoring.Result(c.name, c.id, c.kind, 0.0, c.points, "0 points: not graded (the grader "
                                            "stopped before this test)", c.visibility, 0.0, "not_run") for c in rest}
            on_visible(self._report(submission_dir, [results.get(c.id) or pending[c.id] for c in self.cases], ok, True,
                                    t0, notes, deaths0, t_visible, finished=False))
        for c in rest:
            results[c.id] = self._safe_case(c, comp)
        return self._report(submission_dir, [results[c.id] for c in self.cases], ok, True, t0, notes, deaths0,
                            t_visible)

    def _all_zero(self, submission_dir, message, t0, notes=(), deaths0=0):
        why = message.splitlines()[0]
        results = [scoring.Result(c.name, c.id, c.kind, 0.0, c.points,
                                  f"0 points: not run, because your file cannot be used: {why}",
                                  c.visibility, 0.0, "not_run") for c in self.cases]
        text = "\n".join([message, *notes])
        return self._report(submission_dir, results, text, False, t0, list(notes), deaths0,
                            time.perf_counter() - t0)

    def _report(self, submission_dir, results, compile_output, compiled, t0, notes, deaths0=0, t_visible=0.0,
                finished=True):
        return Report(self.assignment.name, str(submission_dir), results, compile_output, compiled,
                      time.perf_counter() - t0,
                      resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, self.sandbox.children_peak_mb,
                      list(notes), self.sandbox.children_died - deaths0, t_visible, finished)


def compile_entry(report) -> dict:
    """The 0-point Gradescope test that shows whether the file compiled, and why not."""
    return {"name": COMPILE_TEST, "score": 0.0, "max_score": 0.0, "status": "passed" if report.compiled else "failed",
            "output": report.compile_output, "output_format": "text", "visibility": "visible"}
