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
    fig.tight_layout()
    assert figure_layout.problems(fig) == []
    plt.close(fig)


def test_layout_check_finds_a_colour_scale_without_a_bar():
    """A colour-mapped panel needs a colour bar; one bar serves every panel of the same scale."""
    fig, (a, b, c) = plt.subplots(1, 3)
    for ax, t in zip((a, b, c), "abc"):
        ax.set_title(t)
    a.imshow(np.random.default_rng(0).random((4, 4)), vmin=0, vmax=1)
    shared = b.imshow(np.zeros((4, 4)), cmap="magma", vmin=0, vmax=2)
    c.imshow(np.ones((4, 4)), cmap="magma", vmin=0, vmax=2)
    found = figure_layout.problems(fig)
    assert any(p.startswith("axes 0") and "without a colour bar" in p for p in found), found
    cb = fig.colorbar(shared, ax=[b, c], label="x (units)")
    found = figure_layout.problems(fig)
    assert [p for p in found if "without a colour bar" in p] == [f for f in found if f.startswith("axes 0")]
    assert cb is not None
    plt.close(fig)


def test_layout_check_finds_a_legend_over_the_data():
    """A legend box that covers a curve, a horizontal reference line (two vertices, both outside the
    box) or scattered markers is reported; one in an empty corner or outside the axes is not."""
    x = np.linspace(0, 1, 50)
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot(x, np.ones_like(x), label="flat at 1")
    ax.set_ylim(0, 1.05)
    ax.set_title("t")
    ax.legend(loc="upper right")
    assert any("legend covers 'flat at 1'" in p for p in figure_layout.problems(fig))
    ax.get_legend().remove()
    ax.axhline(0.95, color="k", label="reference line")
    ax.legend(loc="upper right")
    assert any("legend covers" in p for p in figure_layout.problems(fig))
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot(x, x, ".", label="dots")
    ax.set_title("t")
    ax.legend(loc="upper left")
    assert figure_layout.legends_over_data(fig) == []        # the diagonal leaves that corner empty
    ax.legend(loc="center")
    assert any("legend covers 'dots'" in p for p in figure_layout.legends_over_data(fig))
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))   # outside the axes: covers nothing
    assert figure_layout.legends_over_data(fig) == []
    plt.close(fig)


def test_a_bare_image_is_a_layout_problem(tmp_path):
    from glfx import tour
    found = tour._save(np.zeros((8, 8, 3), np.float32) + 0.5, tmp_path / "bare.png", 0.0)
    assert found and "bare image" in found[0]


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
