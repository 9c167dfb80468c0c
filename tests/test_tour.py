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


def test_every_figure_is_projector_sized(gallery):
    """Each PNG is at least 512 pixels on its long side (a lecturer's slide, not a thumbnail)."""
    out, rows = gallery
    small = [f"{r['file']}: {tour._png_size(out / r['file'])}" for r in rows
             if max(tour._png_size(out / r["file"])) < 512]
    assert not small, "\n".join(small)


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


def test_gallery_links_full_size_images_and_resamples_smoothly(gallery):
    """Every thumbnail opens its full-size PNG (a lightbox, or the file without script); no
    nearest-neighbour scaling, no 340 px cap; headings are slide titles with the notebook."""
    out, rows = gallery
    page = (out / "index.html").read_text()
    for r in rows:
        assert f"href='{r['file']}'" in page
    assert "pixelated" not in page and "340px" not in page
    assert "id='lightbox'" in page and "a.zoom" in page
    titles = tour.lessons()
    for lesson in {r["lesson"] for r in rows}:
        assert html.escape(titles[lesson]) in page
        assert f"{lesson}.ipynb" in page
    wide = [r for r in rows if (tour._png_size(out / r["file"]) or (0, 0))[0] > 700]
    assert wide, "some figure is wide"
    for r in wide:   # a wide figure's card is as wide as the figure (up to THUMB_MAX)
        w = min(tour._png_size(out / r["file"])[0], tour.THUMB_MAX)
        assert f"style='width:{w}px'><a class='zoom' href='{r['file']}'" in page


@pytest.mark.parametrize("query, lesson", [(2, "02_refraction"), ("02", "02_refraction"),
                                           ("02_refraction", "02_refraction"), ("refraction", "02_refraction"),
                                           ("caustics", "07_caustics"), ("Subsurface", "08_subsurface_scattering")])
def test_lesson_by_number_slug_or_word(query, lesson):
    assert lesson in tour.resolve_lessons([query])


def test_unknown_lesson_lists_the_lessons():
    with pytest.raises(tour.LessonNotFound) as e:
        tour.resolve_lessons(["nosuch"])
    for lesson in tour.lessons():
        assert lesson in str(e.value)


def test_no_figure_has_overlapping_text_or_unlabelled_panels(gallery):
    """glfx.figure_layout.problems on every matplotlib figure, as the tour saved it."""
    _, rows = gallery
    bad = [f"{r['lesson']}/{r['key']}: {p}" for r in rows for p in r.get("layout", [])]
    assert not bad, "\n".join(bad)
