"""Tour figures of lesson 06: the built-in scenes of glass seen through glass (issue 13).

Each of ``glass_on_table``, ``glass_of_wine``, ``ice_in_water`` and ``paperweight``
(:mod:`glfx.scenes`) rendered by the traced reference (``trace_depth="auto"``) beside the
real-time rungs that see the most of it: the single interface, Davis & Wyman and the layered
march; each panel's title gives its SSIM against traced and its time per frame, measured as the
figure is made (one frame after a warm-up render, on whatever renders the tour;
llvmpipe on a shared CPU is slow and noisy, so the times are a guide, ``glfx bench`` the measure).
160 x 120 pixels, the environment evaluated exactly (``envmap="procedural"``), so each rung's
error is its refraction (and its dynamic cube maps) alone.
"""
from __future__ import annotations

import time

import numpy as np

from .. import metrics, scenes
from ..renderer import render
from ..tour import figure
from .multiple_refraction import LESSON, _plt

W, H = 160, 120
FRAMES = 1
RUNGS = (("single interface", {"refraction": "single"}),
         ("Davis & Wyman", {"refraction": "davis-wyman"}),
         ("layered", {"refraction": "layered"}))


def timed(scene, **options):
    """``(image, ms)``: a warm-up render (compiles, caches), then the median of :data:`FRAMES`."""
    img = render(scene, W, H, envmap="procedural", **options)
    times = []
    for _ in range(FRAMES):
        t = time.perf_counter()
        img = render(scene, W, H, envmap="procedural", **options)
        times.append(1000.0 * (time.perf_counter() - t))
    return img, float(np.median(times))


def compare(name: str) -> list:
    """``[(title, image, ssim or None, ms)]``: traced first, then :data:`RUNGS`."""
    scene = scenes.builtin(name)
    ref, t_ref = timed(scene, refraction="traced")
    out = [("traced (reference)", ref, None, t_ref)]
    for title, opts in RUNGS:
        img, ms = timed(scene, **opts)
        out.append((title, img, metrics.ssim(img, ref), ms))
    return out


def _figure(name: str):
    plt = _plt()
    rows = compare(name)
    fig, axes = plt.subplots(1, len(rows), figsize=(2.1 * len(rows), 2.25))
    t_ref = rows[0][3]
    for ax, (title, img, s, ms) in zip(axes, rows):
        ax.imshow(metrics.tonemap(img))
        what = "reference" if s is None else f"SSIM {s:.3f}"
        ax.set_title(f"{title}\n{what}, {ms:.0f} ms" + ("" if s is None else f" ({ms / t_ref:.2f}x)"), fontsize=7.5)
        ax.axis("off")
    fig.suptitle(f"{name}: {W}x{H}, SSIM against traced; ms per frame (x: of traced's)", fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig


@figure(LESSON, "scene_glass_on_table", title="A wine glass and a ball on a checker table",
        caption="Opaque objects seen through glass: the table reaches the real-time rungs only through each glass "
                "object's dynamic cube map, drawn from the object's centre and read from where each ray leaves against "
                "the table's box (cube_parallax='boxes'; the lookup's parallax corrected), where the tracer follows "
                "the refracted path to it; the layered march also follows the ball's and the stem's inner interfaces. "
                "Times: one frame after a warm-up, on the machine that made the tour.", order=70)
def scene_glass_on_table():
    return _figure("glass_on_table")


@figure(LESSON, "scene_glass_of_wine", title="Red wine in a clear glass: three media",
        caption="Air, glass (n = 1.5) and wine (n = 1.34, absorbing) meeting at the bowl's wall. The tracer keeps a "
                "medium stack and crosses glass-wine with n = 1.34/1.5, as does the layered march (the medium after "
                "every layer, highest rank held). Single and Davis & Wyman shade the bowl, nearest, by its own pass, "
                "which sees the wine only in its cube map, drawn from the glass's centre: the red is mostly lost.",
        order=71)
def scene_glass_of_wine():
    return _figure("glass_of_wine")


@figure(LESSON, "scene_ice_in_water", title="Ice cubes (n = 1.309) in water (n = 1.333)",
        caption="The ice's index is close to the water's (ratio 0.98 at its faces), so in the traced reference "
                "the cubes are faint. Single and Davis & Wyman see the ice only in the water's cube map, drawn from "
                "the block's centre; the layered march crosses water-ice with n = 1.309/1.333. The table reaches "
                "every real-time rung only through cube maps (read against its box, cube_parallax='boxes').", order=72)
def scene_ice_in_water():
    return _figure("ice_in_water")


@figure(LESSON, "scene_paperweight", title="An air bubble inside a glass paperweight",
        caption="A bubble (n = 1) inside lead glass (n = 1.5): the interface ratio is 1/1.5, so the bubble is a "
                "diverging lens that reflects totally at its rim. Single and Davis & Wyman see it only in the "
                "sphere's cube map; the layered march crosses glass-air at both of its faces.", order=73)
def scene_paperweight():
    return _figure("paperweight")
