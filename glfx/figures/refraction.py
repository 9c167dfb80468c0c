"""Tour figures of lesson 02 (refraction), and the helpers the figures of lessons 03 (Fresnel,
glfx/figures/fresnel.py) and 04 (dispersion, glfx/figures/dispersion.py) share.

Plots come from the float64 twins (:mod:`glfx.optics`); images are renders of a unit glass
sphere in the procedural studio environment (evaluated exactly), at most 192 x 192 pixels.
"""
from __future__ import annotations

import numpy as np

from .. import optics
from ..materials import Glass
from ..renderer import render
from ..scene import Camera
from ..scenes import glass_sphere
from ..tour import figure

SIZE = 160
N_GLASS = 1.5


def sphere(material, camera=None, subdivisions=5):
    return glass_sphere(material, subdivisions=subdivisions, camera=camera)


def side_by_side(*images, gap=4):
    """Images side by side with a white gap between them."""
    h = images[0].shape[0]
    sep = np.ones((h, gap, 3), np.float32)
    parts = [images[0]]
    for im in images[1:]:
        parts += [sep, im]
    return np.concatenate(parts, axis=1)


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def incident_l(theta):
    """L = -I for incidence angles theta from the normal +Y."""
    return np.stack([-np.sin(theta), np.cos(theta), np.zeros_like(theta)], -1)


# ----------------------------------------------------------------------------- 02 refraction

@figure("02_refraction", "bec97_slide", title="The slide's refraction formula as printed",
        caption="Bec97 with the slide's extra factor n in k: |t| is not 1 and the direction is off by up to "
                "11.5 degrees (n = 1/1.5); the corrected k = sqrt(1 + (w - n)(w + n)) equals GLSL refract().",
        order=10)
def bec97_slide():
    plt = pyplot()
    theta = np.radians(np.linspace(0.0, 89.5, 300))
    L, N = incident_l(theta), np.array([0.0, 1.0, 0.0])
    fig, (a, b) = plt.subplots(1, 2, figsize=(8.0, 3.0))
    for n, colour in ((1 / 1.5, "tab:blue"), (1 / 2.42, "tab:red")):
        slide, right = optics.refract_bec97_slide(L, N, n), optics.refract_bec97(L, N, n)
        length = np.linalg.norm(slide, axis=-1)
        cos_err = np.clip(np.sum(slide * right, -1) / length, -1.0, 1.0)
        a.plot(np.degrees(theta), length, color=colour, label=f"slide, n = 1/{1 / n:.3g}")
        b.plot(np.degrees(theta), np.degrees(np.arccos(cos_err)), color=colour)
    a.axhline(1.0, color="k", lw=1, label="corrected (= refract)")
    a.set(xlabel="angle of incidence (deg)", ylabel="|t|", title="length of t")
    b.set(xlabel="angle of incidence (deg)", ylabel="degrees", title="direction error of the slide's t")
    a.legend(fontsize=7)
    fig.tight_layout()
    return fig


@figure("02_refraction", "sphere_single", title="Glass sphere, single interface",
        caption="The slide's refraction shader: reflection and refraction mixed by exact Fresnel, the refracted "
                "ray reading the environment directly (ior 1.5, per fragment).", order=20)
def sphere_single():
    return render(sphere(Glass(ior=N_GLASS)), SIZE, SIZE, envmap="procedural")


@figure("02_refraction", "inside_tir_ring", title="From inside a glass sphere: the TIR ring",
        caption="Camera inside the sphere (0.9 R from the centre, 120 degree view), single interface: beyond the "
                "critical angle (41.8 degrees) the surface is a perfect mirror, R = 1, and the ring reflects the "
                "distant environment (one bounce, looked up in the map, not the sphere's inside); within it, the "
                "refracted view out.", order=30)
def inside_tir_ring():
    cam = Camera(eye=(0.0, 0.0, 0.9), target=(0.0, 0.0, -1.0), fov_y=120.0)
    return render(sphere(Glass(ior=N_GLASS), cam), SIZE, SIZE, envmap="procedural")
