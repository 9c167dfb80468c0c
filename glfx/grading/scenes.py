"""Scenes the assignment tests render, by name, with their parameters from the test file.

Each builder returns a fresh :class:`glfx.Scene`; the test's ``options`` pick the rungs
(``envmap``, ``fresnel``, ``thickness``, ...). They are small on purpose: a scene test renders
at 64x64 to 128x128 and takes a fraction of a second on llvmpipe.

================ ====================================================================
name             what it exercises
================ ====================================================================
latlong_view     the background through a lat-long map of a coded test pattern
mirror_sphere    a mirror sphere reflecting that pattern (the lookup per fragment)
glass_sphere     a glass sphere (refraction, Fresnel; absorption when coloured)
glass_box        a rotated glass cube (flat faces, long and short chords)
translucent_     a back-lit translucent (wax) sphere, ``sss="wrap"``: light wrapping past
sphere           the terminator into the side facing the camera
water_caustics   not a Scene: a caustic map of :class:`glfx.caustics.WaterCaustics`
                 (``method="mesh"``); its ``options`` go to WaterCaustics
================ ====================================================================

A builder returns a :class:`glfx.Scene`, rendered by ``glfx.render(scene, **options)``, or a
callable ``(width, height, **options) -> image`` for what is not a Scene (caustic maps).

Absorbing glass takes its coefficient directly (``sigma``, per channel, 1 / world unit): a
colour at a depth would go through ``absorption_sigma``, which is an assignment, so the scene
would depend on it (and on its twin, which a student edition does not have).
"""
from __future__ import annotations

import numpy as np

from .. import meshes
from ..materials import Glass, Mirror
from ..scene import Camera, Environment, Object, Scene


def coded_pattern(height: int = 64) -> np.ndarray:
    """A lat-long image whose every texel says where it is: red grows with u, green with v,
    blue is a 12 x 6 checkerboard, and a bright marker sits at u = 0.75 (toward +X).

    Parameters
    ----------
    height : int, default 64
        Rows (the width is twice that), >= 8.
    """
    if height < 8:
        raise ValueError(f"coded_pattern height must be >= 8 rows; got {height}")
    h, w = height, 2 * height
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    uu, vv = np.meshgrid(u, v)
    check = ((np.floor(uu * 12) + np.floor(vv * 6)) % 2).astype(np.float64)
    img = np.stack([0.1 + 0.8 * uu, 0.1 + 0.8 * vv, 0.15 + 0.6 * check], -1)
    marker = (np.abs(uu - 0.75) < 0.03) & (np.abs(vv - 0.5) < 0.06)
    img[marker] = (2.0, 2.0, 0.2)
    return img.astype(np.float32)


class _Absorbing(Glass):
    """A glass whose absorption coefficient is given, not derived from a colour."""

    def __init__(self, ior, sigma):
        sigma = np.asarray(sigma, np.float64)
        if sigma.shape != (3,) or not np.all(np.isfinite(sigma)) or np.any(sigma < 0):
            raise ValueError(f"sigma must be three finite coefficients >= 0 (1 / world unit); got {sigma.tolist()}")
        super().__init__(ior=ior, absorption_color=(0.5, 0.5, 0.5))
        self._sigma = sigma

    def sigma(self) -> np.ndarray:
        return self._sigma.copy()


def _glass(ior, sigma, absorption_color, absorption_depth):
    ior = ior if not isinstance(ior, list) else tuple(ior)
    if sigma is not None:
        return _Absorbing(ior, sigma)
    return Glass(ior=ior, absorption_color=None if absorption_color is None else tuple(absorption_color),
                 absorption_depth=absorption_depth)


def _camera(eye, target, fov_y):
    return Camera(eye=tuple(eye), target=tuple(target), up=(0.0, 1.0, 0.0), fov_y=float(fov_y))


def latlong_view(target=(0.0, 0.0, -1.0), fov_y=100.0, pattern=64):
    """Camera at the origin looking at ``target`` through a lat-long map of :func:`coded_pattern`."""
    return Scene(camera=_camera((0.0, 0.0, 0.0), target, fov_y),
                 environment=Environment.latlong(coded_pattern(pattern)), objects=[])


def mirror_sphere(eye=(0.0, 0.0, 3.0), fov_y=45.0, pattern=64):
    """A unit mirror sphere in the :func:`coded_pattern` environment."""
    return Scene(camera=_camera(eye, (0.0, 0.0, 0.0), fov_y), environment=Environment.latlong(coded_pattern(pattern)),
                 objects=[Object(meshes.sphere(1.0, 3), Mirror((1.0, 1.0, 1.0)))])


def glass_sphere(ior=1.5, sigma=None, eye=(0.0, 0.0, 4.0), fov_y=35.0, environment="studio",
                 absorption_color=None, absorption_depth=1.0):
    """A unit glass sphere in a procedural environment; absorbing with ``sigma`` (per channel)."""
    glass = _glass(ior, sigma, absorption_color, absorption_depth)
    return Scene(camera=_camera(eye, (0.0, 0.0, 0.0), fov_y), environment=Environment.procedural(environment),
                 objects=[Object(meshes.sphere(1.0, 3), glass)])


def glass_box(ior=1.5, sigma=None, eye=(1.6, 1.2, 3.2), fov_y=35.0, environment="studio", absorption_color=None,
              absorption_depth=1.0):
    """A rotated glass cube of side 1.4 in a procedural environment; absorbing with ``sigma``."""
    glass = _glass(ior, sigma, absorption_color, absorption_depth)
    return Scene(camera=_camera(eye, (0.0, 0.0, 0.0), fov_y), environment=Environment.procedural(environment),
                 objects=[Object(meshes.box((1.4, 1.4, 1.4)), glass)])


def translucent_sphere(light_dir=(0.0, 0.0, 1.0), wrap=0.5, scatter_color=None, scatter_width=0.3,
                       light_color=(4.0, 4.0, 4.0), fill_dir=None, fill_color=(1.0, 1.0, 1.0), subdivisions=3):
    """The ``sss`` ladder's wax sphere (radius 1, black environment) lit by a directional light and,
    with ``fill_dir``, a second (fill) light whose sum with the first shows negative light; the
    default light travels along +Z, away from the camera: straight from behind."""
    from ..ladders.sss import ladder_scene
    from ..scene import Light
    from ..materials import Translucent
    m = Translucent(wrap=wrap, scatter_color=None if scatter_color is None else tuple(scatter_color),
                    scatter_width=scatter_width)
    lights = [Light(direction=tuple(light_dir), color=tuple(light_color))]
    if fill_dir is not None:
        lights.append(Light(direction=tuple(fill_dir), color=tuple(fill_color)))
    return ladder_scene(m, lights=tuple(lights), subdivisions=subdivisions)


def water_caustics(depth=1.0, light_dir=(0.0, -1.0, 0.0), scale=1.0, time=0.0, box=1):
    """A caustic map of :meth:`glfx.caustics.WaterSurface.pool` on a floor ``depth`` below: a callable
    ``(width, height, **options)`` whose options (``grid``, ``area``, ``method``, ...) go to
    :class:`glfx.caustics.WaterCaustics`."""
    from ..caustics import WaterCaustics, WaterSurface
    from ..scene import Light
    surface = WaterSurface.pool(scale=scale)
    light = Light(direction=tuple(light_dir))

    def render(width, height, **options):
        return WaterCaustics(surface, depth, light=light, **options).render(width, height, time=time, box=box)
    return render


SCENES = {"latlong_view": latlong_view, "mirror_sphere": mirror_sphere, "glass_sphere": glass_sphere,
          "glass_box": glass_box, "translucent_sphere": translucent_sphere, "water_caustics": water_caustics}


def build(name: str, **params) -> Scene:
    """The scene ``name`` with ``params``; a ValueError names the known scenes or parameters."""
    if name not in SCENES:
        raise ValueError(f"no grading scene {name!r}; known: {', '.join(SCENES)}")
    try:
        return SCENES[name](**params)
    except TypeError as e:
        raise ValueError(f"grading scene {name!r}: {e}") from None
