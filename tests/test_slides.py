"""glfx.slides, the lecture as data, held to the files on disk: every path it names exists, and
every chunk, twin module, effect, option, ladder, figure module, lesson and assignment appears
under some slide (or under SHARED)."""
import subprocess
import sys
from pathlib import Path

import pytest

from glfx import bench, glsl, planner, slides, tour
from glfx.grading import registry

ROOT = Path(__file__).resolve().parent.parent
SHADERS = ROOT / "shaders"


def _all(field):
    return [x for s in slides.SLIDES for x in getattr(s, field)]


def test_every_path_exists():
    assert slides.ROOT == ROOT
    assert slides.missing() == []


def test_every_shader_file_belongs_to_one_slide_or_is_shared():
    on_disk = sorted(str(p.relative_to(SHADERS)) for p in SHADERS.rglob("*")
                     if p.is_file() and p.suffix in (".glsl", ".vert", ".frag", ".geom", ".comp"))
    listed = _all("chunks") + list(slides.SHARED["chunks"])
    assert sorted(set(on_disk) - set(listed)) == [], "shader files under no slide"
    dup = sorted({c for c in listed if listed.count(c) > 1})
    assert dup == [], f"shader files under two slides: {dup}"


def test_every_twin_module_and_spec_module_appears():
    twins = set(_all("twins"))
    assert set(glsl.TWIN_MODULES) <= twins
    from glfx import twin_specs
    assert {f"glfx.{stem}" for stem in twin_specs.MODULES} <= twins


def test_every_effect_and_option_belongs_to_one_slide():
    planner.normalise_options({})                 # loads every effect module
    registered = {type(e).__name__: e for e in planner.EFFECTS}
    listed = _all("effects") + list(slides.SHARED["effects"])
    assert sorted(registered) == sorted(listed), "effects and the slides disagree"
    for s in slides.SLIDES:
        declared = [o.name for name in s.effects for o in registered[name].options]
        assert sorted(s.options) == sorted(declared), f"{s.key}: options {s.options} but its effects declare {declared}"
    assert sorted(_all("options") + list(slides.SHARED["options"])) == sorted(planner.OPTIONS), \
        "options under no slide, or under two"


def test_every_passes_reference_and_figure_module_appears():
    def stems(folder):
        return {f"glfx.{folder}.{p.stem}" for p in (ROOT / "glfx" / folder).glob("*.py") if p.stem != "__init__"}
    assert stems("passes") == set(_all("passes")) | set(slides.SHARED["passes"])
    assert stems("reference") <= set(_all("reference")) | set(slides.SHARED["reference"])
    assert stems("figures") == set(_all("figures")) | set(slides.SHARED["figures"])
    lessons = {f.lesson for f in tour.load_figures()}
    assert lessons <= {s.lesson for s in slides.SLIDES}


def test_every_ladder_lesson_and_assignment_appears():
    assert set(bench.load_ladders()) == set(_all("ladders")) | set(slides.SHARED["ladders"])
    notebooks = {p.stem for p in (ROOT / "lessons").glob("*.ipynb")}
    assert notebooks == {s.lesson for s in slides.SLIDES}
    assert set(registry.ASSIGNMENTS) == {s.assignment for s in slides.SLIDES if s.assignment}


def test_a_stem_names_its_modules():
    """One stem per slide per layer: each slide's own modules carry its key."""
    for s in slides.SLIDES:
        own = [m for m in s.twins + s.passes + s.figures if m not in ("glfx.colour",)]
        assert all(m.rsplit(".", 1)[-1].startswith(s.key) for m in own), (s.key, own)
        assert s.tests[0] in (f"tests/test_{s.key}.py", "tests/test_optics.py"), s.tests


def test_a_ladder_of_one_slide_lives_in_its_module():
    ladders = bench.load_ladders()
    keys = _all("ladders")
    for s in slides.SLIDES:
        for k in s.ladders:
            if keys.count(k) == 1:
                assert ladders[k].build.__module__ == f"glfx.ladders.{s.key}", (s.key, k)


def test_get_names_the_known_slides():
    assert slides.get("fresnel").lesson == "03_fresnel"
    with pytest.raises(KeyError, match="envmap"):
        slides.get("fresnell")


def test_cli_prints_every_slide(tmp_path):
    sub = ROOT / "lessons"                   # from inside the checkout, as glfx installed from a wheel runs
    out = subprocess.run([sys.executable, "-m", "glfx.cli", "slides", "--check"], capture_output=True, text=True,
                         timeout=120, cwd=sub)
    assert out.returncode == 0, out.stderr
    for s in slides.SLIDES:
        assert f"{s.key}: " in out.stdout and f"lessons/{s.lesson}.ipynb" in out.stdout
    assert "(missing)" not in out.stdout
    one = subprocess.run([sys.executable, "-m", "glfx.cli", "slides", "caustics"], capture_output=True, text=True,
                         timeout=120, cwd=tmp_path)
    assert one.returncode == 0 and "glfx/passes/caustics.py" in one.stdout and "fresnel:" not in one.stdout
    bad = subprocess.run([sys.executable, "-m", "glfx.cli", "slides", "nope"], capture_output=True, text=True,
                         timeout=120, cwd=tmp_path)
    assert bad.returncode == 2 and "no slide 'nope'" in bad.stderr
