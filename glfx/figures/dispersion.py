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

#: A dense flint of Abbe number 18 (n_d 1.75): about 1.5x the spread of N-SF11 (V_d 25.7).
FLINT = {"ior": 1.75, "abbe": 18.0}
MODES = (("none", "one index (no dispersion)"), ("rgb", "rgb: three lookups (the slide)"),
         ("spectral", "spectral: 16 wavelengths, CIE weights"))
ZOOM_TARGET, ZOOM_FOV = (-0.72, 0.0, 0.0), 6.0


def bars_environment(height=512, width=2048, every_deg=12.0, bar_deg=0.3):
    """A grey lat-long world of thin white vertical bars: no colour anywhere, so every colour in
    an image of it is dispersion, and bars thinner than the rgb spread separate its ghosts."""
    from ..scene import Environment
    lon = (np.arange(width) + 0.5) / width * 360.0
    env = np.full((height, width, 3), 0.03, np.float32)
    env[:, np.mod(lon, every_deg) < bar_deg] = 1.0
    return Environment.latlong(env, name="white bars")


def dispersion_views(size=256, samples=2):
    """``{mode: (whole, zoom)}``: a dispersive glass sphere (:data:`FLINT`) before the white bars,
    and its left rim re-rendered through a narrow camera (a smooth zoom, not enlarged pixels),
    for each dispersion mode; (size, size, 3) linear images."""
    from ..scene import Camera, Object, Scene
    from ..meshes import sphere as sphere_mesh
    env, obj = bars_environment(), Object(sphere_mesh(1.0, 5), Glass(**FLINT), name="flint sphere")
    whole = Scene(camera=Camera(eye=(0, 0, 4), target=(0, 0, 0), fov_y=34.0), environment=env, objects=[obj])
    zoom = Scene(camera=Camera(eye=(0, 0, 4), target=ZOOM_TARGET, fov_y=ZOOM_FOV), environment=env, objects=[obj])
    opts = {"wavelengths": 16, "samples": samples}
    return {m: (render(whole, size, size, dispersion=m, **opts), render(zoom, size, size, dispersion=m, **opts))
            for m, _ in MODES}, whole.camera, zoom.camera


def _zoom_outline(cam, zcam, size):
    """Pixel outline (x, y) in ``cam``'s image of what ``zcam`` sees."""
    r, u, f = cam.basis()
    zr, zu, zf = zcam.basis()
    t, zt = np.tan(np.radians(cam.fov_y) / 2), np.tan(np.radians(zcam.fov_y) / 2)
    pts = []
    for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1)):
        d = zf + a * zt * zr + b * zt * zu
        x, y = (d @ r) / (d @ f) / t, (d @ u) / (d @ f) / t
        pts.append(((x + 1) * size / 2 - 0.5, (1 - y) * size / 2 - 0.5))
    return np.array(pts)


@figure("04_dispersion", "refraction_vs_dispersion", title="Refraction only, then with dispersion",
        caption="A dense flint sphere (n_d 1.75, Abbe number 18) before thin white bars on grey, single-interface "
                "refraction, 2 samples per pixel. Left: one index, no colour at all. Middle: the slide's three "
                "lookups: each bar splits into three ghost images, red, green and blue, with gaps between them. "
                "Right: 16 wavelengths: one continuous spectrum. Bottom row: the boxed part of the rim, "
                "re-rendered through a 6 degree camera.", order=10)
def refraction_vs_dispersion():
    from .. import metrics
    plt = pyplot()
    views, cam, zcam = dispersion_views()
    fig, axes = plt.subplots(2, 3, figsize=(10.5, 7.4))
    box = _zoom_outline(cam, zcam, 256)
    for col, (mode, label) in enumerate(MODES):
        whole, zoom = views[mode]
        for row, img in enumerate((whole, zoom)):
            ax = axes[row, col]
            ax.imshow(metrics.tonemap(img), interpolation="antialiased")
            ax.set_xticks([])
            ax.set_yticks([])
        axes[0, col].plot(box[:, 0], box[:, 1], color="#ffcc00", lw=1.2)
        axes[0, col].set_title(label, fontsize=10)
        axes[1, col].set_title(f"{label.split(':')[0].split(' (')[0]}: the rim, zoomed", fontsize=10)
    axes[0, 0].set_ylabel("whole sphere (34 degree view)")
    axes[1, 0].set_ylabel("rim, 6 degree view (boxed above)")
    fig.tight_layout()
    return fig


def fringe_profile(zoom_img, rows=slice(96, 160)):
    """Per-channel mean over ``rows`` of a zoomed rim image: (W, 3), the fringe's cross-section."""
    return np.asarray(zoom_img, np.float64)[rows].mean(axis=0)


@figure("04_dispersion", "spectral_weights", title="Spectral weights",
        caption="Per-wavelength RGB weights from the CIE matching functions (Wyman et al. 2013), clamped at 0 "
                "and normalised so each channel sums to 1: a white environment stays white.", order=20)
def spectral_weights():
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.8, 3.5))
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
    fig, ax = plt.subplots(figsize=(5.8, 3.5))
    ax.loglog(counts, err, "o-", label="spectral N")
    for mode, colour in (("none", "tab:red"), ("rgb", "tab:green")):
        ax.axhline(metrics.rmse(image(mode), ref), color=colour, ls="--", label=mode)
    ax.set(xlabel="wavelengths N", ylabel="RMSE vs 64 wavelengths")
    from matplotlib.ticker import FixedLocator, NullLocator, ScalarFormatter
    ax.xaxis.set_major_locator(FixedLocator(counts))          # plain counts, no overlapping 3x10^0 ticks
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_locator(NullLocator())
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
