"""What students see: results.json before the deadline, and the student edition of glfx.

A probe submission that branches on a hidden test's parameter changes hidden scores only:
nothing Gradescope shows before the due date differs. The student edition holds no answer
(no float64 twin of an assigned function, no formula comment of the reference, no variant one
edit from the answer), ``glfx assignment export`` works in it, and its ``glfx check`` gives
exactly the grader's scores for the visible tests.
"""
import ast
import inspect
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import glfx
from glfx import shaderlib
from glfx.grading import compose, edition, gradescope, registry
from glfx.grading.grader import Grader, sources

from grading_helpers import ROOT, answers, bodies, box, distance, reference_text, submit, valid_results  # noqa: F401


# ----------------------------------------------------------------------------- results.json

PROBE = "    if (n1 == 1.0 && abs(n2 - 1.333) < 1e-6) return 0.5;      // the hidden test's water\n"


def test_a_probe_on_a_hidden_parameter_learns_nothing_before_the_deadline(box, tmp_path):
    a = registry.get("fresnel")
    text = reference_text(a)
    probe = text.replace("    float ci = clamp(cos_i, 0.0, 1.0);\n", PROBE + "    float ci = clamp(cos_i, 0.0, 1.0);\n", 1)
    probe = probe.replace("    float r0 = (a - b) / (a + b);\n", PROBE + "    float r0 = (a - b) / (a + b);\n", 1)
    assert probe.count(PROBE) == 2
    g = Grader(a, sources(a), sandbox=box, only="fresnel_")      # the function tests, public and hidden
    views, early, full = [], [], []
    for name, body in (("honest", text), ("probe", probe)):
        seen = []
        rep = g.grade(submit(tmp_path, a, body, name=name), on_visible=lambda r: seen.append(gradescope.results(r)))
        data = gradescope.results(rep)
        valid_results(data)
        full.append(data)
        views.append(gradescope.student_view(data))
        early.append(gradescope.student_view(seen[0]))
    assert views[0] == views[1]                       # everything visible before the due date is the same
    assert early[0] == early[1] == views[0]           # and it was all written before any hidden test ran
    assert gradescope.total_score(full[1]) < gradescope.total_score(full[0])    # the probe did change hidden tests
    assert "score" not in full[0] and "score" not in views[0]                     # Gradescope sums them, later
    shown = sum(t["max_score"] for t in views[0]["tests"])
    assert f"{shown:g} / {shown:g} points in the tests shown now" in views[0]["output"]
    later = gradescope.student_view(full[1], after_due_date=True)
    assert len(later["tests"]) == len(full[1]["tests"]) and later["score"] == gradescope.total_score(full[1])


# ----------------------------------------------------------------------------- the student edition

def _glsl_bodies(root: Path):
    for p in root.rglob("*"):
        if p.suffix in (".glsl", ".vert", ".frag", ".geom", ".comp") and p.is_file():
            for name, body in bodies(p.read_text()):
                yield p, name, body


@pytest.fixture(scope="module")
def built(box, tmp_path_factory):
    return edition.build(tmp_path_factory.mktemp("edition") / "glfx-student", sandbox=box)


def test_the_edition_holds_no_answer(built):
    pkg = built / "glfx"
    # GLSL: no function body within a few tokens of a reference answer (or of the slide's variant of one)
    known = answers()
    close = [(str(p.relative_to(pkg)), fn, key) for p, fn, body in _glsl_bodies(pkg / "shaders")
             for key, ans in known.items() if distance(body, ans, 3) <= 3]
    assert not close, f"function bodies within 3 tokens of an answer: {close}"
    # no formula comment of a reference chunk
    for a in registry.ASSIGNMENTS.values():
        mine = (pkg / "shaders" / a.chunk).read_text()
        for line in compose.reference_source(a.chunk).splitlines():
            comment = line.split("//", 1)[1].strip() if "//" in line else ""
            assert len(comment) < 16 or comment not in mine, f"{a.chunk} keeps the comment {comment!r}"
    # Python: no function whose body is a twin's that the edition withholds, nor a helper only they used
    withheld = set()
    for path, names in edition._twins_to_rewrite().items():
        tree = ast.parse(path.read_text())
        helpers = edition._withheld_helpers(tree, set(names))
        withheld |= {ast.dump(ast.Module(n.body, [])) for n in tree.body
                     if isinstance(n, ast.FunctionDef) and (n.name in names or n.name in helpers)}
    assert len(withheld) >= 15
    for p in pkg.rglob("*.py"):
        for n in ast.walk(ast.parse(p.read_text())):
            if isinstance(n, ast.FunctionDef):
                assert ast.dump(ast.Module(n.body, [])) not in withheld, f"{p.relative_to(pkg)}: {n.name} keeps an answer"
    assert not [n for n in ast.walk(ast.parse((pkg / "grading" / "mistakes.py").read_text()))
                if isinstance(n, ast.FunctionDef)]
    assert (pkg / "data" / edition.MARKER).is_file()
    for a in registry.ASSIGNMENTS.values():
        shipped = {p.name for p in (pkg / "data" / "expected" / a.name).glob("p*.npz")}
        assert len(shipped) == len([1 for ln in a.public_tests.read_text().splitlines() if ln == "[[test]]"])


def test_no_program_includes_a_withheld_chunk():
    withheld = set(edition.withheld_chunks())
    assert {"optics/fresnel_polarised.glsl", "optics/fresnel_slide.glsl"} <= withheld

    def reach(name, seen):
        for line in compose.chunk_source(name).splitlines():
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if m and m.group(1) not in seen:
                seen.add(m.group(1))
                reach(m.group(1), seen)
        return seen
    for stage in [n for n in shaderlib.chunk_names() if n.startswith("programs/")]:
        assert not reach(stage, set()) & withheld, stage


EDITION_RUN = r"""
import json, sys
from pathlib import Path
import numpy as np
import glfx
from glfx import optics
from glfx.grading import cli, references, registry
assert references.STUDENT_EDITION and Path(glfx.__file__).resolve().is_relative_to(Path(sys.argv[1]).resolve())
out = Path(sys.argv[2])
for name in registry.ASSIGNMENTS:                      # export works for every assignment
    cli.export(name, out / name)
print(json.dumps({"scaffold_twin": float(optics.fresnel_exact(np.array([1.0]), 1.0, 1.5)[0])}))
try:
    optics.fresnel_s(np.array([1.0]), 1.0, 1.5)
except NotImplementedError as e:
    print(json.dumps({"withheld": str(e)}))
"""


def test_export_and_check_work_in_the_edition_and_score_as_the_grader(built, box, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(built)}
    env.pop("GLFX_HIDDEN_TESTS", None)
    out = subprocess.run([sys.executable, "-c", EDITION_RUN, str(built), str(tmp_path / "students")], env=env,
                         capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    said = [json.loads(ln) for ln in out.stdout.splitlines() if ln.startswith("{")]
    assert said[0]["scaffold_twin"] == 0.0                       # the twin is the edition's GLSL: the scaffold's 0
    assert "withheld from the student edition" in said[1]["withheld"]
    a = registry.get("fresnel")
    folder = tmp_path / "students" / "fresnel"
    text = reference_text(a).replace("    return r0 + (1.0 - r0) * x2 * x2 * x;",     # the slide's Schlick:
                                     "    return r0 + pow(1.0 - r0, 5.0) * pow(cos_i, 5.0);")   # partial scores
    (folder / a.student_file).write_text(text)
    check = subprocess.run([sys.executable, "-m", "glfx.grading.cli", "check", str(folder), "--no-report"], env=env,
                           capture_output=True, text=True, timeout=600, cwd=tmp_path)
    scores = {name.strip(): got for got, name in
              re.findall(r"^\s+(?:PASS|FAIL)\s+([\d.]+) / [\d.]+\s+(.+?)\s+\(\d", check.stdout, re.M)}
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box).grade(submit(tmp_path, a, text))
    grader = {r.name: f"{r.score:.2f}" for r in rep.results}
    assert scores == grader, check.stdout + check.stderr[-2000:]
    assert any(r.kind == "scene" for r in rep.results) and 0 < rep.score < rep.max_score
    assert "(1 - R0)^5 cos^5" in check.stdout                    # hints work without the mistakes' code
