"""Tour figures of lesson 06 (multiple refractions): image-space second interfaces and the tracer.

Renders use the procedural studio environment (evaluated exactly), at most 128 x 128 pixels per
panel; the exit-direction maps come from :func:`glfx.passes.multiple_refraction.refraction_exits` and the
float64 oracles of :mod:`glfx.reference`.
"""
from __future__ import annotations

import numpy as np

from .. import meshes, metrics, reference
from ..materials import Glass
from ..passes.multiple_refraction import coverage, refraction_exits
from ..renderer import render
from ..scene import Camera, Environment, Object, Scene
from ..scenes import glass_sphere
from ..tour import figure

LESSON = "06_multiple_refractions"
SIZE = 112
N_GLASS = 1.5
MODE_TITLES = {"single": "single interface", "wyman": "Wyman 2005", "two-interface": "Oliveira & Brauwers",
               "davis-wyman": "Davis & Wyman", "traced": "traced"}


def _plt():
    import matplotlib.pyplot as plt     # the tour selects the Agg backend; notebooks keep theirs
    return plt


def _rotation(axis, degrees):
    import trimesh
    return trimesh.transformations.rotation_matrix(np.radians(degrees), axis)


def cube_scene(glass=None):
    """A glass cube turned 35 degrees about (1, 1, 0): total internal reflection everywhere."""
    return Scene(camera=Camera(eye=(0.0, 0.3, 4.0), fov_y=35.0), environment=Environment.procedural("studio"),
                 objects=[Object(meshes.box((1.3, 1.3, 1.3)), glass or Glass(N_GLASS),
                                 transform=_rotation([1, 1, 0], 35.0))])


def sphere_scene(glass=None, env="studio"):
    return glass_sphere(glass or Glass(N_GLASS), environment=env)


def prism_scene():
    """The 45 degree prism of glfx.meshes seen from the left: every entering ray reflects totally."""
    return Scene(camera=Camera(eye=(-1.2, 0.4, 3.0), fov_y=35.0), environment=Environment.procedural("studio"),
                 objects=[Object(meshes.prism(45.0, 1.0, 1.0), Glass(N_GLASS))])


def _panels(images, titles, width=2.0):
    plt = _plt()
    fig, axes = plt.subplots(1, len(images), figsize=(width * len(images), width + 0.4))
    for ax, img, title in zip(np.atleast_1d(axes), images, titles):
        ax.imshow(metrics.tonemap(img))
        ax.set_title(title, fontsize=8)
        ax.axis("off")
    fig.tight_layout()
    return fig


@figure(LESSON, "modes_cube", title="One cube, five ways through it",
        caption="A glass cube (n = 1.5) turned toward the camera. The single interface reads the environment "
                "right after the front face; Wyman estimates the exit point, Oliveira & Brauwers march to it "
                "in the back faces' depth; Davis & Wyman also follow total internal reflection; the traced "
                "reference splits every ray by Fresnel to 8 interfaces. SSIM against traced in the titles. The "
                "layers' normals are never blended across the cube's edges (a blend is the normal of neither face: "
                "rays totally reflected by both would refract out through it, bright dots along every edge).",
        order=10)
def modes_cube():
    scene = cube_scene()
    imgs = {m: render(scene, SIZE, SIZE, refraction=m, envmap="procedural") for m in MODE_TITLES}
    titles = [f"{MODE_TITLES[m]}\nSSIM {metrics.ssim(imgs[m], imgs['traced']):.3f}" for m in MODE_TITLES]
    return _panels(list(imgs.values()), titles)


@figure(LESSON, "exit_error", title="Where the light leaves a sphere: error of each mode",
        caption="Angle (degrees) between each mode's exit direction and the analytic one through a glass "
                "sphere (PHYSICS.md section 11). Wyman's estimated distance is short away from the centre, so "
                "his exit point and normal are wrong; marching finds the exit to a twentieth of a degree.",
        order=20)
def exit_error():
    plt = _plt()
    scene = sphere_scene(env="sky")
    c = scene.camera
    dirs = reference.camera_rays(c.eye, c.target, c.up, c.fov_y, 96, 96)
    ref = reference.sphere_exit_direction(np.asarray(c.eye), dirs, n=N_GLASS)
    fig, axes = plt.subplots(1, 4, figsize=(11.0, 2.9))
    for ax, mode in zip(axes, ("single", "wyman", "two-interface", "traced")):
        e = refraction_exits(scene, 96, 96, refraction=mode)
        err = np.degrees(np.arccos(np.clip((e["direction"] * ref).sum(-1), -1, 1)))
        im = ax.imshow(np.where(e["glass"], err, np.nan), cmap="magma", vmin=0, vmax=10 if mode != "traced" else 0.5)
        ax.set_title(f"{MODE_TITLES[mode]}\nmedian {np.median(err[e['glass']]):.2f} deg", fontsize=8)
        ax.axis("off")
        fig.colorbar(im, ax=ax, fraction=0.046, label="exit error (deg)")
    fig.tight_layout()
    return fig


@figure(LESSON, "wyman_distance", title="Wyman's distance estimate is short at grazing incidence",
        caption="d~ = (theta_t/theta_i) d_V + (1 - theta_t/theta_i) d_N against the true chord 2R cos theta_t "
                "of a sphere: the curve is the float64 formula, the dots are the path lengths the renderer "
                "used, one per pixel (0.3, 3.2, 7.4, 13.5, 21.1 % at 10..75 degrees).", order=30)
def wyman_distance():
    plt = _plt()
    scene = sphere_scene(env="sky")
    c = scene.camera
    e = refraction_exits(scene, 96, 96, refraction="wyman")
    dirs = reference.camera_rays(c.eye, c.target, c.up, c.fov_y, 96, 96)
    eye = np.asarray(c.eye)
    b = dirs @ eye
    t = -b - np.sqrt(np.maximum(b * b - (eye @ eye - 1.0), 0.0))
    cos_i = np.clip(-np.einsum("ijk,ijk->ij", dirs, eye + t[..., None] * dirs), 0, 1)
    theta = np.degrees(np.arccos(cos_i))[e["glass"]]
    true = 2 * np.cos(np.arcsin(np.sin(np.radians(theta)) / N_GLASS))
    fig, ax = plt.subplots(figsize=(5.8, 3.5))
    ax.plot(theta, 100 * (true - e["path_length"][e["glass"]]) / true, "o", ms=4, mew=0, alpha=0.35,
            color="tab:blue", label="rendered, one dot per pixel")
    grid = np.linspace(0, 85, 200)
    ax.plot(grid, 100 * reference.wyman_distance_error(grid, N_GLASS), "k", lw=0.8, label="formula (float64)")
    marks = np.array([10, 30, 45, 60, 75])
    ax.plot(marks, 100 * reference.wyman_distance_error(marks, N_GLASS), "o", color="tab:red", label="PHYSICS.md")
    ax.set(xlabel="angle of incidence (deg)", ylabel="underestimate (%)", xlim=(0, 85), ylim=(-2, 40),
           title=f"Wyman's d~ against the true chord (glass sphere, n = {N_GLASS:g})")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


@figure(LESSON, "tir_prism", title="Total internal reflection in a prism",
        caption="Every ray entering the front face meets the hypotenuse at more than the critical angle "
                "(41.8 degrees). Oliveira & Brauwers (and Davis & Wyman with k = 0) send it out there anyway; "
                "k = 1 reflects once and finds the real exit, k = 2 also the second reflection (the green panel). "
                "2 samples per pixel. The one-pixel lines left along the prism's outline and at its corners (red, "
                "green) belong to the method: there a pixel's back layer holds a face seen edge-on, about 0.04 "
                "units behind the front face (0.45 inside), so the march leaves through it at once; one surface per "
                "pixel cannot resolve the edge.", order=40)
def tir_prism():
    scene = prism_scene()
    runs = [("two-interface", {}), ("davis-wyman", {"tir_bounces": 1}), ("davis-wyman", {"tir_bounces": 2}),
            ("traced", {})]
    imgs = [render(scene, SIZE, SIZE, refraction=m, envmap="procedural", samples=2, **o) for m, o in runs]
    titles = ["Oliveira & Brauwers", "Davis & Wyman, k = 1", "Davis & Wyman, k = 2", "traced"]
    return _panels(imgs, [f"{t}\nSSIM {metrics.ssim(i, imgs[-1]):.3f}" for t, i in zip(titles, imgs)])


@figure(LESSON, "fallback_coverage", title="Exits off screen: the fallback and its flag",
        caption="A glass plate turned 60 degrees that overfills the frame: near the left edge the refracted ray "
                "leaves the plate outside the image, where no back face was rendered. Those pixels fall back "
                "to the single interface (never black or NaN) and are flagged with alpha 0 (magenta, right).",
        order=50)
def fallback_coverage():
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.5), fov_y=30.0), environment=Environment.procedural("studio"),
                  objects=[Object(meshes.box((4.0, 4.0, 1.0)), Glass(N_GLASS), transform=_rotation([0, 1, 0], 60))])
    n = 256
    img = render(scene, n, n, refraction="two-interface", envmap="procedural")
    flag = (coverage() < 0.5)[..., None]
    overlay = np.where(flag, 0.35 * np.clip(img, 0, 1) + 0.65 * np.array([1.0, 0.0, 1.0]), img)
    return _panels([img, overlay], ["Oliveira & Brauwers", f"fallback flag ({int(flag.sum())} of {n}^2 pixels)"],
                   width=2.8)


@figure(LESSON, "absorption_paths", title="Absorption along the refracted path",
        caption="Coloured glass: the single interface absorbs along the view ray (too short at the rim by "
                "cos theta_i / cos theta_t), Oliveira & Brauwers along the marched refracted chord, and the "
                "tracer along every segment of every bounce.", order=60)
def absorption_paths():
    scene = sphere_scene(Glass(N_GLASS, absorption_color=(0.95, 0.55, 0.25), absorption_depth=1.0))
    runs = ("single", "two-interface", "traced")
    return _panels([render(scene, SIZE, SIZE, refraction=m, envmap="procedural") for m in runs],
                   [MODE_TITLES[m] for m in runs])
