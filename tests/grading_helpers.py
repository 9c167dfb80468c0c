"""Shared by the grading tests (test_grading*.py): one sandbox for the session, submissions,
glfx's own answers, and the results.json schema."""
import json
import os
import re
from pathlib import Path

import pytest

from glfx.grading import compose
from glfx.grading.sandbox import Sandbox

ROOT = Path(__file__).resolve().parent.parent
VIS = {"visible", "hidden", "after_due_date", "after_published"}


class PytestSandbox(Sandbox):
    """A sandbox whose grading process is pytest: by the time the grading tests run, the suite's
    own peak memory (GL contexts, limit tests' arrays) may be gigabytes, which a real grading
    process never holds. The budget is kept at that peak plus 4 GiB, so each child's allowance
    stays the same whatever ran before in the session."""

    def measure(self) -> dict:
        m = super().measure()
        self.budget_mb = m["budget_mb"] = m["parent_mb"] + m["server_mb"] + m["child_base_mb"] + 4096.0
        return m


@pytest.fixture(scope="session")
def box(gl, tmp_path_factory):
    """One fork server for the whole session and a private cache of expected results. Its memory
    budget is generous: the grading process is pytest itself here (the limits matching a
    platform are tested on a real grading process, test_grading_sandbox.py)."""
    old = os.environ.get("GLFX_CACHE")
    os.environ["GLFX_CACHE"] = str(tmp_path_factory.mktemp("grading-cache"))
    yield PytestSandbox(memory_mb=16384)
    if old is None:
        os.environ.pop("GLFX_CACHE", None)
    else:
        os.environ["GLFX_CACHE"] = old


def submit(tmp_path, a, text, name="sub", filename=None):
    d = tmp_path / name
    d.mkdir(parents=True, exist_ok=True)
    p = d / (filename or a.student_file)
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text)
    return d


def reference_text(a):
    """glfx's own answer, as a student would submit it."""
    return compose.reference_submission(a)


def replaced(a, old, new):
    text = reference_text(a)
    assert text.count(old) == 1, f"fault injection: {old!r} not (once) in glfx's {a.chunk}"
    return text.replace(old, new)


def by_name(report):
    return {r.name: r for r in report.results}


def valid_results(data):
    """Gradescope's results.json schema, as the autograder promises it."""
    json.loads(json.dumps(data, allow_nan=False))
    assert set(data) >= {"output", "tests", "visibility", "stdout_visibility"}
    if "score" in data:                      # left out while tests are hidden (Gradescope sums the tests)
        assert abs(data["score"] - sum(t["score"] for t in data["tests"])) < 1e-6
    else:
        assert any(t["visibility"] != "visible" for t in data["tests"])
    for t in data["tests"]:
        assert set(t) == {"name", "score", "max_score", "status", "output", "output_format", "visibility"}
        assert t["status"] in ("passed", "failed") and t["visibility"] in VIS and t["output_format"] == "text"
        assert 0.0 <= t["score"] <= t["max_score"] + 1e-9 and isinstance(t["output"], str)


def tokens(body: str):
    """GLSL tokens of a function body."""
    return re.findall(r"[A-Za-z_]\w*|\d+\.?\d*(?:[eE][+-]?\d+)?|\S", body)


def distance(a, b, limit):
    """Token edit distance of ``a`` and ``b``, or ``limit + 1`` once it must exceed ``limit``."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    prev = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        cur = [i] + [0] * len(b)
        for j, y in enumerate(b, 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (x != y))
        if min(cur) > limit:
            return limit + 1
        prev = cur
    return prev[-1]


def bodies(code: str):
    """``(function name, tokens of its body)`` of every function defined in GLSL ``code``."""
    code = compose.code_of(code)
    for name, spans in compose.function_spans(code).items():
        for a, b in spans:
            yield name, tokens(code[code.index("{", a) + 1:b - 1])


def answers():
    """``{"assignment:function": body tokens}`` of glfx's own assigned (and derived) functions."""
    from glfx.grading import registry
    out = {}
    for a in registry.ASSIGNMENTS.values():
        for name, body in bodies(compose.reference_source(a.chunk)):
            if name in a.functions or name in a.derived:
                out[f"{a.name}:{name}"] = body
    return out
