"""``glfx bench``: every ladder's quick run at a tiny size writes CSV, markdown and a plot, with
one row per rung and finite errors measured against the ladder's reference in the same run."""
import csv
import math

import pytest

from glfx import bench

W = H = 24


@pytest.fixture(scope="module")
def result(gl, tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    ladders = bench.load_ladders()
    expected = {k: [r.name for r in lad.build(W, H, True)[1]] for k, lad in ladders.items()}
    rows = bench.run(None, width=W, height=H, frames=1, quick=True, out_dir=out, progress=False)
    return out, rows, expected


def test_ladders_are_registered():
    assert bench.load_ladders(), "no ladders under glfx/ladders/"


def test_one_row_per_rung_with_finite_numbers(result):
    _, rows, expected = result
    for lad, names in expected.items():
        got = [r["rung"] for r in rows if r["ladder"] == lad]
        assert got == names, lad
    for r in rows:
        for k in ("ms", "gpu_ms", "ratio", "rmse", "rel_rmse", "max_abs", "ssim"):
            assert math.isfinite(r[k]) and r[k] >= 0, (r["ladder"], r["rung"], k, r[k])
        assert r["ratio"] >= 1.0 - 1e-9 and r["ssim"] <= 1.0 + 1e-6


def test_each_ladder_has_a_fastest_rung(result):
    _, rows, expected = result
    for lad in expected:
        assert min(r["ratio"] for r in rows if r["ladder"] == lad) == pytest.approx(1.0)


def test_reference_rungs_have_about_zero_error(result):
    _, rows, _ = result
    for r in rows:
        if r["reference"]:
            assert r["rel_rmse"] < 1e-3, (r["ladder"], r["rung"], r["rel_rmse"])


def test_reports_are_written(result):
    out, rows, _ = result
    with open(out / "bench.csv") as f:
        table = list(csv.DictReader(f))
    assert len(table) == len(rows)
    assert [t["rung"] for t in table] == [r["rung"] for r in rows]
    md = (out / "bench.md").read_text()
    assert md.count("| rung |") == len({r["ladder"] for r in rows})
    for r in rows:
        assert r["rung"] in md
    png = (out / "bench.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    assert (out / "images").is_dir()


def test_unknown_ladder_is_an_error(gl):
    with pytest.raises(ValueError, match="unknown ladder"):
        bench.run(["nope"], width=8, height=8, frames=1, quick=True, progress=False)


def test_pareto_front_and_plot_labels_do_not_overlap():
    """The plot joins only the rungs nothing beats on both time and error, in order of time, and
    places the rung names so that no two overlap."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from glfx import figure_layout
    rows = [{"ladder": "x", "rung": f"rung number {i}", "ms": ms, "rel_rmse": e}
            for i, (ms, e) in enumerate([(5, 0.1), (1, 0.5), (2, 0.6), (3, 0.2), (3.1, 0.21), (3.2, 0.19), (9, 0.01)])]
    assert bench.pareto_front(rows) == [1, 3, 5, 0, 6]
    fig = bench.plot_figure(rows)
    names = [t for w, t in figure_layout.texts(fig) if "text" in w]
    assert len(names) == len(rows)
    assert not [p for p in figure_layout.overlaps(fig) if "text" in p.split(" overlaps ")[0]]
    plt.close(fig)


def test_interleaved_rounds_give_the_same_rows_and_say_so(result, tmp_path):
    """--interleave times every rung once per round (same load for all); the images, so the
    errors, are those of the plain run."""
    _, rows, expected = result
    lad = "transmittance"
    got = bench.run([lad], width=W, height=H, frames=2, quick=True, out_dir=tmp_path, progress=False, interleave=True)
    assert [r["rung"] for r in got] == expected[lad]
    plain = {r["rung"]: r for r in rows if r["ladder"] == lad}
    for r in got:
        assert r["ssim"] == plain[r["rung"]]["ssim"] and math.isfinite(r["ms"]) and r["ms"] > 0
    assert "interleaved" in (tmp_path / "bench.md").read_text()


#: Numbers a ladder's title may hold that are its scene's, not a rung's (the torus's anisotropy g).
SCENE_NUMBERS = {"sss-torus": ["0.5"]}


def test_quick_titles_name_only_what_ran(result):
    """A --quick run's report titles (markdown headings and plot panels) carry no number that is
    not in a rung it ran or in the reference it measured against: nothing like "N = 3..32" when
    the quick ladder ran N = 4 and 16, or "256 samples" when its reference had 64."""
    import re

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out, rows, _ = result
    regs = bench.load_ladders()
    md = (out / "bench.md").read_text()
    fig = bench.plot_figure(rows, regs)
    panels = " ".join(ax.get_title().replace("\n", " ") for ax in fig.axes)
    plt.close(fig)
    number = re.compile(r"(?<!\w)\d+(?:\.\d+)?(?!\w)")       # 3..32 is 3 and 32; N-SF11 is no number
    for lad in {r["ladder"] for r in rows}:
        title = bench.ladder_title(lad, rows, regs)
        assert f"## {title}" in md
        assert " ".join(title.split()) in " ".join(panels.split()), (lad, title)
        ran = " ".join(f"{r['rung']} {r['note']}" for r in rows if r["ladder"] == lad)
        stray = [n for n in number.findall(title) if n not in number.findall(ran) + SCENE_NUMBERS.get(lad, [])]
        assert not stray, f"{lad}: the title {title!r} names {stray}, which this quick run did not run"
        rates = [w for w in re.findall(r"per (vertex|fragment)", title) if f"per {w}" not in ran]
        assert not rates, f"{lad}: the title {title!r} names shading per {rates}, which this quick run did not run"


def test_replot_of_the_committed_csv_has_no_overlapping_text(tmp_path):
    """Issue 12: benchmarks/bench.csv re-plots without measuring (glfx bench --replot); in the
    crowded multiple-refraction panel the rungs are numbered (a key under the panel names each
    and the Pareto front), and no text of the plot overlaps another (figure_layout.overlaps: the
    rung names drawn anyway where no free place was left ran into each other there)."""
    from pathlib import Path

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from glfx import figure_layout
    csv_path = Path(__file__).resolve().parent.parent / "benchmarks" / "bench.csv"
    rows = [r for r in bench.read_csv(csv_path) if r["ladder"] in ("refraction", "sss")]
    refr = [r for r in rows if r["ladder"] == "refraction"]
    assert len(refr) > 15 and all(math.isfinite(r["ms"]) and r["ms"] > 0 for r in refr)
    fig = bench.plot_figure(rows, bench.load_ladders())
    assert figure_layout.overlaps(fig) == []
    texts = [t.get_text() for w, t in figure_layout.texts(fig) if w.startswith("axes 0") and "text" in w]
    assert sorted(int(t) for t in texts if t.isdigit()) == list(range(1, len(refr) + 1))
    key = next(t for t in texts if "Pareto front" in t)
    assert all(r["rung"] in key.replace("\n", " ") for r in refr)
    plt.close(fig)
    out = tmp_path / "bench.csv"
    out.write_text(csv_path.read_text())
    assert bench.replot(out) == tmp_path / "bench.png" and (tmp_path / "bench.png").stat().st_size > 10_000


def test_replot_of_a_file_that_is_no_bench_csv_is_a_clear_error(tmp_path):
    bad = tmp_path / "x.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a glfx bench CSV"):
        bench.replot(bad)
