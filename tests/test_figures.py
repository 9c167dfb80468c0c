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


def test_inside_tir_ring_mirrors_the_distant_environment(gl):
    """Beyond the critical angle the single interface shows exactly the environment along the
    reflected ray (R = 1, one lookup, no sphere inside it); within it, something else."""
    from glfx.figures.refraction import INSIDE_CAMERA, N_GLASS, inside_incidence, sphere
    from glfx.materials import Glass
    from glfx.renderer import render
    n = 96
    scene = sphere(Glass(ior=N_GLASS), INSIDE_CAMERA)
    img = render(scene, n, n, envmap="procedural")
    d, p, cos_i = inside_incidence(INSIDE_CAMERA, n, n)
    mirrored = scene.environment.evaluate(d - 2 * cos_i[..., None] * p)
    cos_c = np.sqrt(1 - 1 / N_GLASS ** 2)
    ring, inner = cos_i < cos_c - 0.05, cos_i > cos_c + 0.05
    assert ring.sum() > 0.2 * n * n and inner.sum() > 0.1 * n * n
    err = np.abs(img - mirrored).max(-1)
    assert np.median(err[ring]) < 0.02, np.median(err[ring])
    assert np.median(err[inner]) > 5 * np.median(err[ring])


def test_high_absorption_is_visibly_deeper(gl):
    """The same colour at depth 0.05 makes the torus far darker and bluer-poorer than at 1.5."""
    from glfx.figures.absorption import absorption_views
    high, low = absorption_views(size=64, samples=1)
    glass = np.abs(high - low).max(-1) > 0.02
    assert glass.sum() > 400
    assert high[glass].mean() < 0.7 * low[glass].mean()
    assert (high[glass][:, 2] / (high[glass][:, 0] + 1e-6)).mean() < 0.6 * (low[glass][:, 2] / (low[glass][:, 0] + 1e-6)).mean()


def test_transmittance_curves_are_all_visible():
    """Lesson 05's six curves: one panel per channel, the right and wrong curve of a panel differ
    in colour and line style (red's two coincide at T = 1 and still both show); green and blue
    differ visibly."""
    from glfx.figures.absorption import transmittance_curves, transmittance_figure
    d, right, wrong = transmittance_curves()
    assert np.allclose(right[:, 0], 1) and np.allclose(wrong[:, 0], 1)
    assert (np.abs(right - wrong)[:, 1:].max(0) > 0.1).all()
    fig = transmittance_figure()
    panels = [ax for ax in fig.axes if ax.lines]
    assert len(panels) == 3
    for ax in panels:
        a, b = ax.lines[:2]
        assert a.get_color() != b.get_color() and a.get_linestyle() != b.get_linestyle()
    assert figure_layout.problems(fig) == []
    plt.close(fig)


def test_cube_cross_names_every_face_on_it(gl):
    from glfx.figures.envmap import CROSS_CELLS, CUBE_FACES, cube_cross_figure
    fig = cube_cross_figure()
    ax = fig.axes[0]
    n = ax.images[0].get_array().shape[0] // 3
    names = {t.get_text(): t.get_position() for t in ax.texts}
    assert set(names) == set(CUBE_FACES)
    for face, (row, col) in CROSS_CELLS.items():
        x, y = names[CUBE_FACES[face]]
        assert col * n <= x < (col + 1) * n and row * n <= y < (row + 1) * n, CUBE_FACES[face]
    plt.close(fig)


def test_folds_colour_bar_is_discrete_with_odd_integer_ticks(gl):
    from matplotlib.colors import BoundaryNorm
    from glfx.figures.caustics import folds
    fig = folds()
    im = fig.axes[1].images[0]
    assert isinstance(im.norm, BoundaryNorm)
    ticks = im.colorbar.get_ticks()
    assert len(ticks) >= 2 and all(float(t).is_integer() and int(t) % 2 == 1 for t in ticks)
    plt.close(fig)


def _spikes(img):
    from scipy.ndimage import median_filter
    lum = img.max(-1)
    return int((lum - median_filter(lum, 3) > 0.3).sum())


def test_no_bright_dots_along_the_cube_edges(gl):
    """Davis & Wyman on the turned glass cube (modes_cube): the heightfield lookup keeps to one
    side of a crease, so no isolated bright pixels line the edges (49 at 112 px when normals were
    blended across them), and following TIR beats Oliveira & Brauwers against the tracer."""
    from glfx import metrics
    from glfx.figures.multiple_refraction import SIZE, cube_scene
    from glfx.renderer import render
    scene = cube_scene()
    imgs = {m: render(scene, SIZE, SIZE, refraction=m, envmap="procedural")
            for m in ("davis-wyman", "two-interface", "traced")}
    assert _spikes(imgs["davis-wyman"]) <= 8
    assert metrics.ssim(imgs["davis-wyman"], imgs["traced"]) > 0.93
    assert metrics.ssim(imgs["davis-wyman"], imgs["traced"]) > metrics.ssim(imgs["two-interface"], imgs["traced"]) + 0.1


def test_tir_prism_following_the_reflection_finds_the_exit(gl):
    """tir_prism's claim: k = 1 and 2 come far closer to the tracer than Oliveira & Brauwers."""
    from glfx import metrics
    from glfx.figures.multiple_refraction import SIZE, prism_scene
    from glfx.renderer import render
    scene = prism_scene()
    ref = render(scene, SIZE, SIZE, refraction="traced", envmap="procedural")
    ob = metrics.ssim(render(scene, SIZE, SIZE, refraction="two-interface", envmap="procedural"), ref)
    k2 = metrics.ssim(render(scene, SIZE, SIZE, refraction="davis-wyman", tir_bounces=2, envmap="procedural"), ref)
    assert k2 > 0.97 and k2 > ob + 0.15, (ob, k2)


def test_exact_and_schlick_differ_in_a_ring_not_at_the_centre(gl):
    """sphere_exact_schlick's claim: Schlick is exact at normal incidence (no difference within
    20 degrees of it) and differs visibly from 40 degrees of incidence outward."""
    from glfx import reference
    from glfx.figures.refraction import N_GLASS, sphere
    from glfx.materials import Glass
    from glfx.renderer import render
    n = 96
    scene = sphere(Glass(ior=N_GLASS))
    diff = np.abs(render(scene, n, n, envmap="procedural")
                  - render(scene, n, n, envmap="procedural", fresnel="schlick")).max(-1)
    c = scene.camera
    d = reference.camera_rays(c.eye, c.target, c.up, c.fov_y, n, n)
    e = np.asarray(c.eye, np.float64)
    b = d @ e
    disc = b * b - (e @ e - 1.0)
    p = e + (-b - np.sqrt(np.maximum(disc, 0.0)))[..., None] * d
    incidence = np.degrees(np.arccos(np.clip(-(d * p).sum(-1), -1, 1)))
    centre, ring = (disc > 0) & (incidence < 20), (disc > 0) & (incidence > 40) & (incidence < 85)
    assert diff[centre].max() < 1e-3                              # measured 2e-4
    assert np.median(diff[ring]) > 5e-3 and np.percentile(diff[ring], 95) > 0.02    # 0.008, > 0.03
    assert diff[disc <= 0].max() == 0.0                           # the background is the same


def test_convex_assumption_is_projector_sized_and_shows_its_claim(gl):
    """Issue 12: every panel of convex_assumption is drawn at >= 300 px a side (the staircase of the
    two-pass map reads), the PNG is >= 512 px on its long side, nothing overlaps, and the claim
    holds: the two-pass map is far thicker than the exact one somewhere in the cup."""
    from glfx.figures.thickness import convex_assumption
    fig = convex_assumption()
    assert figure_layout.problems(fig) == []
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    panels = [ax for ax in fig.axes if ax.images]
    assert len(panels) == 4
    for ax in panels:
        bb = ax.get_window_extent(r)
        assert min(bb.width, bb.height) * 100 / fig.dpi >= 300, (ax.get_title(), bb)
    assert max(fig.get_size_inches()) * 100 >= 512
    two, exact = (np.asarray(ax.images[0].get_array(), float) for ax in panels[:2])
    assert (two - exact).max() > 0.5 * two.max()
    plt.close(fig)


def test_pool_scene_fills_its_frame_and_shows_the_caustic_map(gl):
    """Issue 12: pool_scene's render is framed on the pool (at least 70 % of it is water, the old
    side view left a third background) and the caustic map beside it shows its lines (bright
    lines over a darker floor), nothing overlapping."""
    from glfx.figures.caustics import pool_scene
    fig = pool_scene()
    assert figure_layout.problems(fig) == []
    off, shown, cmap = (np.asarray(ax.images[0].get_array(), float) for ax in fig.axes[:3])
    corner = shown[2, 2]
    water = np.abs(shown - corner).max(-1) > 0.02
    assert water.mean() > 0.7, water.mean()
    lum = cmap.mean(-1)
    assert np.percentile(lum, 98) > 1.6 * np.percentile(lum, 20)      # shown: 1.0 against 0.34
    # the parallax-corrected water shows the caustic net: fine detail (high-pass energy) over the
    # water well above the uncorrected panel's broad streaks
    def detail(img):
        g = img.mean(-1)
        return np.abs(g - 0.25 * (np.roll(g, 2, 0) + np.roll(g, -2, 0) + np.roll(g, 2, 1) + np.roll(g, -2, 1)))[water].mean()
    assert detail(shown) > 1.5 * detail(off), (detail(shown), detail(off))
    plt.close(fig)
