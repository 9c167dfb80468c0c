"""Tour figures of lesson 04 (dispersion): refraction with and without dispersion, the spectral
weights, the spectral ladder. Shared helpers: :mod:`glfx.figures.refraction`.
"""
from __future__ import annotations

import numpy as np

from .. import metrics, optics
from ..materials import Glass
from ..renderer import render
from ..tour import figure
from .refraction import pyplot, side_by_side, sphere


# ----------------------------------------------------------------------------- 04 dispersion

@figure("04_dispersion", "refraction_vs_dispersion", title="Refraction only, then with dispersion",
        caption="Dense flint N-SF11 (V_d 25.7): one index (left), the slide's three lookups (middle), "
                "16 wavelengths with CIE weights (right). Bottom row: the rim, 4x: three ghost images with "
                "gaps for rgb, a continuous fringe for 16 wavelengths.", order=10)
def refraction_vs_dispersion():
    scene = sphere(Glass(ior="sf11"))
    opts = {"envmap": "procedural"}
    imgs = [render(scene, 128, 128, dispersion=d, wavelengths=16, **opts) for d in ("none", "rgb", "spectral")]
    zoom = [np.repeat(np.repeat(im[40:72, 8:40], 4, 0), 4, 1) for im in imgs]   # the left rim, 4x
    top, bottom = side_by_side(*imgs), side_by_side(*zoom)
    return np.concatenate([top, np.ones((4, top.shape[1], 3), np.float32), bottom], axis=0)


@figure("04_dispersion", "spectral_weights", title="Spectral weights",
        caption="Per-wavelength RGB weights from the CIE matching functions (Wyman et al. 2013), clamped at 0 "
                "and normalised so each channel sums to 1: a white environment stays white.", order=20)
def spectral_weights():
    plt = pyplot()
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
    plt = pyplot()
    glass = Glass(ior="sf11")
    scene = sphere(glass)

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
