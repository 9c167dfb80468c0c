"""Figures that show their point: the difference each one claims is measured, and the layout
checker (glfx.figure_layout) catches overlapping text and unlabelled panels."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from glfx import figure_layout  # noqa: E402


def test_layout_check_finds_overlapping_tick_labels():
    fig, ax = plt.subplots(figsize=(2.0, 1.5))
    ax.plot([1, 2], [1, 2])
    ax.set_xticks(np.linspace(1, 2, 12))
    ax.set_xticklabels([f"label {i}" for i in range(12)])
    ax.set_title("t")
    assert any("overlaps" in p for p in figure_layout.problems(fig))
    plt.close(fig)


def test_layout_check_finds_unlabelled_panels_and_colour_bars():
    fig, (a, b) = plt.subplots(1, 2)
    a.imshow(np.zeros((4, 4)))
    a.axis("off")
    b.plot([0, 1])
    b.set_title("labelled")
    fig.colorbar(a.images[0], ax=a)
    found = figure_layout.problems(fig)
    assert any("axes 0" in p and "no title" in p for p in found)
    assert any("colour bar without a label" in p for p in found)
    assert not any(p.startswith("axes 1") and "no title" in p for p in found)
    plt.close(fig)


def test_layout_check_passes_a_clean_figure():
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0, 1], label="line")
    ax.set(xlabel="x", ylabel="y", title="clean")
    ax.legend()
    fig.suptitle("a figure title")                  # in fig.texts too: not an overlap with itself
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    assert figure_layout.problems(fig) == []
    plt.close(fig)


@pytest.fixture(scope="module")
def dispersion_views(gl):
    from glfx.figures import dispersion
    views, _, _ = dispersion.dispersion_views(size=128, samples=1)
    return views


def _fringe(img):
    from glfx.figures.dispersion import fringe_profile
    p = fringe_profile(img, slice(48, 80))
    peaks = p.argmax(0)                      # per-channel position of the bar's image
    lo, hi = sorted((int(peaks[0]), int(peaks[2])))
    lum = p.sum(1)
    return peaks, float(lum[lo:hi + 1].min() / lum.max())


def test_dispersion_fringe_is_unmistakable(dispersion_views):
    """At the chosen zoom (128 px): one index shows no colour at all; with dispersion the red and
    blue images of a white bar lie >= 5 px apart; rgb leaves dark gaps between its three ghosts
    (the light between them falls below 30 % of the peak), 16 wavelengths a continuous fringe."""
    none = dispersion_views["none"][1]
    assert float((none.max(-1) - none.min(-1)).max()) < 0.01
    peaks_none, _ = _fringe(none)
    assert np.ptp(peaks_none) == 0
    gaps = {}
    for mode in ("rgb", "spectral"):
        peaks, gaps[mode] = _fringe(dispersion_views[mode][1])
        assert peaks[2] - peaks[0] >= 5, (mode, peaks)
        assert peaks[0] < peaks[1] < peaks[2], (mode, peaks)
    assert gaps["rgb"] < 0.3 and gaps["spectral"] > 0.45, gaps
    whole = dispersion_views["rgb"][0]
    assert float((whole.max(-1) - whole.min(-1)).max()) > 0.3, "the fringe shows in the whole view too"


def test_texel_anisotropy_profile_reaches_the_cube_edge_midpoint():
    from glfx.figures.envmap import texel_profile
    x, rel, aniso = texel_profile("cube", 32)
    assert aniso[-1] == pytest.approx(np.sqrt(2.0), rel=0.03) and x[-1] == pytest.approx(45.0, abs=2.0)


def test_thin_edges_show_the_beam_through_the_rim(gl):
    """The depth-map panel is not black: at its exposure the rim is bright, the centre dark."""
    from glfx import metrics
    from glfx.figures.sss import BACK, ladder_scene, thin_edge_exposure
    from glfx.renderer import render
    scene = ladder_scene(lights=(BACK,), subdivisions=3)
    img = render(scene, 64, 64, sss="depth-map")
    shown = metrics.tonemap(img, exposure=thin_edge_exposure(img)).max(-1)
    assert np.percentile(shown, 99.5) > 0.5
    assert shown[28:36, 28:36].max() < 0.1 * shown.max()


def test_scene_figures_label_each_rung_with_its_ssim_and_time(gl):
    """The tour's glass_on_table figure (issue 13): traced beside the real-time rungs, each titled
    with its SSIM against traced and its time; the layered march, which follows the ball's and the
    stem's inner interfaces, is closer to traced than the single interface; nothing overlaps."""
    from glfx.figures import multiple_refraction_scenes as scene_figs
    fig = scene_figs.scene_glass_on_table()
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[0].startswith("traced") and all("ms" in t for t in titles)
    ssim = {t.split("\n")[0]: float(t.split("SSIM ")[1].split(",")[0]) for t in titles[1:]}
    assert set(ssim) == {"single interface", "Davis & Wyman", "layered"}
    assert ssim["layered"] > ssim["single interface"] and max(ssim.values()) < 0.99, ssim
    assert figure_layout.problems(fig) == []
    plt.close(fig)
