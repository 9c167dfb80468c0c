"""The bad-input battery (tests/bad_inputs.py) as tests: every bad input across the API, the CLI
and scene files is a clear error (glfx's own type or ValueError/TypeError/FileNotFoundError,
with a message that says what and why), and every valid edge input renders correctly (finite,
the object drawn, equal to a reference where the case has one). No case may be unclear (a
library's exception, a message without the why) or silent (black, NaN, a vanished object)."""
import warnings

import pytest

import bad_inputs

IDS = [c.id for c in bad_inputs.CASES]
assert len(IDS) == len(set(IDS)), "case ids must be unique"


def test_the_battery_is_at_least_the_issues_size():
    areas = {c.area for c in bad_inputs.CASES}
    assert len(bad_inputs.CASES) >= 302 and areas == {"api", "cli", "scenefile"}
    assert sum(c.expect == "render" for c in bad_inputs.CASES) >= 77


@pytest.mark.parametrize("case", bad_inputs.CASES, ids=IDS)
def test_case(gl, case, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got, detail = bad_inputs.classify(case, tmp_path)
    want = "clear" if case.expect == "error" else "correct"
    assert got == want, f"{case.area} case {case.id}: expected a {want} outcome, got {got}: {detail}"
