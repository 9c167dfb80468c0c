"""Tour figures of lesson 03 (Fresnel): reflectance against angle, Schlick's error, exact and Schlick
on a sphere. Plots from the float64 twins (:mod:`glfx.fresnel`); images are renders of a unit
glass sphere in the procedural studio environment. Shared helpers: :mod:`glfx.figures.refraction`.
"""
from __future__ import annotations

import numpy as np

from .. import optics
from ..materials import Glass
from ..renderer import render
from ..tour import figure
from .refraction import N_GLASS, pyplot, side_by_side, sphere


# ----------------------------------------------------------------------------- 03 Fresnel

@figure("03_fresnel", "reflectance", title="Reflectance against angle",
        caption="Exact unpolarised Fresnel (with R_s and R_p) and Schlick, air to glass and glass to air. "
                "R_p vanishes at Brewster's angle; from inside, R = 1 beyond the critical angle.", order=10)
def reflectance():
    plt = pyplot()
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
    plt = pyplot()
    deg = np.linspace(0.0, 90.0, 901)
    ci = np.cos(np.radians(deg))
    r0 = float(optics.fresnel_r0(1.0, N_GLASS))
    fig, ax = plt.subplots(figsize=(7.0, 3.0))
    ax.plot(deg, optics.fresnel_schlick(ci, 1.0, N_GLASS) - optics.fresnel_exact(ci, 1.0, N_GLASS),
            label="air to glass")
    ax.plot(deg, optics.fresnel_schlick(ci, N_GLASS, 1.0) - optics.fresnel_exact(ci, N_GLASS, 1.0),
            label="glass to air, cos theta_t")
    ax.plot(deg, r0 + (1 - r0) * (1 - ci) ** 5 - optics.fresnel_exact(ci, N_GLASS, 1.0), ls=":",
            label="glass to air, cos theta_i (wrong)")
    ax.set(xlabel="angle of incidence (deg)", ylabel="Schlick - exact", ylim=(-1.0, 0.1),
           title=f"Schlick minus exact Fresnel, n = {N_GLASS:g}")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    return fig


@figure("03_fresnel", "sphere_exact_schlick", title="Exact, Schlick and their difference",
        caption="The same sphere (n = 1.5, single interface) with fresnel='exact' and 'schlick', and where they "
                "differ. Schlick's R is exact at normal incidence, too low between 40 and 70 degrees of incidence "
                "(0.070 against 0.089 at 60) and too high nearer grazing (0.41 against 0.39 at 80): the difference "
                "fills a broad ring from about two thirds of the radius outward, brightest at the very rim and where "
                "the bright green panel is seen through the glass (each lookup is weighted by R or 1 - R), and is "
                "zero at the centre.", order=30)
def sphere_exact_schlick():
    from .. import metrics
    plt = pyplot()
    scene = sphere(Glass(ior=N_GLASS))
    exact = render(scene, 160, 160, envmap="procedural", samples=2)
    schlick = render(scene, 160, 160, envmap="procedural", fresnel="schlick", samples=2)
    fig, axes = plt.subplots(1, 3, figsize=(10.0, 3.4))
    for ax, img, t in ((axes[0], exact, "fresnel='exact'"), (axes[1], schlick, "fresnel='schlick'")):
        ax.imshow(metrics.tonemap(img))
        ax.set_title(t, fontsize=9)
        ax.axis("off")
    diff = np.abs(exact - schlick).max(-1)
    shown = axes[2].imshow(diff, cmap="magma", vmin=0.0, vmax=float(np.percentile(diff, 99.5)) or 1.0)
    axes[2].set_title("|exact - schlick|", fontsize=9)
    axes[2].axis("off")
    fig.colorbar(shown, ax=axes[2], fraction=0.046, label="max over RGB, linear radiance")
    fig.tight_layout()
    return fig
