"""Figures of lesson 08, subsurface scattering: wrap lighting, the dipole profile and the rungs.

Slides "Sub-surface Scattering", "BRDF", "Real-time BSSRDF Approximation", "Approximated Sub
Surface Scattering in GLSL" (PHYSICS.md section 8). The spheres are the ``sss`` ladder's scene
(glfx/ladders/sss.py) with a coarser mesh, to keep each figure near a second.
"""
from __future__ import annotations

import numpy as np

from .. import metrics, optics, sss
from ..renderer import render
from ..ladders.sss import ladder_scene, traced_reference
from ..passes.sss import light_path_map
from ..scene import Light
from ..reference.sss import random_walk_slab
from ..tour import figure
from ..materials import Translucent

LESSON = "08_subsurface_scattering"
SIZE = 96
BACK = Light(direction=(0.0, 0.0, 1.0), color=(4.0, 4.0, 4.0))


def _show(ax, img, title):
    ax.imshow(metrics.tonemap(img))
    ax.set_title(title, fontsize=8)
    ax.set_xticks([])
    ax.set_yticks([])


@figure(LESSON, "wrap_lighting", title="Wrap lighting and the scatter band",
        caption="Green's wrap D = max(0, (N.L + w)/(1 + w)) against N.L for several w (w = 0 is Lambert), "
                "Hill's energy-conserving (N.L + w)/(1 + w)^2 dashed, and the scatter band "
                "smoothstep(0, W, D)(1 - smoothstep(W, 2W, D)) near the terminator for w = 0.5, W = 0.3.",
        order=10)
def wrap_lighting():
    import matplotlib.pyplot as plt
    c = np.linspace(-1.0, 1.0, 401)
    fig, ax = plt.subplots(figsize=(7.4, 3.2))
    for w, col in zip((0.0, 0.25, 0.5, 1.0), ("k", "tab:blue", "tab:orange", "tab:red")):
        ax.plot(c, optics.wrap_diffuse(c, w), color=col, label=f"Green's wrap, w = {w}" + (" (Lambert)" if w == 0 else ""))
        if w > 0:
            ax.plot(c, sss.wrap_diffuse_normalised(c, w), color=col, ls="--", lw=1,
                    label="Hill, energy-conserving (dashed)" if w == 1.0 else "_")
    ax.fill_between(c, 0, sss.scatter_band(optics.wrap_diffuse(c, 0.5), 0.3), color="tab:orange", alpha=0.2,
                    label="scatter band (w = 0.5, W = 0.3)")
    ax.set_xlabel("N . L")
    ax.set_ylabel("diffuse term")
    ax.set_title("Wrap lighting past the terminator (N . L < 0)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


@figure(LESSON, "dipole_profile", title="Jensen's dipole profile",
        caption="R_d(r) of the default wax per channel (1 / world unit^2, log scale) with a float64 random walk "
                "in a semi-infinite slab (green channel, dots), and the share of the total within r, P(r)/P(inf), "
                "from the closed form: red light travels farthest, blue is absorbed soonest.", order=20)
def dipole_profile():
    import matplotlib.pyplot as plt
    m = Translucent()
    co = m.dipole_coefficients()
    r = np.geomspace(1e-3, 4.0, 300)
    rd = sss.dipole_profile(r, co["sigma_tr"], co["z_r"], co["z_v"], co["alpha_prime"])
    share = sss.dipole_cumulative(r, co["sigma_tr"], co["z_r"], co["z_v"], co["alpha_prime"]) / \
        optics.dipole_total_reflectance(co["alpha_prime"], m.ior)
    mc = random_walk_slab(m.sigma_a[1], m.sigma_s[1], m.g, m.ior, n_paths=3000, r_max=2.0, bins=20, seed=2)
    fig, (a, b) = plt.subplots(1, 2, figsize=(7.4, 3.0))
    for k, col in enumerate(("tab:red", "tab:green", "tab:blue")):
        a.loglog(r, rd[:, k], color=col)
        b.semilogx(r, share[:, k], color=col)
    keep = mc["profile"] > 0
    a.loglog(mc["r"][keep], mc["profile"][keep], "o", color="tab:green", ms=3, label="random walk (green)")
    a.set_xlabel("r (world units)")
    a.set_ylabel("R_d(r)")
    a.legend(fontsize=7)
    b.set_xlabel("r (world units)")
    b.set_ylabel("P(r) / P(inf)")
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


TRUTH_SIZE = 48
TRUTH_SAMPLES = 8


@figure(LESSON, "ladder", title="The subsurface ladder against the truth",
        caption="A wax sphere lit from behind and to the side: wrap (energy-normalised), Frostbite, Green's depth map "
                "(with the dipole's tail as its lookup), the dipole summed over a 16 x 16 light map, and the depth "
                "map's transmission through the body's thickness along the normal read from a slab table the float64 "
                "walk tabulates (the rung within 25 % of the truth per channel on this sphere and the back-lit torus), "
                "against sss='traced', the volumetric random walk (8 paths per pixel). Titles give each rung's energy over the "
                "truth's (r/g/b) and its relative RMSE.", order=30)
def ladder():
    import matplotlib.pyplot as plt
    scene = ladder_scene(subdivisions=3)
    ref = traced_reference(scene, TRUTH_SIZE, TRUTH_SIZE, False, samples=TRUTH_SAMPLES)
    rungs = [("wrap", {"sss": "wrap"}), ("frostbite", {"sss": "frostbite"}),
             ("depth map", {"sss": "depth-map", "sss_attenuation": "dipole"}),
             ("dipole 16", {"sss": "dipole", "sss_map_size": 16}),
             ("walk table, normal path", {"sss": "depth-map", "sss_attenuation": "walk", "sss_path": "normal"})]
    fig, axes = plt.subplots(1, 6, figsize=(11.6, 2.5))
    for ax, (name, opts) in zip(axes, rungs):
        img = render(scene, TRUTH_SIZE, TRUTH_SIZE, **opts)
        e = metrics.energy_ratio(img, ref)
        _show(ax, img, f"{name}\nenergy {e[0]:.2f}/{e[1]:.2f}/{e[2]:.2f}, err {metrics.relative_rmse(img, ref):.2f}")
    _show(axes[-1], ref, f"truth: sss='traced'\n{TRUTH_SAMPLES} paths a pixel (noisy)")
    fig.tight_layout()
    return fig


def thin_edge_exposure(img, target=0.8):
    """Whole stops that bring the 99.5th percentile of the lit pixels to about ``target``: the
    unscattered beam is exp(-sigma_t s), thousands of times darker than the diffused glow."""
    lum = np.asarray(img, np.float64).max(-1)
    lit = lum[lum > 0]
    if not lit.size:
        return 0.0
    return float(np.floor(np.log2(target / max(np.percentile(lit, 99.5), 1e-12))))


@figure(LESSON, "thin_edges", title="Light through the thin edges",
        caption="The sphere lit from straight behind. Left: the path s = depth - d_in that Green's depth map "
                "gives each pixel (world units). Middle: sss='depth-map' with exp(-sigma_t s), the unscattered "
                "beam: only the thin rim lets it through (exposure chosen per panel, in its title). Right: "
                "sss='dipole': diffused light glows through a wider band.",
        order=40)
def thin_edges():
    import matplotlib.pyplot as plt
    scene = ladder_scene(lights=(BACK,), subdivisions=3)
    path = light_path_map(scene, 0, SIZE, SIZE)
    fig, axes = plt.subplots(1, 3, figsize=(7.0, 2.5))
    im = axes[0].imshow(np.where(path["mask"], path["path"], np.nan), cmap="magma")
    fig.colorbar(im, ax=axes[0], shrink=0.8, label="s (world units)")
    axes[0].set_title("depth-map path s", fontsize=8)
    axes[0].set_xticks([])
    axes[0].set_yticks([])
    for ax, (opts, title) in zip(axes[1:], (({"sss": "depth-map"}, "depth map, exp(-sigma_t s)"),
                                            ({"sss": "dipole", "sss_map_size": 16}, "dipole"))):
        img = render(scene, SIZE, SIZE, **opts)
        ev = thin_edge_exposure(img)
        ax.imshow(metrics.tonemap(img, exposure=ev))
        ax.set_title(f"{title}\n(exposure {ev:+.0f} stops)", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    return fig
