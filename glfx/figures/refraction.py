"""Tour figures of lessons 02 (refraction), 03 (Fresnel) and 04 (dispersion).

Plots come from the float64 twins in :mod:`glfx.optics`; images are renders of a unit glass
sphere in the procedural studio environment (evaluated exactly), at most 192 x 192 pixels.
"""
from __future__ import annotations

import numpy as np

from .. import metrics, optics
from ..materials import Glass
from ..renderer import render
from ..scene import Camera
from ..scenes import glass_sphere
from ..tour import figure

SIZE = 160
N_GLASS = 1.5


def _sphere(material, camera=None, subdivisions=5):
    return glass_sphere(material, subdivisions=subdivisions, camera=camera)


def _row(*images, gap=4):
    """Images side by side with a white gap between them."""
    h = images[0].shape[0]
    sep = np.ones((h, gap, 3), np.float32)
    parts = [images[0]]
    for im in images[1:]:
        parts += [sep, im]
    return np.concatenate(parts, axis=1)


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _incident_l(theta):
    """L = -I for incidence angles theta from the normal +Y."""
    return np.stack([-np.sin(theta), np.cos(theta), np.zeros_like(theta)], -1)


# ----------------------------------------------------------------------------- 02 refraction

@figure("02_refraction", "bec97_slide", title="The slide's refraction formula as printed",
        caption="Bec97 with the slide's extra factor n in k: |t| is not 1 and the direction is off by up to "
                "11.5 degrees (n = 1/1.5); the corrected k = sqrt(1 + (w - n)(w + n)) equals GLSL refract().",
        order=10)
def bec97_slide():
    plt = _plt()
    theta = np.radians(np.linspace(0.0, 89.5, 300))
    L, N = _incident_l(theta), np.array([0.0, 1.0, 0.0])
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
    return render(_sphere(Glass(ior=N_GLASS)), SIZE, SIZE, envmap="procedural")


@figure("02_refraction", "inside_tir_ring", title="From inside a glass sphere: the TIR ring",
        caption="Camera inside the sphere (0.9 R from the centre, 120 degree view): beyond the critical angle "
                "(41.8 degrees) the surface is a perfect mirror, R = 1.", order=30)
def inside_tir_ring():
    cam = Camera(eye=(0.0, 0.0, 0.9), target=(0.0, 0.0, -1.0), fov_y=120.0)
    return render(_sphere(Glass(ior=N_GLASS), cam), SIZE, SIZE, envmap="procedural")


# ----------------------------------------------------------------------------- 03 Fresnel

@figure("03_fresnel", "reflectance", title="Reflectance against angle",
        caption="Exact unpolarised Fresnel (with R_s and R_p) and Schlick, air to glass and glass to air. "
                "R_p vanishes at Brewster's angle; from inside, R = 1 beyond the critical angle.", order=10)
def reflectance():
    plt = _plt()
    deg = np.linspace(0.0, 90.0, 901)
    ci = np.cos(np.radians(deg))
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.0), sharey=True)
    for ax, (n1, n2) in zip(axes, ((1.0, N_GLASS), (N_GLASS, 1.0))):
        ax.plot(deg, optics.fresnel_exact(ci, n1, n2), "k", label="exact")
        ax.plot(deg, optics.fresnel_schlick(ci, n1, n2), "tab:orange", ls="--", label="Schlick")
        ax.plot(deg, optics.fresnel_s(ci, n1, n2), "tab:blue", lw=0.8, label="R_s")
        ax.plot(deg, optics.fresnel_p(ci, n1, n2), "tab:green", lw=0.8, label="R_p")
        brewster = np.degrees(optics.brewster_angle(n1, n2))
        ax.axvline(brewster, color="tab:green", ls=":", lw=0.8, label=f"Brewster {brewster:.1f} deg")
        if n1 > n2:
            critical = np.degrees(optics.critical_angle(n1, n2))
            ax.axvline(critical, color="tab:red", ls=":", lw=0.8, label=f"critical {critical:.1f} deg")
        ax.set(xlabel="angle of incidence (deg)", title=f"n1 = {n1:g} to n2 = {n2:g}")
        ax.legend(fontsize=7, loc="center left")
    axes[0].set_ylabel("reflectance R")
    fig.tight_layout()
    return fig


@figure("03_fresnel", "schlick_error", title="Schlick's error",
        caption="Schlick minus exact. Corrected Schlick (cos theta_t inside the denser medium) stays within "
                "0.036; using cos theta_i inside is off by up to 0.96 (just beyond the critical angle).", order=20)
def schlick_error():
    plt = _plt()
    deg = np.linspace(0.0, 90.0, 901)
    ci = np.cos(np.radians(deg))
    r0 = float(optics.fresnel_r0(1.0, N_GLASS))
    fig, ax = plt.subplots(figsize=(5.0, 3.0))
    ax.plot(deg, optics.fresnel_schlick(ci, 1.0, N_GLASS) - optics.fresnel_exact(ci, 1.0, N_GLASS),
            label="air to glass")
    ax.plot(deg, optics.fresnel_schlick(ci, N_GLASS, 1.0) - optics.fresnel_exact(ci, N_GLASS, 1.0),
            label="glass to air, cos theta_t")
    ax.plot(deg, r0 + (1 - r0) * (1 - ci) ** 5 - optics.fresnel_exact(ci, N_GLASS, 1.0), ls=":",
            label="glass to air, cos theta_i (wrong)")
    ax.set(xlabel="angle of incidence (deg)", ylabel="Schlick - exact", ylim=(-1.0, 0.1),
           title=f"Schlick minus exact Fresnel, n = {N_GLASS:g}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


@figure("03_fresnel", "sphere_exact_schlick", title="Exact, Schlick and their difference",
        caption="Same sphere with fresnel='exact' (left) and 'schlick' (middle); right: |exact - schlick| x 20, "
                "which lives at the rim, where R rises fastest.", order=30)
def sphere_exact_schlick():
    scene = _sphere(Glass(ior=N_GLASS))
    exact = render(scene, 128, 128, envmap="procedural")
    schlick = render(scene, 128, 128, envmap="procedural", fresnel="schlick")
    return _row(exact, schlick, np.abs(exact - schlick) * 20.0)


# ----------------------------------------------------------------------------- 04 dispersion

@figure("04_dispersion", "refraction_vs_dispersion", title="Refraction only, then with dispersion",
        caption="Dense flint N-SF11 (V_d 25.7): one index (left), the slide's three lookups (middle), "
                "16 wavelengths with CIE weights (right). Bottom row: the rim, 4x: three ghost images with "
                "gaps for rgb, a continuous fringe for 16 wavelengths.", order=10)
def refraction_vs_dispersion():
    scene = _sphere(Glass(ior="sf11"))
    opts = {"envmap": "procedural"}
    imgs = [render(scene, 128, 128, dispersion=d, wavelengths=16, **opts) for d in ("none", "rgb", "spectral")]
    zoom = [np.repeat(np.repeat(im[40:72, 8:40], 4, 0), 4, 1) for im in imgs]   # the left rim, 4x
    top, bottom = _row(*imgs), _row(*zoom)
    return np.concatenate([top, np.ones((4, top.shape[1], 3), np.float32), bottom], axis=0)


@figure("04_dispersion", "spectral_weights", title="Spectral weights",
        caption="Per-wavelength RGB weights from the CIE matching functions (Wyman et al. 2013), clamped at 0 "
                "and normalised so each channel sums to 1: a white environment stays white.", order=20)
def spectral_weights():
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.0, 3.0))
    lam = optics.spectral_wavelengths(16)
    w = optics.spectral_weights(lam)
    for c, colour in enumerate(("tab:red", "tab:green", "tab:blue")):
        ax.plot(lam, w[:, c], "o-", color=colour, ms=3)
    ax.set(xlabel="wavelength (nm)", ylabel="weight", title="N = 16 (each channel sums to 1)")
    fig.tight_layout()
    return fig


@figure("04_dispersion", "spectral_ladder", title="Spectral ladder",
        caption="RMSE against 64 wavelengths for one index, three (rgb) and N = 2 to 32 wavelengths "
                "(N-SF11 sphere, 64 x 64, computed with the float64 twin of the shader).", order=30)
def spectral_ladder():
    from ..ladders.fresnel import sphere_shader_twin
    from ..passes.dispersion import dispersion_samples
    plt = _plt()
    glass = Glass(ior="sf11")
    scene = _sphere(glass)

    def image(mode, n=16):
        _, ior, w = dispersion_samples(glass, {"dispersion": mode, "wavelengths": n})
        return sphere_shader_twin(scene.camera, 64, 64, scene.environment, ior, w)
    ref = image("spectral", 64)
    counts = (2, 3, 4, 6, 8, 16, 32)
    err = [metrics.rmse(image("spectral", n), ref) for n in counts]
    fig, ax = plt.subplots(figsize=(5.0, 3.0))
    ax.loglog(counts, err, "o-", label="spectral N")
    for mode, colour in (("none", "tab:red"), ("rgb", "tab:green")):
        ax.axhline(metrics.rmse(image(mode), ref), color=colour, ls="--", label=mode)
    ax.set(xlabel="wavelengths N", ylabel="RMSE vs 64 wavelengths")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
