"""Subsurface-scattering ladders: wrap, Frostbite, Green's depth map and the dipole, against ``sss="traced"``.

Slides "Sub-surface Scattering", "Real-time BSSRDF Approximation" (PHYSICS.md section 8). The scene
is a wax-like ``Translucent`` sphere of radius 1 in a black environment, lit from behind and to the
side, so that both the lit crescent and the light coming through the object show.

Reference: ``sss="traced"``, the volumetric random walk (glfx/shaders/sss/traced.glsl; checked against
Chandrasekhar's half space, the float64 slab walk and the dipole in its regime, tests/test_sss_traced.py),
with :data:`REFERENCE_SAMPLES` paths per pixel (:data:`QUICK_SAMPLES` with ``quick``). The ladder ``sss-torus``
is a tilted torus lit from behind (g = 0.5), where light crosses thin parts and air gaps. The former reference,
Jensen et al. 2001's dipole BSSRDF integrated over the EXACT sphere by float64
quadrature (:func:`glfx.reference.sss.dipole_sphere_image`: multiple scattering only, Fresnel
transmittance at entry and exit, r the straight distance between entry and exit). It is the
dipole model computed exactly, not a light-transport ground truth: on flat slabs the random walk
(:func:`glfx.reference.sss.random_walk_slab`) agrees with the dipole's total reflectance to a
few per cent (tests/test_sss.py). Rungs, cheapest first: ``wrap`` (no thickness),
``frostbite`` (a static local thickness), ``depth-map`` with Green's ``exp(-sigma_t s)`` and with
the dipole's tail as its lookup, the slab law through the body's thickness along the inward normal
(``sss_path="normal"``) or the shorter of that and the traced chord (``"shorter"``), the same paths with the
slab's transmitted radiance by thickness and exit cosine tabulated by the float64 random walk
(``sss_attenuation="walk"``: forward-peaked exit, no diffusion), and the dipole summed over
light-space maps of 8, 16 and 32
texels per side (the cost grows with the square of the map size).
"""
from __future__ import annotations

import numpy as np

from ..bench import Rung, ladder
from ..meshes import sphere, torus
from ..renderer import render
from ..scene import Camera, Environment, Light, Object, Scene
from ..materials import Translucent

LIGHT = Light(direction=(-0.8, -0.25, 0.55), color=(4.0, 4.0, 4.0))
CAMERA = Camera(eye=(0.0, 0.0, 4.0), fov_y=36.0)

RUNGS = [("wrap", {"sss": "wrap"}), ("wrap, the slide's", {"sss": "wrap", "sss_wrap": "slide"}),
         ("frostbite", {"sss": "frostbite"}),
         ("depth-map exp(-sigma_t s)", {"sss": "depth-map", "sss_attenuation": "extinction"}),
         ("depth-map dipole tail", {"sss": "depth-map", "sss_attenuation": "dipole"}),
         ("depth-map slab", {"sss": "depth-map", "sss_attenuation": "slab"}),
         ("traced path, dipole tail", {"sss": "depth-map", "sss_attenuation": "dipole", "sss_path": "traced"}),
         ("traced path, slab", {"sss": "depth-map", "sss_attenuation": "slab", "sss_path": "traced"}),
         ("normal thickness, slab", {"sss": "depth-map", "sss_attenuation": "slab", "sss_path": "normal"}),
         ("shorter path, slab", {"sss": "depth-map", "sss_attenuation": "slab", "sss_path": "shorter"}),
         ("normal thickness, walk table", {"sss": "depth-map", "sss_attenuation": "walk", "sss_path": "normal"}),
         ("shorter path, walk table", {"sss": "depth-map", "sss_attenuation": "walk", "sss_path": "shorter"})] + \
    [(f"dipole map {m}", {"sss": "dipole", "sss_map_size": m}) for m in (8, 16, 32)]
QUICK = ("wrap", "frostbite", "depth-map exp(-sigma_t s)", "traced path, slab", "normal thickness, slab",
         "shorter path, slab", "normal thickness, walk table", "dipole map 8")
RUNGS += [("traced 2 paths", {"sss": "traced", "sss_samples": 2})]
REFERENCE_SAMPLES = 32
QUICK_SAMPLES = 4
TORUS_LIGHT = Light(direction=(0.25, -0.3, 0.92), color=(4.0, 4.0, 4.0))      # from behind, above, left
TORUS_TRANSFORM = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.5, -0.866, 0.0], [0.0, 0.866, 0.5, 0.0], [0.0, 0.0, 0.0, 1.0]])


def ladder_scene(material=None, lights=(LIGHT,), subdivisions=4) -> Scene:
    """The ladder's sphere (radius 1 at the origin) in a black environment."""
    black = Environment.latlong(np.zeros((8, 16, 3), np.float32), name="black")
    return Scene(camera=CAMERA, environment=black, lights=list(lights),
                 objects=[Object(sphere(1.0, subdivisions), material or Translucent(), name="wax sphere")])


def torus_scene(material=None, segments=64, rings=32) -> Scene:
    """The torus ladder's scene: a torus (major 0.7, minor 0.3) tilted 60 degrees, lit from behind, g = 0.5."""
    black = Environment.latlong(np.zeros((8, 16, 3), np.float32), name="black")
    m = material or Translucent(g=0.5, sigma_s=12.0)
    return Scene(camera=Camera(eye=(0.0, 0.0, 3.2), fov_y=40.0), environment=black, lights=[TORUS_LIGHT],
                 objects=[Object(torus(0.7, 0.3, segments, rings), m, transform=TORUS_TRANSFORM, name="wax torus")])


TRUTH_CHUNKS = ("sss/traced.glsl", "sss/random_walk.glsl", "multiple_refraction/bvh.glsl",
                "multiple_refraction/ray_triangle.glsl", "optics/fresnel.glsl", "surface/translucent.glsl",
                "programs/surface.frag", "programs/surface.vert")


def truth_key(scene, width, height, samples) -> str:
    """A digest of everything the traced image depends on: the shaders' text, the plan, the meshes, the size."""
    import hashlib

    from .. import shaderlib
    from ..passes import sss as sss_pass
    from ..planner import plan
    h = hashlib.sha1()
    for c in TRUTH_CHUNKS:
        h.update(shaderlib.source(c)[1].encode())
    p = plan(scene, sss="traced", sss_samples=samples)
    for ps in p.passes:
        h.update(repr((ps.name, sorted(ps.defines.items()),
                       sorted((k, np.asarray(v).tobytes()) for k, v in ps.params.items() if k.startswith("u_")))).encode())
    for o in scene.objects:
        h.update(np.asarray(o.mesh.vertices, np.float64).tobytes() + np.asarray(o.mesh.faces, np.int64).tobytes())
        h.update(np.asarray(o.transform, np.float64).tobytes())
    h.update(repr((scene.camera, width, height, samples, sss_pass.PATHS_PER_DRAW, sss_pass.TRACED_MAX_EVENTS)).encode())
    return h.hexdigest()


def traced_reference(scene, width, height, quick, samples=None):
    """``sss="traced"`` with :data:`REFERENCE_SAMPLES` (or :data:`QUICK_SAMPLES`) paths per pixel.

    The image is deterministic, so it is kept on disk (``$GLFX_CACHE`` or ``~/.cache/glfx``, folder
    ``sss-truth``) under :func:`truth_key`: the first bench run traces it, later ones read it.
    """
    from ..diskcache import cached_array
    n = samples or (QUICK_SAMPLES if quick else REFERENCE_SAMPLES)
    return cached_array("sss-truth", truth_key(scene, width, height, n), (height, width, 3), np.float32,
                        lambda: render(scene, width, height, sss="traced", sss_samples=n))


@ladder("sss", title="Subsurface scattering (wax sphere lit from behind and the side) vs sss='traced'", order=60)
def build(width, height, quick):
    """Reference: the random walk; rungs: every ``sss`` mode."""
    scene = ladder_scene()
    rungs = [Rung(n, scene, o) for n, o in RUNGS if not quick or n in QUICK]
    return traced_reference(scene, width, height, quick), rungs


@ladder("sss-torus", title="Subsurface scattering (back-lit tilted torus, g = 0.5) vs sss='traced'", order=61)
def build_torus(width, height, quick):
    """Reference: the random walk; rungs: every ``sss`` mode on the torus."""
    scene = torus_scene()
    rungs = [Rung(n, scene, o) for n, o in RUNGS if not quick or n in QUICK]
    return traced_reference(scene, width, height, quick), rungs
