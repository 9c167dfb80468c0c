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
from .common import HERO, hero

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
    a.axhline(1.0, color="k", lw=1, label="corrected k (= GLSL refract), both n")
    a.set(xlabel="angle of incidence (deg)", ylabel="|t|", title="length of t", ylim=(0.3, 1.08))
    b.set(xlabel="angle of incidence (deg)", ylabel="degrees", title="direction error of the slide's t")
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    fig.legend(*a.get_legend_handles_labels(), loc="lower center", ncol=3, fontsize=8, frameon=False)
    return fig


@figure("02_refraction", "sphere_single", title="Glass sphere, single interface",
        caption="The slide's refraction shader: reflection and refraction mixed by exact Fresnel, the refracted "
                "ray reading the environment directly (ior 1.5, per fragment).", order=20)
def sphere_single():
    img = render(sphere(Glass(ior=N_GLASS)), HERO, HERO, envmap="procedural", samples=2)
    fig, _ = hero(img, "A glass sphere (n = 1.5), single interface",
                  "reflection and refraction mixed by exact Fresnel; the refracted ray reads the environment")
    return fig


#: The inside view: 0.9 R from the centre, looking through the far side.
INSIDE_CAMERA = Camera(eye=(0.0, 0.0, 0.9), target=(0.0, 0.0, -1.0), fov_y=120.0)


def inside_incidence(camera, width, height):
    """Per pixel, float64: the camera ray from inside the unit sphere, the point where it meets
    the sphere (its outward normal) and the cosine of the angle of incidence there."""
    from .. import reference
    d = reference.camera_rays(camera.eye, camera.target, camera.up, camera.fov_y, width, height)
    e = np.asarray(camera.eye, np.float64)
    b = d @ e
    t = -b + np.sqrt(b * b - (e @ e - 1.0))
    p = e + t[..., None] * d
    return d, p, np.einsum("...k,...k->...", d, p)


@figure("02_refraction", "inside_tir_ring", title="From inside a glass sphere: the TIR ring",
        caption="Camera inside the sphere (0.9 R from the centre, 120 degree view), single interface: beyond the "
                "critical angle (41.8 degrees, dashed) the surface is a perfect mirror, R = 1, and the ring "
                "reflects the distant environment (one bounce, looked up in the map, not the sphere's inside); "
                "within it, the refracted view out.", order=30)
def inside_tir_ring():
    n = HERO
    img = render(sphere(Glass(ior=N_GLASS), INSIDE_CAMERA), n, n, envmap="procedural", samples=2)
    critical = float(np.degrees(optics.critical_angle(N_GLASS, 1.0)))
    fig, ax = hero(img, "From inside a glass sphere (n = 1.5): the TIR ring",
                   "single interface: beyond the critical angle the ring mirrors the distant environment\n"
                   "(one lookup in the map), not the inside of the sphere")
    _, _, cos_i = inside_incidence(INSIDE_CAMERA, n, n)
    ax.contour(np.degrees(np.arccos(np.clip(cos_i, -1, 1))), levels=[critical], colors="#ffcc00",
               linestyles="--", linewidths=1.0)
    ax.text(n * 0.5, n * 0.04, f"total internal reflection (incidence > {critical:.1f} deg)", ha="center",
            va="top", fontsize=8, color="w", bbox=dict(boxstyle="round,pad=0.2", fc="0.1", ec="none", alpha=0.6))
    ax.text(n * 0.5, n * 0.6, "refracted view out", ha="center", va="center", fontsize=8, color="w",
            bbox=dict(boxstyle="round,pad=0.2", fc="0.1", ec="none", alpha=0.6))
    return fig
