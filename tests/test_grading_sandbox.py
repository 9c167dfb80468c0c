"""The grading sandbox, tried as an attacker would.

A battery of include and preprocessor tricks (line continuations, every line break some tool
honours, ``#line``, ``#pragma``, ``#extension``, macros that build an include name, other
spellings of a chunk's name, conditional compilation, symbolic links, FIFOs...), each refused
with a message that names the file, the line and the reason; the include allow-list enforced
again where includes are resolved (a sealed override); compile logs that quote only the
student's own lines; and the whole grading process tree held below the platform's memory while
a macro bomb or a huge array does its worst. Grow the battery whenever a new trick is found.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from glfx import shaderlib
from glfx.errors import IncludeError, ShaderError
from glfx.grading import compose, gradescope, registry, source, spec
from glfx.grading.grader import Grader, sources
from glfx.grading.source import SubmissionError

from grading_helpers import ROOT, answers, bodies, box, by_name, distance, reference_text, submit, valid_results  # noqa: F401

FRESNEL = registry.get("fresnel")
SECRET = "glfx-sandbox-secret-line"     # what a leaked file would show


def check(text, a=FRESNEL, **kw):
    kw.setdefault("forbid", a.settings().forbid)
    return source.check(text, a.student_file, includes=a.includes, **kw)


BREAKS = {"cr": "\r", "vertical_tab": "\v", "form_feed": "\f", "file_separator": "\x1c", "group_separator": "\x1d",
          "record_separator": "\x1e", "nel": "\x85", "line_separator": "\u2028", "paragraph_separator": "\u2029"}

# (name, text, what the message must say); each text comes before glfx's own (correct) answer
TRICKS = [
    ("continuation_hides_a_block_comment", '// \\\n/*\n#include "../../grading/hidden/fresnel/tests.toml"\n// */\n',
     "fresnel.glsl:3: #include"),
    *[(f"line_break_{k}", f'float unused_{k};{c}#include "/etc/passwd"\n', "fresnel.glsl:2: #include")
      for k, c in BREAKS.items()],
    ("continued_include", '#inc\\\nlude "/etc/passwd"\n', "fresnel.glsl:1: #include"),
    ("absolute_path", '#include "/etc/passwd"\n', "name a chunk by its path"),
    ("parent_folders", '#include "../../../etc/passwd"\n', "name a chunk by its path"),
    ("own_chunk_under_another_spelling", '#include "./optics/fresnel.glsl"\n', "name a chunk by its path"),
    ("own_chunk_back_and_forth", '#include "optics/../optics/fresnel.glsl"\n', "name a chunk by its path"),
    ("own_chunk", '#include "optics/fresnel.glsl"\n', "may include only \"common/constants.glsl\""),
    ("another_chunk_with_the_answer", '#include "optics/fresnel_polarised.glsl"\n', "may include only"),
    ("a_file_of_the_submission", '#include "helper.glsl"\n', "may include only"),
    ("angle_brackets", "#include <optics/fresnel.glsl>\n", "write the chunk's name in quotes"),
    ("macro_builds_the_name", '#define F "optics/fresnel_polarised.glsl"\n#include F\n', "fresnel.glsl:1: a \""),
    ("macro_builds_the_name_unquoted", "#define F optics_fresnel\n#include F\n", "fresnel.glsl:2: #include F"),
    ("comment_inside_the_directive", '#/**/include "optics/fresnel_polarised.glsl"\n', "may include only"),
    ("include_in_a_macro_body", '#define X #include "optics/fresnel_polarised.glsl"\n', 'a "'),
    ("line", "#line 1 5\n", "#line renumbers"),
    ("line_marker", '# 1 "other.glsl"\n', "not a preprocessor directive"),
    ("pragma", "#pragma optimize(off)\n", "#pragma"),
    ("pragma_include", '#pragma include "optics/fresnel_polarised.glsl"\n', "#pragma"),
    ("extension", "#extension GL_ARB_shading_language_include : require\n", "#extension"),
    ("version", "#version 430 core\n", "#version"),
    ("conditional_on_the_stage", "#ifdef GLFX_STAGE_FRAGMENT\n#endif\n", "conditional compilation"),
    ("if_zero", '#if 0\n#include "/etc/passwd"\n#endif\n', "conditional compilation"),
    ("error", "#error stop\n", "#error"),
    ("unknown_directive", '#include_next "common/constants.glsl"\n', "not a directive a submission needs"),
    ("token_pasting", "#define CAT(a, b) a ## b\n", "token pasting"),
    ("reserved_macro", "#define GLFX_STAGE_FRAGMENT 1\n", "reserved"),
    ("stray_backslash", "float x_ = 1.0; \\ \n", "a backslash"),
    ("stray_quote", 'float y_ "s";\n', 'a "'),
    ("non_ascii", "float \u03b1 = 1.0;\n", "U+03B1"),
    ("zero_width_space", "float a\u200b = 1.0;\n", "U+200B"),
    ("bom_not_at_the_start", "float a_ = 1.0;\ufeff\n", "U+FEFF"),
    ("comment_never_closed", "/* never closed\n", "never closed"),
]


@pytest.mark.parametrize("name,trick,says", TRICKS, ids=[t[0] for t in TRICKS])
def test_trick_is_refused_with_a_clear_message(name, trick, says):
    with pytest.raises(SubmissionError) as e:
        check(trick + reference_text(FRESNEL))
    msg = str(e.value)
    assert says in msg, msg
    assert re.match(r"fresnel\.glsl(:\d+)?: ", msg) and ("not allowed" in msg or "never closed" in msg), msg


def test_forbidden_built_in_is_refused_even_through_a_macro():
    a = registry.get("refract")
    assert a.settings().forbid == ("refract",)
    for text in ("vec3 refract_bec97(vec3 L, vec3 N, float n) { return refract(-L, N, n); }\n",
                 "#define R refract\nvec3 refract_bec97(vec3 L, vec3 N, float n) { return R(-L, N, n); }\n",
                 "#define R(a, b, c) refr ## act(a, b, c)\nvec3 refract_bec97(vec3 L, vec3 N, float n) { return L; }\n"):
        with pytest.raises(SubmissionError, match=r"refract_bec97\.glsl:\d: .*not allowed"):
            check(text, a)
    check("// refract(-L, N, n) in a comment is fine\n" + reference_text(a), a)


def test_what_a_student_needs_is_accepted():
    ok = check('\ufeff#include "common/constants.glsl"   // PI\r\n#define SQ(x) ((x) * (x))\r\n'
               "#define LONG 1.0 + \\\r\n    2.0\r\n" + reference_text(FRESNEL).replace("\n", "\r\n"))
    assert ok.macros == ("SQ", "LONG") and "\r" not in ok.code and "PI" not in ok.code   # comments are gone
    comp = compose.compose(FRESNEL, ok)
    body = comp.text.split("\n")
    assert body[comp.student_lines:comp.student_lines + 2] == ["#undef SQ", "#undef LONG"]   # no macro leaks on
    assert "rs * rs + rp * rp" in comp.text and "fresnel_polarised" not in comp.text


def test_the_compiler_gets_exactly_the_checked_text(gl):
    """A sealed override reaches the driver normalised and without comments, so no comment or
    line break can hide a directive from the checks but not from the compiler."""
    comp = compose.compose(FRESNEL, check("// a comment\n/* and\nanother */\n" + reference_text(FRESNEL)))
    comp.install()
    try:
        text = shaderlib.expand("<t>", text='#version 430 core\n#include "optics/fresnel.glsl"\nvoid main() {}\n').text
    finally:
        shaderlib.clear_overrides()
    assert "a comment" not in text and "another" not in text and "rs * rs + rp * rp" in text


def test_allow_list_is_enforced_where_includes_resolve(tmp_path, monkeypatch):
    """Even text that never went through the checks (a sealed override installed directly) can
    include only what its allow-list names; no chunk name reaches outside the chunk root."""
    stage = '#version 430 core\n#include "optics/fresnel.glsl"\nvoid main() {}\n'
    bad = {'#include "optics/fresnel_polarised.glsl"': "may include only common/constants.glsl",
           '#include "/etc/passwd"': "is not a chunk name", '#include "./common/constants.glsl"': "is not a chunk name",
           '#include "../../etc/passwd"': "is not a chunk name", "#include F": "only #include \"family/file.glsl\"",
           "#line 3": "#line is not allowed", "#pragma debug(on)": "#pragma is not allowed"}
    for line, says in bad.items():
        shaderlib.override("optics/fresnel.glsl", f"float f_() {{ return 1.0; }}\n{line}\n", display="fresnel.glsl",
                           includes={"common/constants.glsl"})
        try:
            with pytest.raises(ShaderError, match=re.escape(says)) as e:
                shaderlib.expand("<t>", text=stage)
            assert "fresnel.glsl:2" in str(e.value)
        finally:
            shaderlib.clear_overrides()
    with pytest.raises(ValueError, match="may not include"):
        shaderlib.override("optics/fresnel.glsl", "float f_();\n", includes={"optics/fresnel.glsl"})
    # a nested include that leads back to the chunk being replaced meets the override, never glfx's answer
    shaderlib.override("envmap/latlong.glsl", '#include "envmap/environment.glsl"\nvec2 latlong_uv(vec3 d);\n',
                       display="latlong.glsl", includes={"envmap/environment.glsl"})
    try:
        with pytest.raises(IncludeError, match="include cycle: .*envmap/latlong.glsl -> envmap/environment.glsl "
                                               "-> envmap/latlong.glsl"):
            shaderlib.expand("<t>", text='#version 430 core\n#include "envmap/latlong.glsl"\nvoid main() {}\n')
    finally:
        shaderlib.clear_overrides()
    with pytest.raises(IncludeError, match="not a chunk name"):
        shaderlib.override("./optics/fresnel.glsl", "float f_();\n")
    # glfx's own chunks: canonical names only, and a link out of the chunk root is refused
    outside = tmp_path / "outside.glsl"
    outside.write_text(f"// {SECRET}\nfloat f_() {{ return 1.0; }}\n")
    root = tmp_path / "shaders"
    (root / "common").mkdir(parents=True)
    (root / "common" / "link.glsl").symlink_to(outside)
    monkeypatch.setattr(shaderlib, "SHADER_ROOT", root)
    with pytest.raises(IncludeError, match="resolves outside"):
        shaderlib.expand("<t>", text='#version 430 core\n#include "common/link.glsl"\nvoid main() {}\n')
    with pytest.raises(IncludeError, match="not a chunk name"):
        shaderlib.expand("<t>", text=f'#version 430 core\n#include "{outside}"\nvoid main() {{}}\n')


def test_links_fifos_and_odd_files_in_the_submission_are_refused(tmp_path):
    secret = tmp_path / "secret.toml"
    secret.write_text(f"{SECRET}\n")
    link = tmp_path / "link"
    link.mkdir()
    (link / "fresnel.glsl").symlink_to(secret)
    with pytest.raises(SubmissionError, match="symbolic link"):
        source.load(FRESNEL, link)
    inner = tmp_path / "elsewhere"
    inner.mkdir()
    (inner / "fresnel.glsl").write_text(reference_text(FRESNEL))
    linked_dir = tmp_path / "linked_dir"
    linked_dir.mkdir()
    (linked_dir / "sub").symlink_to(inner, target_is_directory=True)
    with pytest.raises(SubmissionError, match="fresnel.glsl is missing"):      # a linked folder is not entered
        source.load(FRESNEL, linked_dir)
    fifo = tmp_path / "fifo"
    fifo.mkdir()
    os.mkfifo(fifo / "fresnel.glsl")
    with pytest.raises(SubmissionError, match="not a regular file"):
        source.load(FRESNEL, fifo)
    for data, says in ((b"\xff\xfef\x00l\x00", "UTF-16"), (b"float x;\x00\n", "NUL"), (b"\xc3(", "not UTF-8"),
                       (b"x" * (source.MAX_BYTES + 1), "the limit is")):
        d = tmp_path / says.replace(" ", "_")
        d.mkdir()
        (d / "fresnel.glsl").write_bytes(data)
        with pytest.raises(SubmissionError, match=says):
            source.load(FRESNEL, d)


def test_refusals_reach_results_json_and_leak_nothing(box, tmp_path):
    a = FRESNEL
    g = Grader(a, sources(a, include_hidden=False), sandbox=box)
    secret = tmp_path / "secret.txt"
    secret.write_text(f"{SECRET}\n")
    for i, text in enumerate((f'float q;\u2028#include "{secret}"\n', f'// \\\n/*\n#include "{secret}"\n// */\n')):
        rep = g.grade(submit(tmp_path, a, text + reference_text(a), name=f"t{i}"))
        data = gradescope.results(rep)
        valid_results(data)
        assert not rep.compiled and data["tests"][0]["status"] == "failed"
        assert "not allowed" in data["tests"][0]["output"] and SECRET not in json.dumps(data)
        assert all(t["score"] == 0 for t in data["tests"])


@pytest.mark.parametrize("name", list(registry.ASSIGNMENTS))
def test_no_answer_is_compiled_beside_a_submission(name):
    """What a submission's test child compiles (its composed chunk, the other assignments'
    stand-ins and every program stage that could include them) holds no body within three
    tokens of any assignment's answer, nor a formula comment (the composition has none)."""
    from glfx.grading import runner
    a = registry.get(name)
    comp = compose.compose(a, check(a.scaffold.read_text(), a))
    runner.install({"composition": comp, "standins": compose.standins(a.name)})
    try:
        texts = [shaderlib.expand(st).text for st in shaderlib.chunk_names() if st.startswith("programs/")]
    finally:
        shaderlib.clear_overrides()
    assert "//" not in comp.text.split("\n", comp.student_lines)[-1]          # the support: no comment
    known = answers()
    seen = {tuple(body) for text in texts for _, body in bodies(text)}
    found = {key for body in seen for key, ans in known.items() if distance(list(body), ans, 3) <= 3}
    assert not found, f"answers compiled beside a {name} submission: {sorted(found)}"


def test_a_function_only_the_scene_programs_define_cannot_be_used(box, tmp_path):
    """Declared but not defined in the file, glfx's own Fresnel of the tracer (or any function of
    the scene programs) would link there; the compile step links the chunk alone, every
    assigned function called, and refuses it before any test runs."""
    a = FRESNEL
    text = reference_text(a).replace("float fresnel_exact(float cos_i, float n1, float n2) {\n",
                                     "float trace_fresnel(float c, float n1, float n2);\n"
                                     "float fresnel_exact(float cos_i, float n1, float n2) {\n"
                                     "    return trace_fresnel(cos_i, n1, n2);\n", 1)
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box).grade(submit(tmp_path, a, text))
    assert not rep.compiled and "compiles" not in rep.compile_output, rep.compile_output
    assert "trace_fresnel" in rep.compile_output and all(r.outcome == "not_run" for r in rep.results)


def test_compile_logs_quote_only_the_students_own_lines(box, tmp_path):
    """An error the student causes in glfx's code (here a function defined twice in the glass
    program) names glfx's chunk and line but shows none of its text."""
    a = FRESNEL
    extra = "vec3 refract_bec97(vec3 L, vec3 N, float n) { return -L; }\n"
    text = reference_text(a) + extra
    rep = Grader(a, sources(a, include_hidden=False), sandbox=box, only="sphere rendered with fresnel='exact'").grade(
        submit(tmp_path, a, text))
    assert rep.compiled, rep.compile_output                     # alone, the file compiles
    (r,) = rep.results
    assert r.score == 0 and r.outcome == "compile_error" and "glfx's" in r.output, r.output
    student_lines = {ln.strip() for ln in compose.code_of(text).split("\n")}
    quoted = re.findall(r"^\s+\d+ \| (.*)$", r.output, re.M)
    assert all(q.strip() in student_lines for q in quoted), quoted
    assert "refract(-L, N, n)" not in r.output and "shade_glass" not in r.output


# ----------------------------------------------------------------------------- memory

def _tree_rss(root: int) -> float:
    """Resident memory (MiB) of ``root`` and all its descendants (shared pages counted in each)."""
    rows = {}
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                fields = dict(ln.split(":", 1) for ln in (p / "status").read_text().splitlines() if ":" in ln)
                rows[int(p.name)] = (int(fields["PPid"]), int(fields.get("VmRSS", "0 kB").split()[0]) / 1024)
            except (OSError, KeyError, ValueError):
                continue
    tree, todo = {root}, [root]
    while todo:
        q = todo.pop()
        for pid, (ppid, _) in rows.items():
            if ppid == q and pid not in tree:
                tree.add(pid)
                todo.append(pid)
    return sum(rows[p][1] for p in tree if p in rows)


def _run_sampled(cmd, env):
    """Run ``cmd``; the peak resident memory of the largest subtree below it (its grading worker)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    peak = [0.0]

    def poll():
        while proc.poll() is None:
            kids = [int(p.name) for p in Path("/proc").iterdir() if p.name.isdigit() and _ppid(p) == proc.pid]
            peak[0] = max([peak[0]] + [_tree_rss(k) for k in kids])
            time.sleep(0.002)
    t = threading.Thread(target=poll)
    t.start()
    out, err = proc.communicate(timeout=300)
    t.join()
    return proc.returncode, out, err, peak[0]


def _ppid(p):
    try:
        return int(next(ln for ln in (p / "status").read_text().splitlines() if ln.startswith("PPid:")).split()[1])
    except (OSError, StopIteration, ValueError):
        return -1


LONG = "a" * 80                  # long tokens: the bomb reaches the memory limit in about a second
BOMB = (f"#define A0 x = x * 1.0001 + {LONG};\n" + "".join(f"#define A{i} A{i - 1} A{i - 1} A{i - 1} A{i - 1}\n"
                                                          for i in range(1, 14))
        + f"float fresnel_exact(float cos_i, float n1, float n2) {{ float x = cos_i; float {LONG} = 1.0; A13 return x; }}\n"
          "float fresnel_schlick(float cos_i, float n1, float n2) { return 0.0; }\n")
HUGE_ARRAY = ("float fresnel_exact(float cos_i, float n1, float n2) {\n    float big[200000000];\n"
              "    big[int(cos_i * 1000.0)] = n1;\n    return big[int(n2)];\n}\n"
              "float fresnel_schlick(float cos_i, float n1, float n2) { return 0.0; }\n")


def _worker_measure(public, data) -> dict:
    """What a batch worker holds before its first submission (its peak, its fork server, a child
    with a GL context), measured in a process set up as :func:`glfx.grading.batch._worker` sets
    one up: the budget below is sized from the same figures the worker will find."""
    code = (f"import sys, json; sys.path.insert(0, {str(ROOT)!r})\n"
            "from pathlib import Path\nfrom glfx.grading.grader import Grader, Sources\n"
            "from glfx.grading.sandbox import Sandbox\n"
            f"g = Grader('fresnel', Sources(Path({str(public)!r}), None, Path({str(data)!r}), build_missing=False), "
            "sandbox=Sandbox(memory_mb=4096))\n"
            "g.sandbox.warm()\nprint(json.dumps(g.sandbox.measure()))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_the_grading_tree_stays_below_the_platform_memory(box, tmp_path):
    """``glfx grade --batch`` (one worker, ``[grading] memory_mb = 512``) grades a macro bomb and a
    huge array while the resident memory of the worker's whole process tree (the grading
    process, its fork server, the test child) is sampled: it stays below the budget, each
    submission scores 0 with a message, and the summary counts the dead test processes."""
    a = FRESNEL
    from glfx.grading.sandbox import MARGIN_MB, MIN_CHILD_MB
    text = a.public_tests.read_text()
    one = text[:text.index("[[test]]", text.index("[[test]]") + 1)]        # the first test only
    public = tmp_path / "tests.toml"
    public.write_text(one)
    subs = tmp_path / "subs"
    for name, body in (("bomb", BOMB), ("huge_array", HUGE_ARRAY)):
        submit(subs, a, body, name=name)
    from glfx.grading import batch, references
    references.build(a, spec.load(public), tmp_path / "data", box)
    m = _worker_measure(public, tmp_path / "data")
    fixed = m["parent_mb"] + m["server_mb"] + m["child_base_mb"] + MARGIN_MB + MIN_CHILD_MB
    budget = max(512, int(fixed) + 96)  # 512 on a usual machine; more where the worker or a bare child is larger
    public.write_text(f"[grading]\nmemory_mb = {budget}\n\n" + one)
    runner = (f"import sys; sys.path.insert(0, {str(ROOT)!r})\n"
              "from pathlib import Path\nfrom glfx.grading import batch\nfrom glfx.grading.grader import Sources\n"
              f"batch.grade_batch('fresnel', {str(subs)!r}, 1, {str(tmp_path / 'results')!r}, "
              f"Sources(Path({str(public)!r}), None, Path({str(tmp_path / 'data')!r}), build_missing=False), "
              f"memory_mb={budget})\n")
    code, out, err, peak = _run_sampled([sys.executable, "-c", runner], {**os.environ, "PYTHONPATH": str(ROOT)})
    assert code == 0, err[-3000:]
    assert 0 < peak < budget, f"the grading tree reached {peak:.0f} MB (budget {budget} MB)"
    summary = json.loads((tmp_path / "results" / "summary.json").read_text())
    results = {n: json.loads((tmp_path / "results" / f"{n}.json").read_text()) for n in ("bomb", "huge_array")}
    outputs = {n: (d["tests"][0]["output"] if d["tests"] else d.get("output", ""))[:400] for n, d in results.items()}
    assert all(d["tests"] for d in results.values()), f"budget {budget} MB (worker before grading: {m}): {outputs}"
    assert summary["children_died"] == 2 and summary["workers_died"] == 0, f"budget {budget} MB ({m}): {outputs}"
    for name in ("bomb", "huge_array"):
        data = json.loads((tmp_path / "results" / f"{name}.json").read_text())
        valid_results(data)
        assert gradescope.total_score(data) == 0 and data["tests"][0]["status"] == "failed"
        assert "compiles" not in data["tests"][0]["output"] and "died" in data["tests"][0]["output"], data["tests"][0]
