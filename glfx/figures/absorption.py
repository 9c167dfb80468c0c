"""Tour figures of lesson 05 (transmittance), Beer-Lambert with a colour at depth: the same colour
reached at a shallow and a deep absorption depth (slide "Basic Transmittance", statement 7), and
the transmittance curves of a picker colour decoded right and wrong.
"""
from __future__ import annotations

import numpy as np

from .. import optics, scenes
from ..materials import Glass
from ..renderer import render
from ..scene import Object, Scene
from ..tour import figure
from .common import panels, pyplot

LESSON = "05_transmittance"
#: The amber of the figures: a colour picker's sRGB value, reached at the absorption depth.
AMBER = "#ffb070"
DEPTHS = (0.05, 1.5)


def _with_glass(scene, glass):
    o = scene.objects[0]
    return Scene(camera=scene.camera, environment=scene.environment,
                 objects=[Object(o.mesh, glass, o.transform, o.name)])


def absorption_views(size=256, depths=DEPTHS, samples=2):
    """The amber torus with :data:`AMBER` reached at each of ``depths``: linear (size, size, 3) renders."""
    base = scenes.builtin("torus")
    return [render(_with_glass(base, Glass(ior=1.5, absorption_color=AMBER, absorption_depth=depth)),
                   size, size, thickness="additive", samples=samples) for depth in depths]


@figure(LESSON, "absorption_high_low", title="High and low absorption",
        caption="The amber torus with the same colour reached at depth 0.05 (left, high absorption "
                "coefficient) and at depth 1.5 (right, low): T = color^(d / depth) per channel, "
                "multiplied into the refracted light, with Fresnel reflection on top.", order=10)
def absorption_high_low():
    sigmas = [Glass(ior=1.5, absorption_color=AMBER, absorption_depth=d).sigma() for d in DEPTHS]
    titles = [f"{kind}, depth {d:g}\nsigma r/g/b = {s[0]:.2g} / {s[1]:.3g} / {s[2]:.3g} per unit"
              for kind, d, s in zip(("high absorption", "low absorption"), DEPTHS, sigmas)]
    fig, _ = panels(absorption_views(), titles,
                    suptitle=f"Colour {AMBER} reached at two depths: T = colour^(d / depth) per channel")
    return fig


def transmittance_curves(colour=AMBER, depth=0.3, d_max=1.5):
    """Per channel: T(d) for the picker colour decoded to linear (right) and with its sRGB values
    taken as linear (wrong), float64; returns (d, right (n, 3), wrong (n, 3))."""
    right = Glass(ior=1.5, absorption_color=colour, absorption_depth=depth).sigma()
    srgb = np.array([int(colour[i:i + 2], 16) / 255 for i in (1, 3, 5)])
    wrong = optics.absorption_sigma(srgb, depth)
    d = np.linspace(0.0, d_max, 200)
    each = lambda sigma: np.broadcast_to(sigma, d.shape + (3,))      # noqa: E731 - one sigma per sample of d
    return d, optics.beer_lambert(each(right), d), optics.beer_lambert(each(wrong), d)


@figure(LESSON, "transmittance_curves", title="Transmittance of a picker colour, decoded right and wrong",
        caption="T = exp(-sigma d) per channel for the amber #ffb070 reached at depth 0.3. One panel per "
                "channel: decoding the picker's sRGB value to linear (solid) against taking it as linear "
                "(dashed, too little absorption). Red is 1.0 in both encodings: its two curves are the same "
                "line, T = 1.", order=5)
def transmittance_figure(depth=0.3):
    plt = pyplot()
    d, right, wrong = transmittance_curves(AMBER, depth)
    fig, axes = plt.subplots(1, 3, figsize=(10.0, 3.3), sharey=True)
    for k, (ax, name, colour) in enumerate(zip(axes, ("red", "green", "blue"), ("tab:red", "tab:green", "tab:blue"))):
        ax.plot(d, right[:, k], color=colour, lw=2.2, label="linear colour (correct)")
        ax.plot(d, wrong[:, k], color="k", ls="--", lw=1.2, label="sRGB value taken as linear (wrong)")
        ax.axvline(depth, color="0.5", lw=0.8, ls=":")
        ax.set(xlabel="thickness d (world units)", title=f"{name} channel", ylim=(-0.03, 1.1))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("transmittance T")
    axes[0].text(depth + 0.03, 0.5, f"depth {depth:g}: T = the colour", fontsize=7, color="0.3")
    axes[0].text(0.75, 0.9, "both encodings: 1.0,\nthe two lines coincide", fontsize=7, ha="center", va="top")
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    from matplotlib.lines import Line2D
    keys = [Line2D([], [], color="0.35", lw=2.2), Line2D([], [], color="k", ls="--", lw=1.2)]
    fig.legend(keys, ["decoded to linear (correct; the channel's colour)", "sRGB value taken as linear (wrong)"],
               loc="lower center", ncol=2, fontsize=8, frameon=False)
    return fig
