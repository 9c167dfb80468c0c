"""Subsurface-scattering ladder: wrap, Frostbite, Green's depth map and the dipole, against the dipole.

Slides "Sub-surface Scattering", "Real-time BSSRDF Approximation" (PHYSICS.md section 8). The scene
is a wax-like ``Translucent`` sphere of radius 1 in a black environment, lit from behind and to the
side, so that both the lit crescent and the light coming through the object show.

Reference: Jensen et al. 2001's dipole BSSRDF integrated over the EXACT sphere by float64
quadrature (:func:`glfx.reference.sss.dipole_sphere_image`: multiple scattering only, Fresnel
transmittance at entry and exit, r the straight distance between entry and exit). It is the
dipole model computed exactly, not a light-transport ground truth: on flat slabs the random walk
(:func:`glfx.reference.sss.random_walk_slab`) agrees with the dipole's total reflectance to a
few per cent (tests/test_sss.py). Rungs, cheapest first: ``wrap`` (no thickness),
``frostbite`` (a static local thickness), ``depth-map`` with Green's ``exp(-sigma_t s)`` and with
the dipole's tail as its lookup, and the dipole summed over light-space maps of 8, 16 and 32
texels per side (the cost grows with the square of the map size).
"""
from __future__ import annotations

import numpy as np

from ..bench import Rung, ladder
from ..meshes import sphere
from ..scene import Camera, Environment, Light, Object, Scene
from ..reference.sss import dipole_sphere_image
from ..materials import Translucent

LIGHT = Light(direction=(-0.8, -0.25, 0.55), color=(4.0, 4.0, 4.0))
CAMERA = Camera(eye=(0.0, 0.0, 4.0), fov_y=36.0)

RUNGS = [("wrap", {"sss": "wrap"}), ("frostbite", {"sss": "frostbite"}),
         ("depth-map exp(-sigma_t s)", {"sss": "depth-map", "sss_attenuation": "extinction"}),
         ("depth-map dipole tail", {"sss": "depth-map", "sss_attenuation": "dipole"})] + \
    [(f"dipole map {m}", {"sss": "dipole", "sss_map_size": m}) for m in (8, 16, 32)]
QUICK = ("wrap", "frostbite", "depth-map exp(-sigma_t s)", "dipole map 8")


def ladder_scene(material=None, lights=(LIGHT,), subdivisions=4) -> Scene:
    """The ladder's sphere (radius 1 at the origin) in a black environment."""
    black = Environment.latlong(np.zeros((8, 16, 3), np.float32), name="black")
    return Scene(camera=CAMERA, environment=black, lights=list(lights),
                 objects=[Object(sphere(1.0, subdivisions), material or Translucent(), name="wax sphere")])


@ladder("sss", title="Subsurface scattering (back-lit wax sphere) vs the dipole integrated exactly", order=60)
def build(width, height, quick):
    """Reference: the float64 dipole on the exact sphere; rungs: the four ``sss`` modes."""
    scene = ladder_scene()
    reference = dipole_sphere_image(CAMERA, width, height, scene.objects[0].material, scene.lights)
    rungs = [Rung(n, scene, o) for n, o in RUNGS if not quick or n in QUICK]
    return reference, rungs
