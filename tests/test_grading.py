"""The assignments, ``glfx check`` and the autograder (glfx.grading).

The reference solution (glfx's own functions, submitted as a student would) must score full
marks on every public and hidden test, and the untouched scaffold 0 on every one; each injected
fault must score what it should, within its time limit, with a message that helps: a compile
error, an endless loop, NaN output, eta inverted, the slide's Schlick exponent and the slide's k
with the extra factor n. results.json must be valid whatever the submission does, and hidden
tests must not leak. (The sandbox's battery of tricks and its memory limits:
test_grading_sandbox.py; fair scores: test_grading_scores.py; Gradescope and the student
edition: test_grading_edition.py.)
"""
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from glfx import glsl, shaderlib
from glfx.errors import ShaderError
from glfx.grading import compose, edition, gradescope, registry, spec
from glfx.grading import cli as gcli
from glfx.grading.grader import Grader, Sources, sources
from glfx.grading.sandbox import Sandbox

from grading_helpers import ROOT, PytestSandbox, box, by_name, reference_text, replaced, submit, valid_results  # noqa: F401


# ----------------------------------------------------------------------------- reference

@pytest.mark.parametrize("name", list(registry.ASSIGNMENTS))
def test_reference_scores_full_marks_and_the_scaffold_zero_everywhere(box, tmp_path, name):
    a = registry.get(name)
    src = sources(a)
    assert src.hidden is not None, "the checkout's hidden tests must be found"
    g = Grader(a, src, sandbox=box, timeout_s=30)
    rep = g.grade(submit(tmp_path, a, reference_text(a)))
    assert rep.compiled, rep.compile_output
    bad = [f"{r.name}: {r.output}" for r in rep.results if not r.passed]
    assert not bad, "\n".join(bad)
    assert rep.score == rep.max_score > 0
    assert any(c.hidden for c in g.cases) and any(not c.hidden for c in g.cases)
    valid_results(gradescope.results(rep))
    stub = g.grade(submit(tmp_path, a, a.scaffold.read_text(), name="scaffold"))
    assert stub.compiled, stub.compile_output
    assert [r.name for r in stub.results if r.score != 0] == []              # every test, public and hidden
    assert all(r.outcome == "placeholder" and "placeholder" in r.output for r in stub.results)


@pytest.mark.parametrize("name", list(registry.ASSIGNMENTS))
def test_lesson_links_to_its_assignment(name):
    a = registry.get(name)
    assert (ROOT / a.lesson).is_file(), a.lesson
    assert f"assignments/{name}" in (ROOT / a.lesson).read_text()


@pytest.mark.parametrize("name", list(registry.ASSIGNMENTS))
def test_scaffold_declares_the_assigned_functions(name):
    a = registry.get(name)
    text = a.scaffold.read_text()
    assert "TODO" in text
    assert not compose.missing_functions(a, text) and not compose.signature_mismatches(a, text)
    for f in ("README.md", "tests.toml"):
        assert (a.folder / f).is_file()
    assert set(a.standins) == set(a.functions)
    support_includes = [ln.split('"')[1] for ln in compose.support(a).splitlines() if ln.startswith("#include")]
    assert set(support_includes) <= set(a.includes)          # the support may include what the student may


# ----------------------------------------------------------------------------- faults

def test_compile_error_names_the_students_file_and_line(box, tmp_path):
    a = registry.get("fresnel")
    text = replaced(a, "    float ct = sqrt(k);\n", "    float ct = sqrt(k)\n")
    line = text.splitlines().index("    float ct = sqrt(k)") + 1
    rep = Grader(a, sources(a), sandbox=box).grade(submit(tmp_path, a, text))
    assert not rep.compiled and rep.score == 0
    assert f"fresnel.glsl:{line + 1}:" in rep.compile_output          # reported at the next token
    assert f"line {line} does not end in ';'" in rep.compile_output   # the line at fault, quoted
    assert f"{line} | float ct = sqrt(k)" in rep.compile_output
    assert all(r.score == 0 and "not run" in r.output for r in rep.results)
    data = gradescope.results(rep)
    valid_results(data)
    assert data["tests"][0]["status"] == "failed" and "fresnel.glsl:" in data["tests"][0]["output"]


LONG_LOOP = """#define S8 x = sin(x) + c; x = sin(x) + c; x = sin(x) + c; x = sin(x) + c; \\
           x = sin(x) + c; x = sin(x) + c; x = sin(x) + c; x = sin(x) + c;
#define S64 S8 S8 S8 S8 S8 S8 S8 S8
float fresnel_schlick(float cos_i, float n1, float n2) {
    float x = cos_i, c = n1;
    for (int i = 0; i < 100000000; i++) { S64 S64 S64 S64 S64 S64 S64 S64 }
    return x;
}
"""


def _exact_only(a):
    """The reference chunk without its fresnel_schlick (the function's body, braces matched)."""
    text = reference_text(a)
    (start, end), = compose.function_spans(text)["fresnel_schlick"]
    return text[:start] + text[end:]


def test_endless_loop_is_killed_and_scores_zero_alone(box, tmp_path):
    a = registry.get("fresnel")
    text = LONG_LOOP + _exact_only(a)
    g = Grader(a, Sources(a.public_tests, None, Path(os.environ["GLFX_CACHE"]) / "fresnel"), sandbox=box,
               timeout_s=2.0, only="air to glass")
    rep = g.grade(submit(tmp_path, a, text))
    res = by_name(rep)
    hung = res["fresnel_schlick, air to glass"]
    assert hung.score == 0 and hung.outcome == "timeout" and "time limit" in hung.output
    assert hung.wall_s < 2.0 + 1.5
    assert res["fresnel_exact, air to glass"].passed          # the other tests are still scored
    valid_results(gradescope.results(rep))


def test_loop_without_exit_is_explained(box, tmp_path):
    a = registry.get("fresnel")
    text = ("float fresnel_schlick(float cos_i, float n1, float n2) {\n    float r0 = (n1 - n2) / (n1 + n2);\n"
            "    r0 *= r0;\n    float c = clamp(cos_i, 0.0, 1.0);\n    for (;;) { r0 += 1e-7; }\n    return r0;\n}\n"
            + _exact_only(a))
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, only="schlick, air to glass").grade(
        submit(tmp_path, a, text))
    (r,) = rep.results
    assert r.score == 0 and "never returns" in r.output and "endless loop" in r.output
    # with an early return left (here total internal reflection), the compiler keeps only that one
    text = replaced(a, "    float x = clamp(1.0 - c, 0.0, 1.0);", "    for (;;) { }\n    float x = clamp(1.0 - c, 0.0, 1.0);")
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, only="schlick, air to glass").grade(
        submit(tmp_path, a, text, name="early"))
    (r,) = rep.results
    assert r.score == 0 and "never ends" in r.output, r.output


def test_nan_output_scores_zero_with_a_message(box, tmp_path):
    a = registry.get("fresnel")
    text = replaced(a, "    return clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0);",
                    "    return sqrt(ci - 2.0) * 0.5 * (rs * rs + rp * rp);")
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, detail=True).grade(submit(tmp_path, a, text))
    res = by_name(rep)
    nan = res["fresnel_exact, air to glass"]
    assert nan.score == 0 and "NaN" in nan.output and "cos_i=" in nan.output
    assert res["glass sphere rendered with fresnel='exact'"].score == 0
    assert "NaN" in res["glass sphere rendered with fresnel='exact'"].output
    assert res["fresnel_schlick, air to glass"].passed
    assert res["glass sphere rendered with fresnel='schlick'"].passed
    valid_results(gradescope.results(rep))


def test_slides_schlick_exponent_is_recognised(box, tmp_path):
    a = registry.get("fresnel")
    text = replaced(a, "    return r0 + (1.0 - r0) * x2 * x2 * x;",
                    "    return r0 + pow(1.0 - r0, 5.0) * pow(cos_i, 5.0);")
    g = Grader(a, sources(a), sandbox=box, only="schlick")
    rep = g.grade(submit(tmp_path, a, text))
    res = by_name(rep)
    schlick = [r for r in rep.results
               if r.kind == "function" and "schlick" in r.name and "total internal" not in r.name]
    assert schlick and all("(1 - R0)^5 cos^5" in r.output for r in schlick if not r.passed)
    assert res["fresnel_schlick, air to glass"].score < 0.05 * 2          # wrong on almost every row
    diamond = res["fresnel_schlick, diamond to air, both sides of the critical angle"]
    assert 0.3 * 2 < diamond.score < 0.9 * 2                              # right where TIR gives 1: partial credit
    assert res["glass sphere rendered with fresnel='schlick'"].score < 0.5 * 2
    again = Grader(a, sources(a), sandbox=box, only="sphere rendered with fresnel='schlick'").grade(
        submit(tmp_path, a, text, name="again"))
    assert [(r.name, r.score, r.measured) for r in again.results] == \
        [(r.name, r.score, r.measured) for r in rep.results if r.name == "glass sphere rendered with fresnel='schlick'"]


def test_eta_inverted_is_recognised(box, tmp_path):
    a = registry.get("refract")
    text = replaced(a, "vec3 refract_bec97(vec3 L, vec3 N, float n) {\n",
                    "vec3 refract_bec97(vec3 L, vec3 N, float n) {\n    n = 1.0 / n;\n")
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, detail=True).grade(submit(tmp_path, a, text))
    res = by_name(rep)
    r = res["air to glass (n = 1/1.5), random normals and angles"]
    assert r.score == 0 and "n inverted" in r.output and "Worst row" in r.output
    assert res["glass sphere (refraction through the front surface)"].score == 0
    assert rep.score <= 1.0
    valid_results(gradescope.results(rep))


def test_slides_k_with_the_extra_factor_n_is_recognised(box, tmp_path):
    a = registry.get("refract")
    text = replaced(a, "    float k = sqrt(radicand);", "    float k = n * sqrt(radicand);")
    g = Grader(a, sources(a), sandbox=box)
    g.cases = [c for c in g.cases if c.kind == "function"]
    rep = g.grade(submit(tmp_path, a, text))
    refracting = [r for r in rep.results if r.kind == "function" and "total internal" not in r.name]
    res = by_name(rep)
    for name in ("air to glass (n = 1/1.5), random normals and angles", "glass to air (n = 1.5) below the critical "
                 "angle", "air to water, random normals and angles", "air to diamond, near grazing"):
        assert res[name].score < 0.05 * res[name].max_score, res[name].output      # wrong wherever it refracts
    assert res["normal incidence and n = 1 (no bending)"].score == 0.5            # right where n = 1: per row
    assert any("extra factor n" in r.output for r in refracting)
    hidden = [r for r in rep.results if r.visibility != "visible"]
    assert hidden and not any("Worst row" in r.output or "expected (" in r.output for r in hidden)


def test_wrap_without_the_one_plus_w_division_is_recognised(box, tmp_path):
    a = registry.get("subsurface")
    text = replaced(a, "    return max((n_dot_l + w) / (1.0 + w), 0.0);", "    return max(n_dot_l + w, 0.0);")
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, detail=True).grade(submit(tmp_path, a, text))
    res = by_name(rep)
    for name in ("wrap_diffuse, w = 0.5, all of N.L", "wrap_diffuse, random wrap amounts"):
        assert res[name].score < 0.4 * res[name].max_score and "Divide by (1 + w)" in res[name].output, \
            res[name].output                                 # the dark side (0) is right: partial credit per row
    assert res["wrap_diffuse, w = 0 is Lambert"].passed                     # w = 0 cannot tell
    scene = res["wax sphere lit from behind and to the side (sss = wrap)"]
    assert scene.score < scene.max_score
    valid_results(gradescope.results(rep))


def test_caustics_eta_inverted_is_recognised(box, tmp_path):
    a = registry.get("caustics")
    text = replaced(a, "    vec3 T = refract(light_dir, N, eta);", "    vec3 T = refract(light_dir, N, 1.0 / eta);")
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, detail=True).grade(submit(tmp_path, a, text))
    landing = [r for r in rep.results if r.kind == "function" and "facing away" not in r.name]
    assert landing and all(r.score < 0.05 * r.max_score and "eta looks inverted" in r.output for r in landing)
    (scene,) = [r for r in rep.results if r.kind == "scene"]
    assert scene.score == 0 and "SSIM" in scene.output
    valid_results(gradescope.results(rep))


def test_missing_file_bad_include_and_garbage_still_give_valid_results(box, tmp_path):
    a = registry.get("fresnel")
    g = Grader(a, sources(a, include_hidden=False), sandbox=box)
    empty = tmp_path / "empty"
    empty.mkdir()
    rep = g.grade(empty)
    assert not rep.compiled and "fresnel.glsl is missing" in rep.compile_output
    valid_results(gradescope.results(rep))
    leak = submit(tmp_path, a, '#include "../../grading/hidden/fresnel/tests.toml"\n' + reference_text(a), "leak")
    rep = g.grade(leak)
    assert not rep.compiled and "not allowed" in rep.compile_output and "seed" not in rep.compile_output
    assert "fresnel.glsl:1:" in rep.compile_output
    (tmp_path / "bin").mkdir()
    (tmp_path / "bin" / "fresnel.glsl").write_bytes(bytes(range(256)) * 4)
    rep = g.grade(tmp_path / "bin")
    assert not rep.compiled and "UTF-8" in rep.compile_output
    valid_results(gradescope.results(rep))


def test_compile_that_runs_out_of_time_scores_zero_without_running_the_tests(box, tmp_path):
    from glfx.grading.sandbox import Outcome

    class SlowCompiler:                          # a compiler hang (a preprocessor bomb), as the sandbox sees it
        children_peak_mb, children_died, runs = 0.0, 0, []

        def run(self, job, timeout_s, memory_mb=None, **kw):
            self.runs.append(job["kind"])
            return Outcome("timeout", message=f"stopped after {timeout_s:g} s (the time limit)", wall_s=timeout_s)
    a = registry.get("fresnel")
    from glfx.grading import references
    references.build(a, spec.load(a.public_tests), sources(a, include_hidden=False).data, box)
    slow = SlowCompiler()
    rep = Grader(a, sources(a, include_hidden=False), sandbox=slow).grade(submit(tmp_path, a, reference_text(a)))
    assert slow.runs == ["compile_chunk"] and not rep.compiled and rep.score == 0
    assert all(r.outcome == "not_run" and "time limit" in r.output for r in rep.results)
    valid_results(gradescope.results(rep))


def test_child_memory_limit_gives_an_outcome_not_an_exception(box):
    case = spec.load(registry.get("fresnel").public_tests)[-1]
    from glfx.grading.references import scene_job
    deaths = box.children_died
    out = box.run(scene_job(case, None, registry.get("fresnel")), timeout_s=20, memory_mb=8)
    assert out.status in ("memory", "crash", "error") and out.message
    assert box.children_died == deaths + (out.status != "error")


# ----------------------------------------------------------------------------- shaderlib, spec

def test_override_compile_error_names_the_override_file_and_line(gl, tmp_path):
    f = tmp_path / "broken.glsl"
    f.write_text("float fresnel_exact(float cos_i, float n1, float n2) {\n    return cos_i +;\n}\n"
                 "float fresnel_schlick(float cos_i, float n1, float n2) { return 0.0; }\n")
    with shaderlib.overridden({"optics/fresnel.glsl": f}):
        with pytest.raises(ShaderError) as e:
            glsl.evaluate("fresnel_exact", cos_i=np.zeros(2), n1=1.0, n2=1.5)
    assert e.value.chunk == str(f) and e.value.line == 2


def test_spec_errors_name_the_file_and_field(tmp_path):
    p = tmp_path / "tests.toml"
    p.write_text('[[test]]\nname = "x"\nkind = "function"\nfunction = "f"\ninputs.a = 1.0\n'
                 'bands = [[1e-3, 0.5], [1e-4, 1.0]]\n')
    with pytest.raises(spec.SpecError, match="bands thresholds must be strictly increasing"):
        spec.load(p)
    p.write_text('[[test]]\nname = "x"\nkind = "movie"\n')
    with pytest.raises(spec.SpecError, match="kind must be one of"):
        spec.load(p)


def test_inputs_are_seeded_unit_and_on_the_float32_grid():
    case = spec.load(registry.get("refract").public_tests)[0]
    params = [("vec3", "L"), ("vec3", "N"), ("float", "n")]
    a, b = spec.make_inputs(case, params), spec.make_inputs(case, params)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert np.allclose(np.linalg.norm(a["L"], axis=-1), 1, atol=1e-6)
    assert np.all(np.sum(a["L"] * a["N"], -1) >= 0.0)
    assert np.array_equal(a["L"], a["L"].astype(np.float32).astype(np.float64))


# ----------------------------------------------------------------------------- security, packaging

def _hidden_markers():
    """Hidden test names, and their ``seed = N`` lines that no public test file shares."""
    names = []
    for a in registry.ASSIGNMENTS.values():
        names += [c.name for c in spec.load(a.hidden_tests(), hidden=True) if len(c.name) >= 16]
        public = a.public_tests.read_text()
        names += [ln.strip() for ln in a.hidden_tests().read_text().splitlines()
                  if ln.startswith("seed =") and ln.strip() not in public]
    return names


def _texts(root):
    for p in Path(root).rglob("*"):
        if p.is_file() and p.suffix in (".py", ".glsl", ".toml", ".md", ".txt", ".json", ".html", ".ipynb", ""):
            try:
                yield p, p.read_text()
            except UnicodeDecodeError:
                continue


def test_hidden_tests_are_not_in_the_package_or_the_student_folder(box, tmp_path):
    import glfx
    markers = _hidden_markers()
    assert len(markers) > 10
    pkg = Path(glfx.__file__).resolve().parent
    for p, text in _texts(pkg):
        hit = [m for m in markers if m in text]
        assert not hit, f"hidden test {hit[0]!r} appears in {p}"
    assert not list(pkg.rglob("hidden*")), "no hidden folder may live inside the package"
    public = [registry.assignments_root(), ROOT / "lessons", ROOT / "README.md"]   # what students read
    for p, text in [t for root in public for t in (_texts(root) if root.is_dir() else [(root, root.read_text())])]:
        hit = [m for m in markers if m in text]
        assert not hit, f"hidden test {hit[0]!r} appears in {p}, which students read"
    out = tmp_path / "student"
    gcli.export("fresnel", out)
    assert (out / "fresnel.glsl").is_file() and list((out / "expected").glob("p*.npz"))
    assert not list((out / "expected").glob("h*"))
    for p, text in _texts(out):
        assert not any(m in text for m in markers), p


BLOCKER = """import sys
BLOCKED = set({blocked!r})
class _Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"{{name}} is not in the autograder's requirements.txt")
        return None
sys.meta_path.insert(0, _Blocker())
"""


def _not_locked(locked):
    """Top-level modules of the distributions installed here that the lock leaves out."""
    import importlib.metadata as md
    keep = {"glfx", "pip", "setuptools", "wheel", "_distutils_hack", "pkg_resources"}
    out = set()
    for module, dists in md.packages_distributions().items():
        names = {d.lower().replace("_", "-") for d in dists}
        if module not in keep and not names & (locked | {"glfx"}) and not module.startswith("_"):
            out.add(module)
    return out


def test_package_zip_grades_from_the_bundle(box, tmp_path):
    a = registry.get("beer_lambert")
    z = gradescope.package(a, tmp_path / "dist", box)
    with zipfile.ZipFile(z) as f:
        names = set(f.namelist())
        f.extractall(tmp_path / "bundle")
        assert (f.getinfo("run_autograder").external_attr >> 16) & 0o111    # executable
    assert {"setup.sh", "run_autograder", "requirements.txt", "grading/public.toml", "grading/hidden.toml"} <= names
    assert any(n.startswith("grading/data/h") for n in names) and "glfx-src/pyproject.toml" in names
    assert not any(n.startswith("glfx-src/grading/hidden") or "/hidden/" in n or "/correct/" in n for n in names)
    from glfx.context import INSTALL_HINT
    setup = (tmp_path / "bundle" / "setup.sh").read_text()
    apt = setup.split("apt-get install", 1)[1].split("\n")[0].split()
    needed = INSTALL_HINT.split("apt-get install -y", 1)[1].split("\n")[0].split()
    assert set(needed) <= set(apt), f"setup.sh lacks {set(needed) - set(apt)} (Mesa's EGL on Gradescope's Ubuntu)"
    lock = [ln for ln in (tmp_path / "bundle" / "requirements.txt").read_text().splitlines() if not ln.startswith("#")]
    assert lock == gradescope.requirements_lock() and all("==" in ln for ln in lock)      # pinned, from here
    names_locked = {ln.split("==")[0].lower() for ln in lock}
    assert {"numpy", "moderngl", "trimesh", "scikit-image"} <= names_locked
    assert not names_locked & {"matplotlib", "openexr", "imagecodecs", "pytest", "rtree"}  # not used by grading
    pip = [ln for ln in setup.splitlines() if "/bin/pip" in ln]
    assert len(pip) == 1 and "--no-deps" in pip[0] and "requirements.txt" in pip[0]   # the lock and nothing else
    # run_autograder itself, with Gradescope's folders and interpreter mapped into tmp_path, and every
    # installed distribution that is not in the lock made unimportable (in every process of the run)
    gs = tmp_path / "autograder"
    submit(gs, a, reference_text(a), name="submission")
    blocker = tmp_path / "blocker"
    blocker.mkdir()
    (blocker / "sitecustomize.py").write_text(BLOCKER.format(blocked=sorted(_not_locked(names_locked))))
    script = (tmp_path / "bundle" / "run_autograder").read_text().replace("/opt/glfx/bin/python", sys.executable)
    script = script.replace("PYTHONPATH=/autograder/source/glfx-src", f"PYTHONPATH={blocker}:/autograder/source/glfx-src")
    script = script.replace("/autograder/source", str(tmp_path / "bundle")).replace("/autograder", str(gs))
    proc = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=300)
    results = gs / "results" / "results.json"
    data = json.loads(results.read_text())
    valid_results(data)
    assert proc.returncode == 0 and data["tests"][0]["name"] == "Your file compiles", proc.stderr[-2000:]
    assert gradescope.total_score(data) == sum(t["max_score"] for t in data["tests"]) > 0
    assert "test processes that died: 0" in proc.stderr
    assert any(t["visibility"] == "after_due_date" for t in data["tests"])


def test_batch_grades_a_folder_with_two_workers(box, tmp_path):
    a = registry.get("thickness")
    small = tmp_path / "tests.toml"
    text = a.public_tests.read_text()
    small.write_text(text[:text.index("[[test]]\nname = \"absorbing glass sphere")])
    src = Sources(small, None, tmp_path / "data")
    root = tmp_path / "subs"
    for name, body in (("good", reference_text(a)), ("stub", a.scaffold.read_text()),
                       ("broken", "float two_pass_thickness(float a, float b, float c) { return a +; }\n")):
        submit(root, a, body, name)
    from glfx.grading import batch
    summary = batch.grade_batch("thickness", root, 2, tmp_path / "results", src)
    rows = {r["submission"]: r for r in summary["submissions"]}
    assert rows["good"]["score"] == rows["good"]["max_score"] == 5
    assert rows["stub"]["score"] == 0 and rows["broken"]["score"] == 0
    assert all(r["latency_s"] > 0 and r["children_died"] == 0 for r in rows.values())
    assert summary["children_died"] == 0 and summary["workers_died"] == 0
    for name in rows:
        valid_results(json.loads((tmp_path / "results" / f"{name}.json").read_text()))


# ----------------------------------------------------------------------------- check, edition, CLI

def test_check_writes_images_and_a_report(box, tmp_path, capsys, monkeypatch):
    # glfx check runs in pytest's process here: its sandbox budget follows pytest's own memory
    monkeypatch.setattr("glfx.grading.grader.Sandbox", PytestSandbox)
    a = registry.get("envmap")
    d = submit(tmp_path, a, reference_text(a))
    shutil.copy(a.public_tests, d / "tests.toml")
    code = gcli.check_main([str(d), "--only", "background"])
    out = capsys.readouterr().out
    assert code == 0 and "PASS" in out and "Total:" in out
    (sub,) = [p for p in (d / "check").iterdir() if p.is_dir()]
    want = {"actual.png", "expected.png", "diff.png", "ssim.png"}
    if importlib.util.find_spec("flip_evaluator") is not None:  # FLIP maps where the package is installed
        want.add("flip.png")
    assert want <= {p.name for p in sub.iterdir()}
    assert "background" in (d / "check" / "index.html").read_text()


def test_grade_list_and_usage_errors(capsys):
    assert gcli.grade_main(["--list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in registry.ASSIGNMENTS)
    assert gcli.grade_main(["somewhere"]) == 2
    assert gcli.grade_main(["somewhere", "--assignment", "nope"]) == 2
    assert "no assignment named 'nope'" in capsys.readouterr().err


def test_grading_without_hidden_tests_warns(tmp_path, capsys):
    args = gcli._grade_parser().parse_args(["x", "--assignment", "fresnel", "--hidden-dir", str(tmp_path)])
    src = gcli._sources(args, registry.get("fresnel"))
    assert src.hidden is None
    assert "only the public tests are scored" in capsys.readouterr().err
    args = gcli._grade_parser().parse_args(["x", "--assignment", "fresnel", "--public-only"])
    gcli._sources(args, registry.get("fresnel"))
    assert capsys.readouterr().err == ""                  # asked for: no warning


def test_student_edition_renders_with_the_students_files(gl, tmp_path):
    a = registry.get("fresnel")
    d = tmp_path / "students"
    (d / "fresnel").mkdir(parents=True)
    (d / "fresnel" / a.student_file).write_text(a.scaffold.read_text())
    try:
        assert edition.use(d) == ["optics/fresnel.glsl"]
        assert np.all(glsl.evaluate("fresnel_exact", cos_i=np.array([1.0]), n1=1.0, n2=1.5) == 0.0)
    finally:
        shaderlib.clear_overrides()
    assert np.allclose(glsl.evaluate("fresnel_exact", cos_i=np.array([1.0]), n1=1.0, n2=1.5), 0.04, atol=1e-6)
    code = ("import numpy as np; from glfx import glsl; "
            "print(float(glsl.evaluate('fresnel_exact', cos_i=np.array([1.0]), n1=1.0, n2=1.5)[0]))")
    env = {**os.environ, edition.ENV: str(d)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert float(out.stdout.strip()) == 0.0
