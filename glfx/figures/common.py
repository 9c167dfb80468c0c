"""Helpers the tour figures share: renders shown as labelled matplotlib figures.

The tour saves figures at 100 dpi, so an image drawn ``pixels / DPI`` inches wide is shown at
its own resolution: a hero image is rendered at least :data:`HERO` pixels on its long side and
drawn at that size, with its title (and a subtitle saying what it shows) inside the PNG.
"""
from __future__ import annotations

import numpy as np

from .. import metrics

#: The tour's dots per inch (glfx.tour._save).
DPI = 100
#: Pixels on the long side of a hero image: legible on a projector.
HERO = 512


def pyplot():
    import matplotlib.pyplot as plt   # the tour selects Agg; a notebook keeps its inline backend
    return plt


def hero(image, title, subtitle="", exposure=0.0, extent=None):
    """One linear (H, W, 3) image drawn at its own resolution under a title and an optional
    subtitle; returns ``(fig, ax)`` so a caller can label axes or annotate. Axes are hidden
    unless ``extent`` (imshow's) is given."""
    plt = pyplot()
    h, w = np.asarray(image).shape[:2]
    lines = 1 + subtitle.count("\n") + bool(subtitle)
    fig = plt.figure(figsize=(w / DPI + 0.9 * (extent is not None), h / DPI + 0.25 + 0.17 * lines
                              + 0.45 * (extent is not None)))
    ax = fig.add_subplot()
    ax.imshow(metrics.tonemap(image, exposure), interpolation="antialiased", extent=extent)
    ax.set_title(title + (f"\n{subtitle}" if subtitle else ""), fontsize=9)
    if extent is None:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout(pad=0.3)
    return fig, ax


def panels(images, titles, suptitle="", exposure=0.0, pixels=None):
    """Linear images side by side, each under its title, drawn at ``pixels`` per image side
    (default: their own width), with an optional figure title; returns ``(fig, axes)``."""
    plt = pyplot()
    h, w = np.asarray(images[0]).shape[:2]
    w_in = (pixels or w) / DPI
    h_in = w_in * h / w
    fig, axes = plt.subplots(1, len(images), figsize=(w_in * len(images) + 0.1 * len(images),
                                                      h_in + 0.45 + 0.3 * bool(suptitle)), squeeze=False)
    for ax, img, t in zip(axes[0], images, titles):
        ax.imshow(metrics.tonemap(img, exposure), interpolation="antialiased")
        ax.set_title(t, fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.tight_layout(pad=0.3, rect=(0, 0, 1, 1 - 0.3 * bool(suptitle) / fig.get_figheight()))
    return fig, axes[0]
