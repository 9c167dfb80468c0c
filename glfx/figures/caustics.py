"""Figures of lesson 07, caustics: the rays folding, the waves, each method's caustic map,
their errors against the photon reference, the folds, and the lit pool floor.

Slides "Caustics" and "Water Caustics" (Guardado & Sanchez-Crespo, GPU Gems 1 ch. 2);
PHYSICS.md section 7. Scene: :meth:`glfx.caustics.WaterSurface.pool` over a floor one patch
width (1 m) deep, sun at the zenith.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from .. import metrics, optics
from ..caustics import N_WATER, WaterCaustics, WaterSurface, box_filter, floor_flux
from ..tour import figure

LESSON = "07_caustics"
DEPTH = 1.0
SIZE = 128
BOX = 5


def surface():
    return WaterSurface.pool(1.0)


@lru_cache(maxsize=2)
def reference(size=SIZE, box=BOX):
    """The float64 photon histogram (6 photons per pixel side), box filtered."""
    return WaterCaustics(surface(), DEPTH, method="photons", photons=6 * size).render(size, size, box=box)


def _axes(n, width=3.0, height=3.0):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, n, figsize=(width * n, height), squeeze=False)
    for ax in axes[0]:
        ax.set_xticks([])
        ax.set_yticks([])
    return fig, axes[0]


@figure(LESSON, "ray_fold", title="Caustics are folds of the light",
        caption="Side view of one sine wave (amplitude exaggerated): parallel sunlight refracted at "
                "the surface (Snell, n = 1.333) converges under each crest. Below the focus the rays "
                "cross: the map from surface to floor folds, and the floor irradiance "
                "E = E0 (1 - F) A0/A1 is largest at the fold's edges, where neighbouring rays meet "
                "(A1 -> 0).", order=5)
def ray_fold():
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    A, lam, depth = 0.035, 0.5, 1.0
    k = 2 * np.pi / lam
    x0 = np.linspace(-0.5, 0.5, 121)
    h = A * np.cos(k * x0)
    N = np.stack([A * k * np.sin(k * x0), np.ones_like(x0), np.zeros_like(x0)], -1)
    N /= np.linalg.norm(N, axis=-1, keepdims=True)
    T = optics.refract(np.broadcast_to([0.0, -1.0, 0.0], N.shape), N, np.full(len(x0), 1 / N_WATER))
    s = (-depth - h) / T[:, 1]
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    ax.add_collection(LineCollection([[(x, 0.25), (x, y)] for x, y in zip(x0, h)], colors="#f0b000", lw=0.5))
    ax.add_collection(LineCollection([[(x, y), (x + si * t[0], y + si * t[1])] for x, y, si, t in zip(x0, h, s, T)],
                                     colors="#1f77b4", lw=0.5, alpha=0.7))
    xs = np.linspace(-0.5, 0.5, 400)
    ax.plot(xs, A * np.cos(k * xs), "k", lw=1.5, label="water surface")
    focal = N_WATER / ((N_WATER - 1) * A * k * k)
    ax.axhline(-focal, color="tab:red", ls=":", lw=1, label=f"paraxial focus under a crest, {focal:.2f} m")
    ax.axhline(-depth, color="0.3", lw=2, label="floor")
    ax.set_xlim(-0.5, 0.5)
    ax.set_ylim(-depth - 0.05, 0.27)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Sunlight refracted by one sine wave (amplitude exaggerated)", fontsize=9)
    from matplotlib.lines import Line2D
    handles, labels = ax.get_legend_handles_labels()
    handles += [Line2D([], [], color="#f0b000", lw=1), Line2D([], [], color="#1f77b4", lw=1)]
    labels += ["sunlight (parallel, from the zenith)", "refracted rays (Snell, n = 1.333)"]
    fig.tight_layout(rect=(0, 0.13, 1, 1))
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    return fig


@figure(LESSON, "wave_height", title="The water surface: a sum of sines",
        caption="Height h(x, z) of the pool surface (five waves that tile the 1 m patch) and the tilt "
                "of its normal. Only the tilt bends light; the caustics follow its curvature.", order=10)
def wave_height():
    s = surface()
    u = (np.arange(SIZE) + 0.5) / SIZE - 0.5
    x, z = np.meshgrid(u, u)
    tilt = np.degrees(np.arccos(s.normal(x, z)[..., 1]))
    fig, (a, b) = _axes(2, 3.4, 3.0)
    fig.colorbar(a.imshow(1e3 * s.height(x, z), cmap="RdBu_r"), ax=a, shrink=0.8, label="h (mm)")
    fig.colorbar(b.imshow(tilt, cmap="viridis"), ax=b, shrink=0.8, label="normal tilt (deg)")
    a.set_title("height h(x, z)", fontsize=9)
    b.set_title("tilt of the normal", fontsize=9)
    fig.tight_layout()
    return fig


@figure(LESSON, "caustic_maps", title="Caustic irradiance, method by method",
        caption="Floor irradiance seen from above (E / E0, same tone map). Left: Guardado & "
                "Sanchez-Crespo's sun-texture lookup, bright where the surface is flat, not where light "
                "focuses. Middle: the forward mesh (N = 128, geometry-shader area ratio). Right: float64 "
                "photon histogram. Titles give the flux reaching the floor, as a fraction of E0 A.",
        order=20)
def caustic_maps():
    imgs = {"GSC (N = 128)": WaterCaustics(surface(), DEPTH, method="gsc").render(SIZE, SIZE, box=BOX),
            "mesh (N = 128)": WaterCaustics(surface(), DEPTH).render(SIZE, SIZE, box=BOX),
            "photons (float64)": reference()}
    fig, axes = _axes(3)
    for ax, (name, img) in zip(axes, imgs.items()):
        ax.imshow(metrics.tonemap(img, exposure=-1.0))
        ax.set_title(f"{name}\nflux {floor_flux(img, 1.0)[1]:.3f}", fontsize=9)
    fig.tight_layout()
    return fig


@figure(LESSON, "error_images", title="Mesh against the photon reference",
        caption="(mesh - photons) / mean, both box filtered over 5 pixels. Geometry-shader area ratio "
                "(left): errors of a few percent along the sharpest lines. Screen-space derivatives "
                "(right): the same away from the cusps, but a sliver triangle that covers a pixel "
                "centre carries its huge A0/A1 there: spikes at the folds.", order=30)
def error_images():
    ref = reference()
    fig, axes = _axes(2, 3.4, 3.2)
    for ax, area in zip(axes, ("geometry", "derivatives")):
        img = WaterCaustics(surface(), DEPTH, area=area).render(SIZE, SIZE, box=BOX)
        err = ((img - ref) / ref.mean())[..., 1]
        im = ax.imshow(err, cmap="RdBu_r", vmin=-0.5, vmax=0.5)
        ax.set_title(f"area={area!r}\nmean |error| {np.abs(err).mean():.3f}", fontsize=9)
    fig.colorbar(im, ax=list(axes), shrink=0.8, label="relative error (green channel)")
    return fig


@figure(LESSON, "folds", title="Deeper floors: the light folds",
        caption="At 2 m the refracted sheet of light has folded over itself: left the caustic map, "
                "right how many sheets cover each floor point (1, 3, 5, ...). Caustic lines are the "
                "edges of the folds, where A1 -> 0 and the area ratio is clamped.", order=40)
def folds():
    wc = WaterCaustics(surface(), 2.0, grid=128)
    img, sheets = wc.render(SIZE, SIZE), wc.sheet_count(SIZE, SIZE)
    fig, (a, b) = _axes(2, 3.4, 3.0)
    a.imshow(metrics.tonemap(box_filter(img, 3), exposure=-1.0))
    a.set_title("caustic map, depth 2 m", fontsize=9)
    import matplotlib
    from matplotlib.colors import BoundaryNorm
    levels = np.arange(1, max(3, int(sheets.max())) + 1, 2)          # 1, 3, 5, ...: an odd count of sheets
    norm = BoundaryNorm(np.append(levels - 1, levels[-1] + 1), len(levels))
    shown = b.imshow(sheets, cmap=matplotlib.colormaps["magma"].resampled(len(levels)), norm=norm)
    fig.colorbar(shown, ax=b, shrink=0.8, ticks=levels, label="sheets of light (odd counts)")
    b.set_title("sheets over each point", fontsize=9)
    fig.tight_layout()
    return fig


@figure(LESSON, "pool_floor", title="A pool floor lit by caustics",
        caption="The floor tiles as a diver sees them: albedo / pi x (caustic irradiance + 15% sky "
                "light), absorbed by pure water along the view ray (red fades first). The grout lines "
                "are box filtered and the caustic map mipmapped over each sample's footprint, so toward "
                "the horizon both fade to their average instead of shimmering.", order=50,
        exposure=1.0)
def pool_floor():
    from .common import hero
    img = WaterCaustics(surface(), DEPTH, grid=128).floor_image(512, 320, box=3)
    fig, _ = hero(img, "A pool floor 1 m deep lit by caustics, as a diver sees it",
                  "albedo / pi x (caustic irradiance + 15 % sky light), absorbed by the water along the view ray",
                  exposure=1.0)
    return fig


#: The pool_scene figure's camera: above the pool's near edge, looking down into it, so the water
#: fills the frame (74 % of the render is water) and the floor is seen through the surface (the
#: scene's own camera showed the box from the side: 55 % water, the rest background).
POOL_CAMERA = dict(eye=(0.0, 1.6, 0.9), target=(0.0, -0.6, 0.0), fov_y=30.0)


@figure(LESSON, "pool_scene", title="The pool through the planner",
        caption="glfx.render of the built-in 'pool' scene, seen from above its near edge: the floor inside the "
                "water reads its caustic map (caustics='mesh', right: the map itself, from above) in its surface "
                "pass, and the water sees the lit floor through its dynamic cube map, taken from the water's "
                "centre. Left: the cube read as if the floor were far away (cube_parallax='off', as a plain "
                "cube map is): every refracted ray lands on about the same magnified patch, the caustic lines "
                "smeared into broad streaks. Middle: read against the floor's box from where the ray leaves "
                "the water (cube_parallax='boxes', the default; Bjorke 2004): the floor and its caustic net "
                "appear where the rays meet them. `glfx plan pool` lists the passes.", order=60)
def pool_scene():
    import matplotlib.pyplot as plt
    from ..renderer import render
    from ..scene import Camera
    from ..scenes import builtin
    from .common import DPI
    scene = builtin("pool")
    scene.camera = Camera(**POOL_CAMERA)
    off = render(scene, 384, 288, cube_parallax="off")
    img = render(scene, 384, 288)
    wc = WaterCaustics(surface(), DEPTH, light=scene.lights[0])
    cmap_img = wc.render(288, 288, box=3)
    fig, (a0, a, b) = plt.subplots(1, 3, figsize=((384 + 384 + 288) / DPI + 1.6, 288 / DPI + 1.0),
                                   gridspec_kw={"width_ratios": (384, 384, 288)}, layout="constrained")
    fig.suptitle("The built-in 'pool' scene through glfx.render, and the caustic map its floor reads", fontsize=10)
    for ax, im, t in ((a0, off, "cube_parallax='off': the floor as if far away"),
                      (a, img, "cube_parallax='boxes' (default): where rays meet it")):
        ax.imshow(metrics.tonemap(im, -1.5), interpolation="antialiased")
        ax.set_title(t + ", exposure -1.5", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    b.imshow(metrics.tonemap(cmap_img, -2.5), interpolation="antialiased", extent=(-0.5, 0.5, 0.5, -0.5))
    b.set_title("the floor's caustic map (mesh), from above, exposure -2.5", fontsize=8)
    b.set_xlabel("x (m)")
    b.set_ylabel("z (m)")
    return fig
