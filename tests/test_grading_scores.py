"""Scores that are fair and mean something.

Correct work gets full marks however it is written (a BOM and Windows line breaks, acos or atan,
the lesson's sin/tan Fresnel, Cook and Torrance's form...), because every band is derived from
a family of correct float32 formulations; an error confined to part of the domain loses part of
the points (per row); the untouched scaffold gets nothing (test_grading.py); hard-coding a
constant fails a public test; recognised mistakes get a hint; a file that cannot be used is
named and never reported as compiling.
"""
import numpy as np
import pytest

from glfx.grading import calibrate, gradescope, references, registry, scoring, spec
from glfx.grading.grader import Grader, sources
from glfx.grading.sandbox import Outcome

from grading_helpers import ROOT, box, by_name, reference_text, replaced, submit, valid_results  # noqa: F401


def score_texts(box, a, texts, *, include_hidden=False, detail=True):
    """``{name: {test name: Result}}``: the function tests of ``a`` scored for each GLSL text, each
    text evaluated in one child (as calibrate does), scored exactly as the grader scores."""
    src = sources(a, include_hidden=include_hidden)
    cases = [c for c in src.cases() if c.kind == "function"]
    references.build(a, cases, src.data, box)
    out = {}
    for name, text in texts.items():
        values = calibrate.evaluate(a, text, cases, src.data, box, name)
        out[name] = {c.name: scoring.score_function(a, c, references.load(src.data, a, c), Outcome("ok", values[c.id]),
                                                    detail=detail) for c in cases}
    return out


# ----------------------------------------------------------------------------- correct work

def test_bom_windows_line_breaks_and_form_feeds_get_full_marks(box, tmp_path):
    a = registry.get("envmap")
    text = "\ufeff" + reference_text(a).replace("\n", "\r\n").replace("\r\n\r\nvec3 latlong_dir", "\r\n\f\r\nvec3 latlong_dir")
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, only="latlong_").grade(
        submit(tmp_path, a, text.encode("utf-8")))
    assert rep.compiled, rep.compile_output
    assert rep.score == rep.max_score, [(r.name, r.output) for r in rep.results if not r.passed]


@pytest.mark.parametrize("name", list(registry.ASSIGNMENTS))
def test_every_correct_formulation_gets_full_marks_and_bands_are_derived(box, name):
    """Each band is at least the family's worst error (beyond the input tolerance) times
    calibrate.MARGIN, and every member earns every point of every function test."""
    a = registry.get(name)
    fam = calibrate.family(a)
    assert len(fam) >= 3, f"{name}: the family needs glfx's answer and at least two other formulations"
    rows = calibrate.measure(a, box, texts=fam)
    short = [(r.test, r.band, r.suggested) for r in rows if r.band < r.suggested]
    assert not short, f"bands below the derived ones: {short}"
    lost = [(r.test, n, f) for r in rows for n, f in r.fractions.items() if f < 1.0]
    assert not lost, f"correct formulations losing points: {lost}"


def test_the_issues_examples_get_full_marks_in_the_grader(box, tmp_path):
    """The textbook acos lat-long lookup (18.5/21 on the landed code) and the lesson's corrected
    sin/tan Fresnel (23.1/27 there): the scenes, through the whole grader (every function test,
    public and hidden, is the family test's)."""
    for name, member in (("envmap", "acos"), ("fresnel", "sin_tan")):
        a = registry.get(name)
        g = Grader(a, sources(a, include_hidden=False), sandbox=box)
        g.cases = [c for c in g.cases if c.kind == "scene"]     # every function test: the family test above
        rep = g.grade(submit(tmp_path, a, calibrate.family(a)[member], name=name))
        assert rep.compiled and rep.score == rep.max_score, [(r.name, r.output) for r in rep.results if not r.passed]


# ----------------------------------------------------------------------------- scores that mean something

def _case(points=2.0, bands=((1e-5, 1.0), (1e-3, 0.5))):
    return spec.Case("t", "function", points, "visible", 10.0, 0, False, "p01_t", function="wrap_diffuse",
                     bands=list(bands))


def test_partial_credit_is_per_row():
    a = registry.get("subsurface")
    exp = np.linspace(0.0, 1.0, 8)
    got = exp.copy()
    got[5] += 5e-4                     # half a row
    got[6] += 1.0                      # nothing
    got[7] = np.nan                    # nothing, and said so
    data = {"expected": exp, "slack": np.zeros(8), "in_n_dot_l": exp, "in_w": np.zeros(8)}
    r = scoring.score_function(a, _case(), data, Outcome("ok", got), detail=True)
    assert r.score == pytest.approx(2.0 * (5 + 0.5) / 8, abs=1e-4), r.output
    assert "5 of 8 rows within" in r.output and "NaN" in r.output
    data["slack"] = np.where(np.arange(8) == 5, 1e-3, 0.0)    # an input-sensitive row: its error is forgiven
    assert scoring.score_function(a, _case(), data, Outcome("ok", got), detail=True).score == pytest.approx(1.5)


def test_an_error_in_part_of_the_domain_costs_part_of_the_points(box):
    a = registry.get("fresnel")
    # eta = 1 on the way out: no bending and no total internal reflection when n1 > n2
    tir = "    bool total_internal_reflection = a * si >= b;"
    wrong_leaving = replaced(a, tir, "    if (n1 > n2) { a = b; }\n" + tir)
    (res,) = score_texts(box, a, {"leaving": wrong_leaving}).values()
    both = res["fresnel_exact, random indices on both sides"]
    assert 0.3 * both.max_score < both.score < 0.7 * both.max_score, both.output    # about the rows with n1 < n2
    assert res["fresnel_exact, air to glass"].passed


HARD_CODED = {   # assignment -> {what is hard-coded: (old, new)} in glfx's answer
    "fresnel": {"r0 = 0.04": ("    float r0 = (a - b) / (a + b);\n    r0 *= r0;", "    float r0 = 0.04;"),
                "n2 = 1.5": ("float fresnel_exact(float cos_i, float n1, float n2) {\n",
                             "float fresnel_exact(float cos_i, float n1, float n2) {\n    n2 = 1.5;\n")},
    "refract": {"n = 1/1.5": ("    float w = n * dot(L, N);", "    n = 0.6666667;\n    float w = n * dot(L, N);")},
    "subsurface": {"w = 0.5": ("    return max((n_dot_l + w) / (1.0 + w), 0.0);",
                               "    return max((n_dot_l + 0.5) / 1.5, 0.0);")},
    "caustics": {"eta = 0.75": ("    vec3 T = refract(light_dir, N, eta);", "    vec3 T = refract(light_dir, N, 0.7501875);")},
    "beer_lambert": {"depth = 1": ("/ depth;", "/ 1.0;")},
    "thickness": {"camera outside": ("start_inside > 0.5 ? t_back : 0.0", "0.0")},
}


@pytest.mark.parametrize("name", list(HARD_CODED))
def test_hard_coding_a_constant_fails_a_public_test(box, name):
    a = registry.get(name)
    texts = {what: replaced(a, old, new) for what, (old, new) in HARD_CODED[name].items()}
    for what, res in score_texts(box, a, texts).items():
        assert any(not r.passed for r in res.values()), f"{name}: hard-coding {what} passes every public test"


MISTAKES = {   # (assignment, old, new, the hint it must get)
    "cos(theta_t) entering the denser medium": (
        "fresnel", "    if (n1 > n2) {                                        // leaving the denser medium: use theta_t\n"
                   "        float si = sqrt(max(1.0 - c * c, 0.0));\n"
                   "        bool total_internal_reflection = si >= b;         // a = 1: sin(theta_t) = si / b >= 1\n"
                   "        if (total_internal_reflection) return 1.0;\n"
                   "        float st = si / b;",
        "    if (true) {\n        float si = sqrt(max(1.0 - c * c, 0.0));\n"
        "        bool total_internal_reflection = a * si >= b;\n        if (total_internal_reflection) return 1.0;\n"
        "        float st = a * si / b;", "belongs to the way OUT"),
    "Schlick without the matched-index case": (
        "fresnel", "    if (abs(n1 - n2) <= 1e-6 * m) return 0.0;             // eta == 1: no interface, no rim\n"
                   "    float a = n1 / m;", "    float a = n1 / m;", "Equal indices"),
    "total internal reflection clamped with max(k, 0)": (
        "refract", "    if (total_internal_reflection) return vec3(0.0);\n    float k = sqrt(radicand);",
        "    float k = sqrt(max(radicand, 0.0));", "clamped away"),
    "the slide's k, then normalize()": (
        "refract", "    float k = sqrt(radicand);\n    return (w - k) * N - n * L;",
        "    float k = n * sqrt(radicand);\n    return normalize((w - k) * N - n * L);", "followed by normalize()"),
    "degrees for radians in the lookup": (
        "envmap", "0.5 + atan(d.x, -d.z) * INV_TWO_PI;\n    float v = atan(r, d.y) * INV_PI;",
        "0.5 + atan(d.x, -d.z) / 360.0;\n    float v = atan(r, d.y) / 180.0;", "look like degrees"),
    "degrees for radians in the direction": (
        "envmap", "    float phi = TWO_PI * (uv.x - 0.5);\n    float theta = PI * uv.y;",
        "    float phi = 360.0 * (uv.x - 0.5);\n    float theta = 180.0 * uv.y;", "look like degrees"),
}


def test_recognised_mistakes_get_their_hint(box):
    for what, (name, old, new, hint) in MISTAKES.items():
        a = registry.get(name)
        (res,) = score_texts(box, a, {what: replaced(a, old, new)}).values()
        missed = [r for r in res.values() if not r.passed]
        assert missed, f"{what}: every public test passes"
        assert any(hint in r.output for r in missed), (what, [r.output for r in missed])


# ----------------------------------------------------------------------------- files that cannot be used

class _Fails:
    """A sandbox whose every child ends with ``status``."""
    children_peak_mb, children_died = 0.0, 0

    def __init__(self, status):
        self.status = status

    def run(self, job, timeout_s, memory_mb=None, **kw):
        return Outcome(self.status, message=f"it went {self.status}")


@pytest.mark.parametrize("status", ["error", "signature", "nan", "crash", "memory", "timeout", "compile_error"])
def test_a_failed_compile_step_is_never_reported_as_compiling(box, tmp_path, status):
    a = registry.get("thickness")
    src = sources(a, include_hidden=False)
    references.build(a, src.cases(), src.data, box)
    rep = Grader(a, src, sandbox=_Fails(status)).grade(submit(tmp_path, a, reference_text(a)))
    assert not rep.compiled and "compiles" not in rep.compile_output and f"it went {status}" in rep.compile_output
    data = gradescope.results(rep)
    valid_results(data)
    assert data["tests"][0]["status"] == "failed" and gradescope.total_score(data) == 0


def test_empty_misnamed_and_ambiguous_files_are_named(box, tmp_path):
    a = registry.get("thickness")
    g = Grader(a, sources(a, include_hidden=False), sandbox=box, only="both faces drawn")
    for text in ("", "\n\n  \t\n", "// only a comment\n/* and another */\n"):
        rep = g.grade(submit(tmp_path, a, text, name=f"e{len(text)}"))
        assert not rep.compiled and "two_pass.glsl is empty" in rep.compile_output, rep.compile_output
    other = submit(tmp_path, a, reference_text(a), name="other", filename="My Thickness (1).glsl")
    rep = g.grade(other)
    assert rep.compiled and rep.score == rep.max_score
    assert rep.compile_output.startswith("My Thickness (1).glsl compiles.")
    assert "grading My Thickness (1).glsl instead (name it two_pass.glsl)" in rep.compile_output
    broken = submit(tmp_path, a, reference_text(a).replace("return 0.0;", "return 0.0", 1), name="b", filename="t.glsl")
    assert "t.glsl:" in g.grade(broken).compile_output                      # errors name the file it is
    two = submit(tmp_path, a, "x", name="two", filename="a.glsl")
    (two / "b.glsl").write_text("y")
    rep = g.grade(two)
    assert not rep.compiled and "no two_pass.glsl, and several .glsl files (a.glsl, b.glsl)" in rep.compile_output
    missing = g.grade(submit(tmp_path, a, "notes", name="none", filename="README.txt"))
    assert "two_pass.glsl is missing" in missing.compile_output and "README.txt" in missing.compile_output


def test_a_forbidden_built_in_is_refused_in_results(box, tmp_path):
    a = registry.get("refract")
    text = "vec3 refract_bec97(vec3 L, vec3 N, float n) {\n    return refract(-L, N, n);\n}\n"
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box).grade(submit(tmp_path, a, text))
    assert not rep.compiled and rep.score == 0
    assert "refract_bec97.glsl:2: refract is not allowed" in rep.compile_output and "forbids: refract" in rep.compile_output
