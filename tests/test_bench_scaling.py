"""``glfx bench --scaling``: each rung's frame time along pixels, triangles and objects, the
growth exponent, and the planner's note on the choice that is superlinear (dynamic cubes)."""
import csv
import math
import subprocess
import sys

import numpy as np
import pytest

import glfx
from glfx import bench_scaling as B
from glfx.figure_layout import problems

TINY = {"pixels": (32, 48), "triangles": (8, 12), "objects": (1, 2, 3)}


@pytest.fixture(scope="module")
def result(gl, tmp_path_factory):
    out = tmp_path_factory.mktemp("scaling")
    return B.run(quick=True, frames=1, max_s=0.1, sizes=TINY, progress=False, out_dir=out), out


def test_every_rung_is_measured_at_every_size_of_its_axis(result):
    r, _ = result
    for axis in B.AXES:
        for rung, _ in B.RUNGS[axis]:
            rows = [x for x in r["rows"] if x["axis"] == axis and x["rung"] == rung]
            assert len(rows) == len(TINY[axis])
            assert all(math.isfinite(x["ms"]) and x["ms"] > 0 and x["first_ms"] > 0 and not x["note"] for x in rows)
    px = sorted({x["n"] for x in r["rows"] if x["axis"] == "pixels"})
    assert px == [32 * 32, 48 * 48]
    tri = sorted({x["n"] for x in r["rows"] if x["axis"] == "triangles"})
    assert tri == [8 * 8, 12 * 12]                       # the torus's segments squared
    assert sorted({x["n"] for x in r["rows"] if x["axis"] == "objects"}) == [1, 2, 3]
    assert len(r["fits"]) == sum(len(v) for v in B.RUNGS.values())
    assert all(math.isfinite(f["exponent"]) for f in r["fits"])


def test_reports_and_a_plot_that_reads(result):
    r, out = result
    rows = list(csv.DictReader(open(out / "scaling.csv")))
    assert len(rows) == len(r["rows"]) and {"axis", "rung", "n", "ms"} <= set(rows[0])
    assert "growth exponent" in (out / "scaling.md").read_text()
    assert (out / "scaling.png").stat().st_size > 10_000
    assert problems(B.plot_figure(r)) == []


def test_exponent_is_the_slope_of_the_upper_half():
    n = np.array([1, 2, 4, 8, 16, 32], float)
    assert B.exponent(n, 3.0 * n ** 2) == pytest.approx(2.0)
    assert B.exponent(n, 5.0 + 0.0 * n) == pytest.approx(0.0, abs=1e-12)
    k = B.exponent(n, 40.0 + 1.0 * n)                   # a fixed cost hides the linear part at small n
    assert 0.2 < k < 1.0
    assert math.isnan(B.exponent([4.0], [1.0]))


def test_the_plan_says_dynamic_cubes_are_quadratic_in_objects():
    for n in (2, 5, 9):
        notes = [x for x in glfx.plan(B.row_scene(n)).notes if "dynamic cube maps" in x]
        assert len(notes) == 1 and f"= {6 * n * (n - 1)} object draws" in notes[0] and "quadratic" in notes[0]
    assert not [x for x in glfx.plan(B.row_scene(1)).notes if "dynamic cube" in x]      # alone: no cube, no note
    assert not [x for x in glfx.plan(B.row_scene(4), dynamic_cube="off").notes if "dynamic cube" in x]
    assert B.triangles_of(B.torus_scene(16)) == 256


def test_the_command_line(gl, tmp_path):
    out = subprocess.run([sys.executable, "-m", "glfx.cli", "bench", "--scaling", "objects", "--quick",
                          "--frames", "1", "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "single, dynamic cubes" in out.stdout and (tmp_path / "scaling.png").exists()
    bad = subprocess.run([sys.executable, "-m", "glfx.cli", "bench", "--scaling", "colours"],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode != 0 and "pixels, triangles, objects" in bad.stderr and "Traceback" not in bad.stderr


def test_a_driver_limit_is_reported_and_the_rung_stops_growing(gl, monkeypatch):
    real = B._measure

    def measure(renderer, scene, w, h, options, frames, max_s):
        if options.get("refraction") == "layered" and w > 40:
            raise ValueError("refraction='layered''s fragment list needs 256 MiB, more than this driver's limit")
        return real(renderer, scene, w, h, options, frames, max_s)
    monkeypatch.setattr(B, "_measure", measure)
    r = B.run(["pixels"], frames=1, max_s=0.1, sizes={"pixels": (32, 48, 64)}, progress=False)
    rows = [x for x in r["rows"] if x["rung"] == "layered"]
    assert rows[0]["ms"] > 0 and rows[1]["ms"] is None and "256 MiB" in rows[1]["note"]
    assert rows[2]["ms"] is None and "not run" in rows[2]["note"]
    assert "256 MiB" in B.markdown(r) and problems(B.plot_figure(r)) == []
