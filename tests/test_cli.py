"""The ``glfx`` command: each subcommand does what it says; bad usage exits with code 2."""
import os
import subprocess
import sys
import types
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

import glfx
from glfx import cli, scenes

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "scenes"


def run(capsys, *argv):
    rc = cli.main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_parse_value_and_options():
    assert cli.parse_options(["wavelengths=16", "fresnel=schlick", "x=0.5", "flag=true"]) == \
        {"wavelengths": 16, "fresnel": "schlick", "x": 0.5, "flag": True}
    with pytest.raises(cli.UsageError, match="key=value"):
        cli.parse_options(["fresnel"])


@pytest.mark.parametrize("ext", [".png", ".npy", ".exr", ".hdr"])
def test_render_builtin_writes_the_image(gl, capsys, tmp_path, ext):
    out = tmp_path / f"sphere{ext}"
    rc, text, _ = run(capsys, "render", "sphere", "--out", str(out), "--width", "40", "--height", "24")
    assert rc == 0 and out.is_file()
    assert "built-in scene 'sphere' at 40x24" in text and "surface[0]" in text and str(out) in text
    img = glfx.imageio.read_image(out)
    assert img.shape == (24, 40, 3)
    if ext in (".npy", ".exr"):                     # linear and exact
        np.testing.assert_array_equal(img, glfx.render(scenes.builtin("sphere"), 40, 24))


def test_render_scene_file_with_options(gl, capsys, tmp_path):
    out = tmp_path / "prism.npy"
    rc, text, _ = run(capsys, "render", str(EXAMPLES / "prism.toml"), "--out", str(out),
                      "--width", "32", "--height", "32", "-o", "wavelengths=4")
    assert rc == 0
    assert "dispersion='spectral'" in text and "wavelengths=4" in text
    scene, opts = glfx.scenefile.load_scene(EXAMPLES / "prism.toml")   # the file's options (traced), -o on top
    assert opts["refraction"] == "traced"
    want = glfx.render(scene, 32, 32, **{**opts, "wavelengths": 4})
    np.testing.assert_array_equal(np.load(out), want)


def test_plan_prints_each_pass(capsys):
    rc, text, _ = run(capsys, "plan", "mirror_diffuse")
    assert rc == 0
    for p in glfx.plan(scenes.builtin("mirror_diffuse")).passes:
        assert p.name in text


def test_view_tone_maps_an_image_and_counts_nan(capsys, tmp_path):
    a = np.full((6, 8, 3), 0.18, np.float32)
    a[2, 3, 0] = np.nan
    a[4, 4] = 4.0
    np.save(tmp_path / "a.npy", a)
    rc, text, _ = run(capsys, "view", str(tmp_path / "a.npy"), "--exposure", "-1", "--out", str(tmp_path / "a.png"))
    assert rc == 0
    assert "1 NaN" in text and "max 4" in text and "min 0.18" in text
    px = iio.imread(tmp_path / "a.png")
    assert tuple(px[2, 3]) == (255, 0, 255)                                   # NaN is magenta, never black
    assert px[0, 0, 0] == round(float(glfx.metrics.tonemap(np.array([0.09]))[0]) * 255)  # -1 stop


def test_view_renders_a_scene(gl, capsys, tmp_path):
    rc, text, _ = run(capsys, "view", "empty", "--width", "16", "--height", "8", "--out", str(tmp_path / "e.png"))
    assert rc == 0 and "rendered at 16x8" in text
    assert iio.imread(tmp_path / "e.png").shape == (8, 16, 3)


def test_tour_of_one_lesson(gl, capsys, tmp_path):
    figs = glfx.tour.load_figures()
    assert figs, "no tour figures are registered"
    lesson = figs[0].lesson
    rc, text, _ = run(capsys, "tour", "--out", str(tmp_path), "--lesson", lesson, "-q")
    assert rc == 0 and "index.html" in text
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert pngs and all(n.startswith(lesson) for n in pngs)


def test_bench_one_ladder(gl, capsys, tmp_path):
    ladders = glfx.bench.load_ladders()
    assert ladders, "no bench ladders are registered"
    name = next(iter(ladders))
    rc, text, _ = run(capsys, "bench", name, "--quick", "--width", "16", "--height", "16", "--frames", "1",
                      "--out", str(tmp_path))
    assert rc == 0 and "| rung |" in text
    for f in ("bench.csv", "bench.md", "bench.png"):
        assert (tmp_path / f).is_file()


def test_doctor_reports_and_exits_zero(gl, capsys):
    rc, text, _ = run(capsys, "doctor")
    assert rc == 0
    for word in ("renderer", "version", "EGL", "moderngl", "numpy", "HDR", "compute shaders", "timer queries",
                 "all capabilities present"):
        assert word in text
    assert "MISSING" not in text


def test_doctor_without_a_context_prints_the_install_hint(capsys, monkeypatch):
    from glfx import context
    monkeypatch.setattr(context, "default", lambda: (_ for _ in ()).throw(context.ContextError("no EGL")))
    rc, _, err = run(capsys, "doctor")
    assert rc == 1 and "apt-get install" in err


def test_doctor_exits_non_zero_on_a_missing_capability(gl, capsys, monkeypatch):
    from glfx import context
    monkeypatch.setattr(context, "capabilities", lambda ctx=None: [("float render targets", True, "ok"),
                                                                  ("geometry shaders", False, "not supported")])
    rc, text, _ = run(capsys, "doctor")
    assert rc == 1 and "[MISSING] geometry shaders: not supported" in text


def test_grading_subcommands_dispatch_to_glfx_grading_cli(monkeypatch):
    seen = {}
    fake = types.ModuleType("glfx.grading.cli")
    for name in ("check", "grade", "assignment"):
        setattr(fake, f"{name}_main", lambda argv, name=name: seen.setdefault(name, list(argv)) and 3)
    monkeypatch.setitem(sys.modules, "glfx.grading.cli", fake)
    import glfx.grading
    monkeypatch.setattr(glfx.grading, "cli", fake, raising=False)
    assert cli.main(["check", "my.glsl", "--assignment", "fresnel"]) == 3
    assert cli.main(["grade", "--help"]) == 3
    assert cli.main(["assignment", "list"]) == 3
    assert seen == {"check": ["my.glsl", "--assignment", "fresnel"], "grade": ["--help"], "assignment": ["list"]}


@pytest.mark.parametrize("argv,match", [
    (["render", "teapot"], "neither a scene file"),
    (["render", "sphere", "-o", "refraction=magic"], "refraction='magic'"),
    (["render", "sphere", "-o", "refraction"], "key=value"),
    (["render", "sphere", "--out", "x.tiff"], "cannot write"),
    (["plan", "missing.toml"], "no scene file"),
    (["view", "missing.npy"], "no image file"),
    (["bench", "no_such_ladder", "--quick"], "unknown ladder"),
])
def test_bad_usage_exits_2_with_a_clear_message(gl, capsys, argv, match):
    rc, _, err = run(capsys, *argv)
    assert rc == 2 and match in err


@pytest.mark.parametrize("argv", [[], ["frobnicate"], ["render", "sphere", "--width", "0"], ["render"]])
def test_argparse_errors_exit_2(capsys, argv):
    with pytest.raises(SystemExit) as ei:
        cli.main(argv)
    assert ei.value.code == 2


def test_installed_entry_point_runs(gl, tmp_path):
    """The console script works from another folder (the shaders come with the package)."""
    exe = Path(sys.executable).with_name("glfx")
    cmd = [str(exe)] if exe.is_file() else [sys.executable, "-m", "glfx.cli"]
    r = subprocess.run(cmd + ["doctor"], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                       env={**os.environ, "PYTHONPATH": ""})
    assert r.returncode == 0, r.stdout + r.stderr
    assert "all capabilities present" in r.stdout


def test_bench_replot_draws_a_csv_again(capsys, tmp_path):
    """glfx bench --replot CSV measures nothing: it draws the CSV's plot (into --out when given);
    a missing file or one that is no bench CSV is a usage error (exit 2) that names the file."""
    import imageio.v3 as iio
    src = Path(__file__).resolve().parent.parent / "benchmarks" / "bench.csv"
    lines = src.read_text().splitlines()
    small = tmp_path / "bench.csv"
    small.write_text("\n".join([lines[0]] + [ln for ln in lines[1:] if ln.startswith("thickness,")]) + "\n")
    rc, text, _ = run(capsys, "bench", "--replot", str(small), "--out", str(tmp_path / "plots"))
    assert rc == 0 and str(tmp_path / "plots" / "bench.png") in text
    assert iio.imread(tmp_path / "plots" / "bench.png").shape[1] >= 512
    rc, _, err = run(capsys, "bench", "--replot", str(tmp_path / "nope.csv"))
    assert rc == 2 and "nope.csv" in err
    (tmp_path / "x.csv").write_text("a,b\n1,2\n")
    rc, _, err = run(capsys, "bench", "--replot", str(tmp_path / "x.csv"))
    assert rc == 2 and "not a glfx bench CSV" in err
    rc, _, err = run(capsys, "bench", "--replot", str(small), "thickness")
    assert rc == 2 and "--replot" in err
