"""Tour figures of lesson 05 (transmittance), thickness: two passes against depth peeling and the
k-buffer, the peeled layers, the slide's convexity assumption and how peeling converges (slide
"Transmittance", statement 8; Everitt 2001, Bavoil et al. 2007). Absorption's figure is
glfx/figures/absorption.py.
"""
from __future__ import annotations

import numpy as np

from ..renderer import render
from ..ladders.thickness import ladder_scene
from ..passes.thickness import thickness_map
from ..tour import figure

LESSON = "05_transmittance"
#: Pixels per side of each convex_assumption panel (drawn at that size: legible on a projector).
CONVEX_SIZE = 320


def _imshow(ax, img, title, cmap="magma", vmax=None):
    im = ax.imshow(np.where(np.isnan(img), 0.0, img), cmap=cmap, vmin=0.0, vmax=vmax)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    return im


@figure(LESSON, "thickness_map", title="Thickness map and depth complexity",
        caption="Left: the view-ray thickness of the wine glass seen from above (additive pass, "
                "exact for a closed mesh). Right: surfaces crossed per pixel (k-buffer count): "
                "up to 8, so two passes cannot be enough.", order=20)
def thickness_and_complexity():
    import matplotlib.pyplot as plt
    scene = ladder_scene()
    add = thickness_map(scene, 0, 128, 128, "additive", with_layers=False)
    kb = thickness_map(scene, 0, 128, 128, "kbuffer", 8, with_layers=False)
    fig, axes = plt.subplots(1, 2, figsize=(7.0, 3.3))
    fig.colorbar(_imshow(axes[0], add.thickness, "thickness d (world units)"), ax=axes[0], shrink=0.8,
                 label="d (world units)")
    im = _imshow(axes[1], kb.count, "crossings per pixel", cmap="viridis", vmax=8)
    fig.colorbar(im, ax=axes[1], shrink=0.8, ticks=range(0, 9, 2), label="surfaces crossed")
    fig.tight_layout()
    return fig


@figure(LESSON, "peeled_layers", title="Depth peeling, layer by layer",
        caption="Everitt's depth peeling: pass k keeps the nearest surface beyond layer k-1. "
                "Each panel is one layer's distance along the view ray; blue titles are front "
                "faces entering the glass, red back faces leaving. d = sum of (leave - enter).",
        order=30)
def peeled_layers():
    import matplotlib
    import matplotlib.pyplot as plt
    r = thickness_map(ladder_scene(), 0, 128, 128, "peel", 8)
    lo, hi = float(np.nanmin(r.layers)), float(np.nanmax(r.layers))
    cmap = matplotlib.colormaps["cividis"].with_extremes(bad="white")
    fig, axes = plt.subplots(2, 4, figsize=(9.6, 5.6))
    for k, ax in enumerate(axes.ravel()):
        front, back = int((r.facing[k] < 0).sum()), int((r.facing[k] > 0).sum())
        im = ax.imshow(r.layers[k], cmap=cmap, vmin=lo, vmax=hi)      # NaN: no surface left (white)
        ax.set_title(f"layer {k + 1}: {front} in, {back} out", fontsize=9,
                     color="tab:blue" if front >= back else "tab:red")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("Depth peeling of the wine glass seen from above, 8 layers (white: no surface left)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.9, 0.96))
    fig.colorbar(im, cax=fig.add_axes((0.91, 0.12, 0.018, 0.76)), label="distance along the view ray (world units)")
    return fig


@figure(LESSON, "convex_assumption", title="The convex assumption failing",
        caption="Two passes (farthest back face minus nearest front face) count the air inside the "
                "cup as glass: the bowl comes out far too dark. The additive pass (like peeling all "
                "layers or the k-buffer) matches the ray-cast thickness to 2e-5.", order=40)
def convex_assumption():
    import matplotlib.pyplot as plt
    from .common import DPI
    n = CONVEX_SIZE
    scene = ladder_scene()
    two = thickness_map(scene, 0, n, n, "two-pass", with_layers=False).thickness
    exact = thickness_map(scene, 0, n, n, "additive", with_layers=False).thickness
    vmax = float(two.max())
    side = n / DPI                      # each panel at its own resolution: the staircase reads
    fig, axes = plt.subplots(2, 2, figsize=(2 * side + 1.3, 2 * side + 0.9), layout="constrained")
    fig.suptitle("The wine glass from above: two passes count the air in the cup as glass", fontsize=10)
    _imshow(axes[0, 0], two, "two-pass thickness (back - front)", vmax=vmax)
    im = _imshow(axes[0, 1], exact, "additive thickness (exact)", vmax=vmax)
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.85, label="thickness d (world units)")
    for ax, mode in zip(axes[1], ("two-pass", "additive")):
        img = render(scene, n, n, thickness=mode, samples=2)
        ax.imshow(np.clip(img, 0.0, 1.0) ** (1 / 2.2), interpolation="antialiased")
        ax.set_title(f"rendered, thickness={mode!r}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    return fig


@figure(LESSON, "peel_convergence", title="Peeling converges with K",
        caption="Largest and mean thickness error as the number of peeled layers K grows (wine "
                "glass from above; peeling K layers keeps the first K of the 8 peeled here), "
                "against the additive pass, which is exact for a closed mesh (it matches the "
                "ray-cast oracle to 2e-5: tests/test_thickness.py). Two-pass and the k-buffer "
                "(K = 4 and 8) for comparison.", order=50)
def peel_convergence():
    import matplotlib.pyplot as plt
    from ..thickness import resolve_crossings
    scene = ladder_scene()
    exact = thickness_map(scene, 0, 64, 64, "additive", with_layers=False).thickness
    peel = thickness_map(scene, 0, 64, 64, "peel", 8)
    crossings = np.moveaxis(np.nan_to_num(peel.layers) * peel.facing, 0, -1)
    ks = np.arange(1, 9)
    errs = np.array([np.abs(resolve_crossings(crossings[..., :k]) - exact) for k in ks])
    fig, ax = plt.subplots(figsize=(5.8, 3.7))
    ax.semilogy(ks, np.maximum(errs.max(axis=(1, 2)), 1e-7), "o-", label="peel: max error")
    ax.semilogy(ks, np.maximum(errs.mean(axis=(1, 2)), 1e-9), "s--", label="peel: mean error")
    for mode, k, color, ls in (("two-pass", 2, "r", ":"), ("kbuffer", 4, "g", "-."), ("kbuffer", 8, "k", "-")):
        e = np.abs(thickness_map(scene, 0, 64, 64, mode, k, with_layers=False).thickness - exact).max()
        label = f"{mode}{f' K={k}' if mode == 'kbuffer' else ''}: max error"
        ax.axhline(max(float(e), 1e-7), ls=ls, color=color, lw=1, label=label)
    ax.set_xlabel("peeled layers K")
    ax.set_ylabel("thickness error (world units)")
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig
