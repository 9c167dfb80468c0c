"""``glfx tour``: every registered figure renders, and the gallery lists them all."""
import html

import imageio.v3 as iio
import pytest

from glfx import tour


@pytest.fixture(scope="module")
def gallery(gl, tmp_path_factory):
    out = tmp_path_factory.mktemp("tour")
    return out, tour.run(out, progress=False)


def test_every_figure_rendered(gallery):
    out, rows = gallery
    figs = tour.load_figures()
    assert figs, "no figures are registered under glfx/figures/"
    assert len(rows) == len(figs)
    failed = [f"{r['lesson']}/{r['key']}: {r['error']}" for r in rows if r["error"]]
    assert not failed, "\n".join(failed)


def test_pngs_exist_and_are_images(gallery):
    out, rows = gallery
    for r in rows:
        img = iio.imread(out / r["file"])
        assert img.ndim == 3 and img.shape[2] in (3, 4) and min(img.shape[:2]) >= 16
        assert img[..., :3].std() > 0, f"{r['file']} is a flat image"


def test_index_lists_every_figure_and_the_timings(gallery):
    out, rows = gallery
    page = (out / "index.html").read_text()
    for r in rows:
        assert f"src='{r['file']}'" in page
        assert html.escape(r["title"]) in page
    assert "Timings" in page and "context creation" in page
    table = (out / "timings.md").read_text()
    assert table.count("\n") >= len(rows) + 3


def test_only_the_asked_lessons(gl, tmp_path):
    figs = tour.load_figures()
    lesson = figs[-1].lesson
    rows = tour.run(tmp_path, lessons=[lesson], progress=False)
    assert rows and {r["lesson"] for r in rows} == {lesson}
