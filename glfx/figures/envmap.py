"""Tour figures of lesson 01 (environment maps): the three map kinds of the slides, what each
costs at its weak spot (the lat-long seam and poles, the sphere map's rim), and the dynamic
cube map. Maps are baked on the GPU from the procedural studio, which is exact per direction.
"""
from __future__ import annotations

import numpy as np

from .. import envmap, meshes, metrics, shaderlib
from ..passes import envmap_bake
from ..materials import Diffuse, Glass, Mirror
from ..renderer import render
from ..scene import Camera, Environment, Object, Scene
from ..tour import figure
from .common import HERO, hero

LESSON = "01_environment_maps"
STUDIO = Environment.procedural("studio")

#: The lat-long lookup without the seam and pole fix (plain texture(): implicit derivatives).
NAIVE_LATLONG = """// The naive lat-long lookup: texture() with the implicit derivatives of (u, v).
#include "envmap/latlong.glsl"
vec3 latlong_sample(sampler2D tex, vec3 d) { return texture(tex, latlong_uv(d)).rgb; }
vec3 latlong_sample_lod(sampler2D tex, vec3 d, float lod) { return textureLod(tex, latlong_uv(d), lod).rgb; }
"""


def _plt():
    import matplotlib.pyplot as plt   # the tour selects Agg; a notebook keeps its inline backend
    return plt


def _panels(images, titles, exposure=0.0, width=2.2):
    """Linear images side by side with titles (a matplotlib Figure)."""
    plt = _plt()
    fig, axes = plt.subplots(1, len(images), figsize=(width * len(images), width + 0.35))
    for ax, im, t in zip(np.atleast_1d(axes), images, titles):
        ax.imshow(metrics.tonemap(im, exposure) if im.ndim == 3 else im, interpolation="nearest")
        ax.set_title(t, fontsize=8)
        ax.axis("off")
    fig.tight_layout()
    return fig


def cube_cross(faces, gap=1.0):
    """Unfold (6, N, N, 3) GL-order faces into a horizontal cross, (3N, 4N, 3).

    Faces are laid out as stored (OpenGL's table): each one as seen from outside the cube, so
    the strip -X, +Z, +X, -Z runs left to right with +Y above and -Y below +Z, and every edge
    of the cross meets the edge it shares on the cube. ``gap`` fills the empty corners.
    """
    f = np.asarray(faces, np.float32)
    n = f.shape[1]
    out = np.full((3 * n, 4 * n, 3), gap, np.float32)
    for face, (row, col) in zip((1, 4, 0, 5, 2, 3), ((1, 0), (1, 1), (1, 2), (1, 3), (0, 1), (2, 1))):
        out[row * n:(row + 1) * n, col * n:(col + 1) * n] = f[face]
    return out


def mirror_scene(material=None):
    """A unit sphere (a mirror by default) in the studio, seen by the default camera."""
    return Scene(environment=STUDIO, objects=[Object(meshes.sphere(1.0, subdivisions=5), material or Mirror())])


def dynamic_cube_scene():
    """A glass sphere with a magenta box hidden behind it (seen only through the glass) and a
    yellow box in front, to the left, in the studio."""
    def box(at, colour, size):
        t = np.eye(4)
        t[:3, 3] = at
        return Object(meshes.box(size), Diffuse(colour), transform=t)
    return Scene(camera=Camera(eye=(0.0, 0.3, 4.0), target=(0.0, 0.0, 0.0), fov_y=50.0), environment=STUDIO,
                 objects=[Object(meshes.sphere(1.0, subdivisions=5), Glass(ior=1.5), name="glass sphere"),
                          box((-0.7, 0.0, -2.5), (0.9, 0.05, 0.9), 1.0), box((-1.3, -0.7, 1.1), (0.95, 0.8, 0.05), 0.5)])


def seam_views(size=64):
    """(fixed, naive) renders of a smooth lat-long map looking across the u seam (+Z)."""
    smooth = envmap_bake.make_latlong(STUDIO, 64)
    scene = Scene(camera=Camera(eye=(0, 0, 0), target=(0.02, -0.05, 1.0), fov_y=60.0),
                  environment=Environment.latlong(smooth))
    fixed = render(scene, size, size)
    with shaderlib.overridden({"envmap/latlong_sample.glsl": NAIVE_LATLONG}):
        naive = render(scene, size, size)
    return fixed, naive


# ----------------------------------------------------------------------------- the three maps

@figure(LESSON, "latlong_map", title="The studio as a lat-long map (Blinn & Newell)",
        caption="u = 0.5 + atan(x, -z)/2pi across, v = atan(|xz|, y)/pi down: row 0 is straight up, the centre "
                "column looks down -Z, the left and right edges meet at the seam (+Z, the yellow panel). Each "
                "pole is one point stretched over a whole row. 256 x 512 texels, baked on the GPU.", order=10)
def latlong_map():
    plt = _plt()
    img = envmap_bake.make_latlong(STUDIO, 256)
    fig, ax = plt.subplots(figsize=(7.4, 4.3))
    ax.imshow(metrics.tonemap(img), extent=(0.0, 1.0, 1.0, 0.0), aspect="auto", interpolation="antialiased")
    ax.set_xticks([0.0, 0.25, 0.5, 0.75, 1.0], ["0: +Z\n(seam)", "0.25: -X", "0.5: -Z", "0.75: +X", "1: +Z\n(seam)"])
    ax.set_yticks([0.0, 0.5, 1.0], ["0: +Y (pole)", "0.5: horizon", "1: -Y (pole)"])
    ax.set_xlabel("u = 0.5 + atan(x, -z) / 2 pi")
    ax.set_ylabel("v = atan(|xz|, y) / pi")
    ax.set_title("The studio as a lat-long map (256 x 512 texels)", fontsize=10)
    fig.tight_layout()
    return fig


@figure(LESSON, "sphere_map", title="The studio as a sphere map (Miller & Hoffman)",
        caption="A photograph of a mirrored ball (GL_SPHERE_MAP) for the default view: the centre reflects the "
                "viewer's own direction (+Z), the whole rim is the one direction straight behind the ball (-Z).",
        order=20)
def sphere_map():
    n = HERO
    fig, ax = hero(envmap_bake.make_sphere_map(STUDIO, n), "The studio as a sphere map (512 x 512)",
                   "a mirrored ball photographed from +Z: the centre reflects +Z, the rim -Z")
    ax.annotate("centre: +Z\n(toward the viewer)", (n / 2, n / 2), xytext=(n / 2, n * 0.62), ha="center",
                fontsize=8, color="w", arrowprops=dict(arrowstyle="->", color="w", lw=0.8),
                bbox=dict(boxstyle="round,pad=0.2", fc="0.15", ec="none", alpha=0.7))
    ax.annotate("the whole rim: -Z", (n * 0.853, n * 0.853), xytext=(n * 0.97, n * 0.985), ha="right", va="bottom",
                fontsize=8, color="w", arrowprops=dict(arrowstyle="->", color="w", lw=0.8),
                bbox=dict(boxstyle="round,pad=0.2", fc="0.15", ec="none", alpha=0.7))
    return fig


#: Face names in OpenGL's order (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i).
CUBE_FACES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")
#: (row, column) of each GL face in :func:`cube_cross`.
CROSS_CELLS = {1: (1, 0), 4: (1, 1), 0: (1, 2), 5: (1, 3), 2: (0, 1), 3: (2, 1)}


@figure(LESSON, "cube_cross", title="The studio as a cube map (Greene), unfolded",
        caption="Six 90-degree faces in OpenGL's table, stored as seen from outside the cube: -X, +Z, +X, -Z "
                "across, +Y above and -Y below +Z. The faces meet without seams (seamless filtering). "
                "6 faces of 128 x 128 texels.", order=30)
def cube_cross_figure():
    plt = _plt()
    n = 128
    cross = cube_cross(envmap_bake.latlong_to_cube(STUDIO, n))
    fig, ax = plt.subplots(figsize=(6.4, 5.2))
    ax.imshow(metrics.tonemap(cross), interpolation="antialiased")
    for face, (row, col) in CROSS_CELLS.items():
        ax.add_patch(plt.Rectangle((col * n - 0.5, row * n - 0.5), n, n, fill=False, ec="0.35", lw=0.8))
        ax.text(col * n + 6, row * n + 6, CUBE_FACES[face], ha="left", va="top", fontsize=13,
                weight="bold", color="w", bbox=dict(boxstyle="round,pad=0.25", fc="0.1", ec="none", alpha=0.6))
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title("The studio as a cube map, unfolded (6 faces of 128 x 128, OpenGL's table)", fontsize=10)
    ax.set_xlabel("-X, +Z, +X, -Z across; +Y above and -Y below +Z; every edge meets the edge it shares",
                  fontsize=8)
    fig.tight_layout()
    return fig


@figure(LESSON, "mirror_each_kind", title="A mirror sphere reflecting each map kind",
        caption="Low-resolution maps (lat-long 32 x 64, cube 16 x 16 x 6, sphere 48 x 48) to show their texels; "
                "the sphere map falls apart at the mirror's rim, which reflects the map's singular direction.",
        order=40)
def mirror_each_kind():
    scene = mirror_scene()
    size = 112
    images = [render(scene, size, size, envmap="latlong", envmap_size=32),
              render(scene, size, size, envmap="cube", cube_size=16),
              render(scene, size, size, envmap="sphere", envmap_size=48),
              render(scene, size, size, envmap="procedural")]
    return _panels(images, ["lat-long 32", "cube 16", "sphere 48", "exact (procedural)"], width=1.7)


@figure(LESSON, "sphere_rim_error", title="Sphere map error at the rim",
        caption="A mirror sphere with a 128 x 128 sphere map against the exact environment: the error (log scale) "
                "grows toward the mirror's rim, where the map squeezes all directions near -Z into its last "
                "texels, and peaks at the singular point.", order=50)
def sphere_rim_error():
    plt = _plt()
    scene = mirror_scene()
    size = 128
    approx = render(scene, size, size, envmap="sphere", envmap_size=128)
    exact = render(scene, size, size, envmap="procedural")
    err = np.abs(approx - exact).max(-1)
    fig, axes = plt.subplots(1, 3, figsize=(6.6, 2.5))
    for ax, im, t in zip(axes[:2], (approx, exact), ("sphere map 128", "exact")):
        ax.imshow(metrics.tonemap(im))
        ax.set_title(t, fontsize=8)
        ax.axis("off")
    shown = axes[2].imshow(np.log10(np.maximum(err, 1e-4)), cmap="magma", vmin=-4, vmax=1)
    axes[2].set_title("log10 |error|", fontsize=8)
    axes[2].axis("off")
    fig.colorbar(shown, ax=axes[2], fraction=0.046, label="log10 max |error| per channel")
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- texels, seam, poles

@figure(LESSON, "texel_solid_angle", title="Texel solid angle and stretch per map kind",
        caption="Left: solid angle of a texel relative to an even split of the sphere (lat-long 64 x 128, cube "
                "6 x 32^2, sphere 96^2, about the same texel count). Right: texel anisotropy (longest over "
                "shortest edge), along the profile where each kind stretches most (cube: face centre to edge midpoint, "
                "1.41 there). The sphere map is equal-area, but its texels stretch without bound at the rim.",
        order=60)
def texel_solid_angle():
    plt = _plt()
    fig, (a, b) = plt.subplots(1, 2, figsize=(9.6, 3.6))
    for kind, size, colour in (("latlong", 64, "tab:blue"), ("cube", 32, "tab:green"), ("sphere", 96, "tab:red")):
        x, rel, aniso = texel_profile(kind, size)
        a.plot(x, rel, color=colour, label=kind)
        b.plot(x, aniso, color=colour, label=kind)
    a.set(xlabel="degrees from the best-sampled direction", ylabel="texel solid angle / (4 pi / texels)",
          yscale="log", title="solid angle of a texel")
    b.set(xlabel="degrees from the best-sampled direction", ylabel="longest / shortest edge", yscale="log",
          ylim=(0.9, 1e3), title="anisotropy (cube: sqrt 2 at an edge midpoint)")
    b.axhline(np.sqrt(2.0), color="tab:green", ls=":", lw=0.8)
    a.legend(fontsize=7)
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def texel_profile(kind, size):
    """Texel solid angle (relative to 4 pi / number of texels) and anisotropy along a profile:
    lat-long from the equator to a pole, cube from a face centre to an edge midpoint (where the
    anisotropy peaks at sqrt 2; the diagonal to a corner has square texels), sphere map from the
    centre to the rim (the angle of the reflected direction from +Z). Returns (degrees, rel, aniso)."""
    sa = envmap.texel_solid_angles(kind, size)
    longest, shortest = envmap.texel_extent(kind, size)
    aniso = longest / np.maximum(shortest, 1e-12)
    if kind == "latlong":
        rows = np.arange(size // 2, size)
        x = np.degrees(np.pi * (rows + 0.5) / size) - 90.0
        return x, sa[rows, 0] / (4 * np.pi / sa.size), aniso[rows, 0]
    if kind == "cube":
        k = np.arange(size // 2, size)
        c = size // 2       # along the face's middle row, to an edge midpoint: on the diagonal the
        d = envmap.cube_texel_dirs(size)[4, c, k]    # texels are square by symmetry (anisotropy 1)
        return np.degrees(np.arccos(d[:, 2])), sa[4, c, k] / (4 * np.pi / sa.size), aniso[4, c, k]
    k = np.arange(size // 2, size)
    d = envmap.sphere_texel_dirs(size)[size // 2, k]
    inside = np.count_nonzero(sa)
    return np.degrees(np.arccos(np.clip(d[:, 2], -1, 1))), sa[size // 2, k] / (4 * np.pi / inside), aniso[size // 2, k]


@figure(LESSON, "seam_fix", title="The lat-long seam: naive mip selection and the fix",
        caption="Looking across u = 0/1 (+Z): the implicit derivative of u jumps by 1 there, so the naive lookup "
                "picks the coarsest mip level in the pixel quads that straddle it (a line of the map's average). "
                "textureGrad with the smaller derivative of u and fract(u + 0.5) removes it.", order=70)
def seam_fix():
    fixed, naive = seam_views(64)
    diff = np.abs(naive - fixed).max(-1)
    fig = _panels([naive, fixed, diff], ["naive texture()", "fixed", "|naive - fixed|"])
    im = fig.axes[2].images[0]
    im.set_cmap("magma")
    im.set_clim(0.0, float(diff.max()) or 1.0)
    fig.colorbar(im, ax=fig.axes[2], fraction=0.046, label="max over RGB, linear radiance")
    return fig


@figure(LESSON, "dynamic_cube", title="A dynamic cube map (generated in real time)",
        caption="A magenta box hides behind the glass sphere. Left: the glass reads the distant studio only, so the "
                "box is missing from it. Right: a cube map rendered each frame from the sphere's centre (the "
                "background and the other objects, 6 faces of 128^2): the box appears through the glass, refracted "
                "and flipped.", order=80)
def dynamic_cube():
    scene = dynamic_cube_scene()
    size = 256
    off = render(scene, size, size, dynamic_cube="off")
    on = render(scene, size, size, dynamic_cube="on", cube_size=128)
    return _panels([off, on], ["static map (dynamic_cube='off')", "dynamic cube map ('on')"], width=2.9)
