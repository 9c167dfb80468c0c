"""The chunk library: recursive includes, include-once, cycles, defines, error mapping, overrides, cache."""
import re

import pytest

from glfx import shaderlib
from glfx.errors import IncludeError, ShaderError

VERT = "programs/test.vert"


@pytest.fixture
def chunks(tmp_path, monkeypatch):
    """A private shader root: write chunks with ``chunks({"a.glsl": "..."})``."""
    monkeypatch.setattr(shaderlib, "SHADER_ROOT", tmp_path)

    def write(files):
        for name, text in files.items():
            p = tmp_path / name
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(text)
        return tmp_path
    yield write
    shaderlib.clear_overrides()


def stage(body_includes, main="void main() { gl_Position = vec4(f_a(), 0.0, 0.0, 1.0); }"):
    return "#version 430 core\n" + "".join(f'#include "{i}"\n' for i in body_includes) + main + "\n"


def test_recursive_include_expands_nested_chunks(chunks):
    chunks({"a.glsl": '#include "b.glsl"\nfloat f_a() { return f_b(); }\n',
            "b.glsl": '#include "c.glsl"\nfloat f_b() { return f_c(); }\n',
            "c.glsl": "float f_c() { return 1.0; }\n",
            VERT: stage(["a.glsl"])})
    e = shaderlib.expand(VERT)
    text = e.text
    assert "#include" not in text
    # the innermost chunk comes first, so every function is defined before use
    assert text.index("float f_c()") < text.index("float f_b()") < text.index("float f_a()")
    assert e.chunks == [VERT, "a.glsl", "b.glsl", "c.glsl"]


def test_diamond_is_included_once(chunks):
    chunks({"left.glsl": '#include "base.glsl"\nfloat f_l() { return f_base(); }\n',
            "right.glsl": '#include "base.glsl"\nfloat f_r() { return f_base(); }\n',
            "base.glsl": "float f_base() { return 2.0; }\n",
            VERT: stage(["left.glsl", "right.glsl"], "float f_a() { return f_l() + f_r(); }\nvoid main() {}")})
    text = shaderlib.expand(VERT).text
    assert text.count("float f_base()") == 1
    assert "already included: base.glsl" in text


def test_include_line_may_end_in_a_comment(chunks):
    chunks({"a.glsl": "float f_a() { return 1.0; }\n",
            VERT: '#version 430 core\n#include "a.glsl"   // the helper\nvoid main() {}\n'})
    text = shaderlib.expand(VERT).text
    assert "#include" not in text and "float f_a()" in text


def test_include_cycle_names_the_chain(chunks):
    chunks({"a.glsl": '#include "b.glsl"\n', "b.glsl": '#include "c.glsl"\n', "c.glsl": '#include "a.glsl"\n',
            VERT: stage(["a.glsl"])})
    with pytest.raises(IncludeError) as ei:
        shaderlib.expand(VERT)
    msg = str(ei.value)
    assert "cycle" in msg
    assert f"{VERT} -> a.glsl -> b.glsl -> c.glsl -> a.glsl" in msg
    assert ei.value.chunk == "c.glsl" and ei.value.line == 1


def test_missing_chunk_names_includer_and_line(chunks):
    chunks({"a.glsl": "// first line\n#include \"nope/missing.glsl\"\n", VERT: stage(["a.glsl"])})
    with pytest.raises(IncludeError) as ei:
        shaderlib.expand(VERT)
    msg = str(ei.value)
    assert "nope/missing.glsl" in msg and "a.glsl:2" in msg
    assert ei.value.chunk == "a.glsl" and ei.value.line == 2


def test_missing_chunk_suggests_the_right_path(chunks):
    chunks({"optics/fresnel.glsl": "float f() { return 0.0; }\n"})
    with pytest.raises(IncludeError, match="did you mean 'optics/fresnel.glsl'"):
        shaderlib.source("fresnel.glsl")


def test_defines_go_right_after_version_without_substring_edits(chunks):
    body = ("#version 430 core\n"
            "// MODE_FAST is mentioned here and must stay as written\n"
            "#ifndef MODE_FAST\n#define MODE_FAST 0\n#endif\n"
            "const float MODE_FAST_SCALE = 2.0;\nvoid main() {}\n")
    chunks({VERT: body})
    e = shaderlib.expand(VERT, {"MODE_FAST": 1, "SAMPLES": 3, "OFF": False, "SCALE": 0.5})
    lines = e.text.splitlines()
    assert lines[0] == "#version 430 core"
    assert lines[1:4] == ["#define MODE_FAST 1", "#define SAMPLES 3", "#define SCALE 0.5"]
    assert "OFF" not in e.text                        # False omits the define
    assert lines[4:] == body.splitlines()[1:]         # the rest is untouched
    assert e.origin[1] == ("<defines>", 0) and e.origin[4] == (VERT, 2)


def test_define_names_are_checked():
    with pytest.raises(ValueError, match="not a valid GLSL identifier"):
        shaderlib.format_defines({"BAD NAME": 1})


def test_stage_must_start_with_version(chunks):
    chunks({VERT: "void main() {}\n"})
    with pytest.raises(ShaderError, match="#version"):
        shaderlib.expand(VERT)


def test_line_mapping_through_includes(chunks):
    chunks({"a.glsl": "// a1\n// a2\nfloat f_a() { return 1.0; }\n", VERT: stage(["a.glsl"])})
    e = shaderlib.expand(VERT, {"X": 1})
    n = next(i for i, s in enumerate(e.text.splitlines(), 1) if "float f_a" in s)
    assert e.locate(n) == ("a.glsl", 3, "float f_a() { return 1.0; }")


def test_compile_error_names_chunk_and_line_and_quotes_it(gl, chunks):
    chunks({"optics/broken.glsl": "// a chunk with a typo on line 3\nfloat f_ok() { return 1.0; }\n"
                                  "float f_a() { return undefined_thing * 2.0; }\n",
            VERT: stage(["optics/broken.glsl"])})
    with pytest.raises(ShaderError) as ei:
        shaderlib.program(gl, VERT)
    err = ei.value
    assert err.chunk == "optics/broken.glsl"
    assert err.line == 3
    assert "undefined_thing" in err.source_line
    msg = str(err)
    assert "optics/broken.glsl, line 3" in msg and "undefined_thing * 2.0" in msg


def test_compile_error_in_an_override_file_names_that_file(gl, chunks, tmp_path):
    chunks({"optics/good.glsl": "float f_a() { return 1.0; }\n", VERT: stage(["optics/good.glsl"])})
    student = tmp_path / "student" / "my_chunk.glsl"
    student.parent.mkdir()
    student.write_text("// student's version\nfloat f_a() { return 1.0 }\n")  # missing semicolon
    shaderlib.override("optics/good.glsl", student)
    with pytest.raises(ShaderError) as ei:
        shaderlib.program(gl, VERT)
    assert ei.value.chunk == str(student)
    assert ei.value.line == 2
    assert "return 1.0 }" in ei.value.source_line


def test_missing_semicolon_quotes_the_line_before_with_a_hint(gl, chunks):
    chunks({"optics/semi.glsl": "float f_a() {\n    float k = 2.0\n    float c = k * 0.5;\n    return c;\n}\n",
            VERT: stage(["optics/semi.glsl"])})
    with pytest.raises(ShaderError) as ei:
        shaderlib.program(gl, VERT)
    msg = str(ei.value)
    assert ei.value.line == 3                      # where the parser notices
    assert "2 | float k = 2.0" in msg and "line 2 does not end in ';'" in msg


def test_override_from_file_and_from_source(chunks, tmp_path):
    chunks({"a.glsl": "float f_a() { return 1.0; }\n", VERT: stage(["a.glsl"])})
    f = tmp_path / "replacement.glsl"
    f.write_text("float f_a() { return 7.0; }\n")
    shaderlib.override("a.glsl", f)
    assert "return 7.0" in shaderlib.expand(VERT).text
    shaderlib.override("a.glsl", "float f_a() { return 9.0; }\n")
    assert "return 9.0" in shaderlib.expand(VERT).text
    with shaderlib.overridden({"a.glsl": "float f_a() { return 5.0; }\n"}):
        assert "return 5.0" in shaderlib.expand(VERT).text
    assert "return 9.0" in shaderlib.expand(VERT).text   # restored after the block
    shaderlib.clear_overrides("a.glsl")
    assert "return 1.0" in shaderlib.expand(VERT).text


def test_override_of_unknown_chunk_or_missing_file_is_an_error(chunks, tmp_path):
    chunks({"a.glsl": "float f_a() { return 1.0; }\n"})
    with pytest.raises(IncludeError, match="no shader chunk"):
        shaderlib.override("typo.glsl", "float x;")
    with pytest.raises(FileNotFoundError, match="no file"):
        shaderlib.override("a.glsl", tmp_path / "absent.glsl")


def test_program_cache_hits_on_same_sources_and_misses_on_new_defines(gl, chunks):
    chunks({"a.glsl": "float f_a() { return SCALE; }\n", VERT: stage(["a.glsl"])})
    before = dict(shaderlib.stats)
    p1 = shaderlib.program(gl, VERT, defines={"SCALE": 1.0})
    p2 = shaderlib.program(gl, VERT, defines={"SCALE": 1.0})
    assert p1 is p2
    assert shaderlib.stats["compiled"] - before["compiled"] == 1
    assert shaderlib.stats["cache_hits"] - before["cache_hits"] == 1
    p3 = shaderlib.program(gl, VERT, defines={"SCALE": 2.0})
    assert p3 is not p1
    assert shaderlib.stats["compiled"] - before["compiled"] == 2
    # an override changes the sources, so it is a miss too
    with shaderlib.overridden({"a.glsl": "float f_a() { return SCALE * 3.0; }\n"}):
        p4 = shaderlib.program(gl, VERT, defines={"SCALE": 1.0})
    assert p4 is not p1
    assert shaderlib.stats["compiled"] - before["compiled"] == 3


def test_every_shipped_stage_expands():
    """Every stage file in shaders/programs/ resolves its includes (no missing chunk, no cycle)."""
    stages = [n for n in shaderlib.chunk_names() if n.startswith("programs/")]
    assert stages, "no program stages found: the shaders did not ship"
    for n in stages:
        e = shaderlib.expand(n)
        assert re.match(r"\s*#\s*version", e.text)


def test_compute_request_is_remembered_until_a_chunk_changes(chunks, gl, monkeypatch):
    """A repeated compute() request returns the same program without expanding again, and a chunk
    edited on disk (a new mtime) gives the new program."""
    import os
    comp = "programs/test.comp"
    body = ("#version 430 core\nlayout(local_size_x = 1) in;\n#include \"k.glsl\"\n"
            "layout(std430, binding = 0) buffer B { float b[]; };\nvoid main() { b[0] = K; }\n")
    root = chunks({"k.glsl": "const float K = 1.0;\n", comp: body})
    a = shaderlib.compute(gl, comp, defines={"X": 1})
    calls = []
    real = shaderlib.expand
    monkeypatch.setattr(shaderlib, "expand", lambda *x, **k: calls.append(x) or real(*x, **k))
    assert shaderlib.compute(gl, comp, defines={"X": 1}) is a and not calls
    (root / "k.glsl").write_text("const float K = 2.0;\n")
    st = os.stat(root / "k.glsl")
    os.utime(root / "k.glsl", ns=(st.st_atime_ns, st.st_mtime_ns + 10 ** 9))
    assert shaderlib.compute(gl, comp, defines={"X": 1}) is not a and calls
