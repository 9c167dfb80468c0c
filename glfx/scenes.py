"""Built-in scenes, by name: what ``glfx render sphere`` draws, and what the tour and the bench use.

Each builder takes no required argument and returns a fresh :class:`glfx.Scene` in the
procedural ``studio`` environment (no download needed). The files in ``examples/scenes/``
describe the same scenes in TOML (:mod:`glfx.scenefile`).

=============== =======================================================================
name            what it shows
=============== =======================================================================
empty           no objects: the environment alone (envmap and background passes only)
sphere          a clear glass sphere, ior 1.5 (the slides' refraction shader)
wine_glass      a wine glass of absorbing, wine-coloured glass (Beer-Lambert)
prism           a 45 degree prism of dense flint glass (dispersion, total internal reflection);
                ``glfx render prism`` traces it with 16 wavelengths (:data:`DEMO_OPTIONS`)
mirror_diffuse  a mirror sphere beside a diffuse box (opaque materials only)
torus           an absorbing glass torus (a non-convex object: thickness needs peeling)
pool            a pool floor inside wavy water, lit by the sun (caustics)
knot            a clear glass tube along a trefoil knot (38400 triangles): strands seen through
                strands, light piped along the tube by total internal reflection
knot_absorbing  the same knot in blue absorbing glass (Beer-Lambert along every path)
sphere_capsule  a clear glass sphere in front of an absorbing red glass capsule (glass seen
                through glass)
glass_on_table  a wine glass and a clear ball standing on a checker table, lit by the studio and
                a sun (opaque objects seen through glass)
glass_of_wine   a clear wine glass holding red wine (three media: air, glass, wine; the wine
                overlaps the bowl's wall, the standard trick for touching media)
ice_in_water    two ice cubes (n = 1.309) inside a block of water (n = 1.333) on the table
paperweight     a glass paperweight with an air bubble inside it, on the table
=============== =======================================================================
"""
from __future__ import annotations

import math

import numpy as np

from .materials import Diffuse, Glass, Mirror
from .scene import Camera, Environment, Object, Scene


def mesh(name: str, **params):
    """Built-in mesh ``name`` (:func:`glfx.meshes.load`), remembering how it was made so a scene
    file written by :func:`glfx.scenefile.save_scene` names it instead of storing triangles."""
    from . import meshes
    m = meshes.load(name, **params)
    m.metadata["glfx_mesh"] = {"name": name, **params}
    return m


def translate(x, y, z) -> np.ndarray:
    """4x4 translation matrix (world units)."""
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def glass_sphere(material=None, *, subdivisions=4, environment="studio", camera=None) -> Scene:
    """The lessons' workhorse: a unit sphere at the origin, seen from (0, 0, 4) with a 40 degree view.

    Parameters
    ----------
    material : Material, default ``Glass(ior=1.5)``
    subdivisions : int, default 4
        Icosphere subdivisions (4: 2562 vertices).
    environment : str or Environment, default "studio"
        A procedural environment's name, or an environment.
    camera : Camera, optional
    """
    env = Environment.procedural(environment) if isinstance(environment, str) else environment
    return Scene(camera=camera or Camera(eye=(0.0, 0.0, 4.0), fov_y=40.0), environment=env,
                 objects=[Object(mesh("sphere", radius=1.0, subdivisions=subdivisions),
                                 material or Glass(ior=1.5), name="glass sphere")])


def _sphere():
    return glass_sphere()


def _wine_glass():
    wine = Glass(ior=1.5, absorption_color=(0.85, 0.12, 0.18), absorption_depth=0.5, name="wine glass")
    return Scene(camera=Camera(eye=(0.0, 0.5, 4.2), target=(0.0, 0.1, 0.0), fov_y=38.0),
                 objects=[Object(mesh("wine_glass"), wine, name="wine glass")])


#: Options ``glfx render NAME`` / ``glfx plan NAME`` use for a built-in scene, so that the demo shows
#: what the scene is about (``-o`` overrides them). The prism: traced, so both faces refract and the
#: hypotenuse reflects totally, with a continuous spectrum (single-interface refraction shows
#: almost no colour there).
DEMO_OPTIONS = {"prism": {"refraction": "traced", "dispersion": "spectral", "wavelengths": 16}}


def _prism():
    return Scene(camera=Camera(eye=(1.6, 0.9, 2.6), target=(0.0, 0.0, 0.0), fov_y=38.0),
                 objects=[Object(mesh("prism", angle_deg=45.0, size=1.2, height=1.2), Glass(ior="sf11"), name="flint prism")])


def _mirror_diffuse():
    return Scene(camera=Camera(eye=(0.0, 0.6, 4.5), target=(0.0, 0.0, 0.0), fov_y=40.0),
                 objects=[Object(mesh("sphere", radius=0.8, subdivisions=4), Mirror((0.95, 0.95, 0.95)), translate(-0.9, 0, 0),
                                 name="mirror sphere"),
                          Object(mesh("box", size=1.0), Diffuse((0.7, 0.3, 0.2)), translate(1.0, -0.3, 0),
                                 name="diffuse box")])


def _torus():
    rot = np.eye(4)
    c, s = np.cos(np.radians(60)), np.sin(np.radians(60))
    rot[1:3, 1:3] = [[c, -s], [s, c]]
    amber = Glass(ior=1.5, absorption_color="#ffb070", absorption_depth=0.3, name="amber glass")
    return Scene(camera=Camera(eye=(0.0, 0.0, 4.0), fov_y=40.0),
                 objects=[Object(mesh("torus", major=0.8, minor=0.3), amber, rot, name="amber torus")])


KNOT_CAMERA = dict(eye=(0.0, 0.6, 4.0), target=(0.0, 0.0, 0.0), fov_y=36.0)


def knot(material=None, triangles: int = 38400) -> Scene:
    """The trefoil-knot glass tube (:func:`glfx.meshes.trefoil`) seen slightly from above.

    Parameters
    ----------
    material : Material, default ``Glass(ior=1.5)``
    triangles : int, default 38400
        About how many triangles (>= 300): rings and sides keep the default's proportions
        (600 x 32), for measuring how a rung's cost grows with the triangle count.
    """
    if int(triangles) < 300:
        raise ValueError(f"knot needs at least 300 triangles; got {triangles}")
    sides = max(3, round(math.sqrt(int(triangles) / 37.5)))
    params = {} if int(triangles) == 38400 else {"segments": round(sides * 18.75), "sides": sides}
    return Scene(camera=Camera(**KNOT_CAMERA),
                 objects=[Object(mesh("trefoil", **params), material or Glass(ior=1.5), name="glass knot")])


def _knot(material=None):
    return knot(material)


def _knot_absorbing():
    blue = Glass(ior=1.5, absorption_color=(0.25, 0.55, 0.9), absorption_depth=0.3, name="blue glass")
    return _knot(blue)


def _sphere_capsule():
    red = Glass(ior=1.5, absorption_color=(0.9, 0.2, 0.15), absorption_depth=0.4, name="red glass")
    return Scene(camera=Camera(eye=(0.0, 0.3, 4.0), target=(0.0, 0.0, 0.0), fov_y=38.0),
                 objects=[Object(mesh("sphere", radius=0.55, subdivisions=5), Glass(ior=1.5), translate(-0.2, -0.1, 0.6),
                                 name="clear sphere"),
                          Object(mesh("capsule", radius=0.3, height=0.9), red, translate(0.2, 0.0, -0.6),
                                 name="red capsule")])


def _glass_on_table():
    table = Diffuse((0.85, 0.8, 0.72), checker=(0.12, 0.1, 0.09), checker_size=0.3)
    from .scene import Light
    return Scene(camera=Camera(eye=(0.0, 1.1, 4.2), target=(0.0, -0.2, 0.0), fov_y=38.0),
                 lights=[Light(direction=(0.4, -1.0, -0.3), color=(2.0, 1.9, 1.7))],
                 objects=[Object(mesh("wine_glass"), Glass(ior=1.5), translate(-0.55, 0.0, 0.0), name="wine glass"),
                          Object(mesh("sphere", radius=0.4, subdivisions=4), Glass(ior=1.5), translate(0.7, -0.6, 0.4),
                                 name="clear ball"),
                          Object(mesh("box", size=(5.0, 0.1, 3.0)), table, translate(0.0, -1.05, 0.0), name="table")])


def _table_top(y=-1.0):
    table = Diffuse((0.85, 0.8, 0.72), checker=(0.12, 0.1, 0.09), checker_size=0.3)
    return Object(mesh("box", size=(5.0, 0.1, 3.0)), table, translate(0.0, y - 0.05, 0.0), name="table")


def _sun():
    from .scene import Light
    return Light(direction=(0.4, -1.0, -0.3), color=(2.0, 1.9, 1.7))


def _glass_of_wine():
    glass = Object(mesh("wine_glass"), Glass(ior=1.5, name="crystal"), name="wine glass")
    red = Glass(ior=1.34, absorption_color=(0.75, 0.08, 0.12), absorption_depth=0.25, name="red wine")
    wine = Object(mesh("wine", fill=0.6), red, inside=glass, name="wine")
    return Scene(camera=Camera(eye=(0.0, 0.7, 4.2), target=(0.0, 0.0, 0.0), fov_y=38.0), lights=[_sun()],
                 objects=[glass, wine, _table_top()])


def _ice_in_water():
    water = Object(mesh("box", size=(1.6, 1.0, 1.0)), Glass(ior="water", name="water"), translate(0.0, -0.499, 0.0),
                   name="water")
    spin = np.eye(4)
    c, s = math.cos(0.5), math.sin(0.5)
    spin[:3, :3] = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    ice = [Object(mesh("box", size=(0.35, 0.35, 0.35)), Glass(ior=1.309, name="ice"),
                  translate(x, y, z) @ spin, inside=water, name=f"ice cube {k}")
           for k, (x, y, z) in enumerate(((-0.35, -0.25, 0.1), (0.35, -0.3, -0.1)))]
    return Scene(camera=Camera(eye=(0.0, 0.8, 3.6), target=(0.0, -0.4, 0.0), fov_y=38.0), lights=[_sun()],
                 objects=[water, *ice, _table_top()])


def _paperweight():
    weight = Object(mesh("sphere", radius=0.7, subdivisions=5), Glass(ior=1.5, name="lead glass"),
                    translate(0.0, -0.3, 0.0), name="paperweight")
    bubble = Object(mesh("sphere", radius=0.16, subdivisions=3), Glass(ior=1.0, name="air"),
                    translate(0.12, -0.18, 0.1), inside=weight, name="bubble")
    return Scene(camera=Camera(eye=(0.0, 0.9, 3.4), target=(0.0, -0.4, 0.0), fov_y=38.0), lights=[_sun()],
                 objects=[weight, bubble, _table_top()])


def _pool():
    from .caustics import WaterCaustics, WaterSurface
    from .scene import Light
    return WaterCaustics(WaterSurface.pool(1.0), 1.0, light=Light(direction=(0.1, -1.0, 0.05), color=(3.0, 3.0, 3.0))
                         ).scene()


BUILTINS = {
    "empty": lambda: Scene(camera=Camera(), environment=Environment.procedural("studio"), objects=[]),
    "sphere": _sphere,
    "wine_glass": _wine_glass,
    "prism": _prism,
    "mirror_diffuse": _mirror_diffuse,
    "torus": _torus,
    "knot": _knot,
    "knot_absorbing": _knot_absorbing,
    "sphere_capsule": _sphere_capsule,
    "glass_on_table": _glass_on_table,
    "glass_of_wine": _glass_of_wine,
    "ice_in_water": _ice_in_water,
    "paperweight": _paperweight,
    "pool": _pool,
}


def names() -> list:
    """The built-in scene names."""
    return list(BUILTINS)


def builtin(name: str) -> Scene:
    """A fresh built-in scene.

    Parameters
    ----------
    name : str
        One of :func:`names` (``"empty"``, ``"sphere"``, ``"wine_glass"``, ``"prism"``,
        ``"mirror_diffuse"``, ``"torus"``, ``"pool"``, ``"knot"``, ``"knot_absorbing"``, ``"sphere_capsule"``).

    Returns
    -------
    Scene
    """
    if name not in BUILTINS:
        raise ValueError(f"no built-in scene {name!r}; known: {', '.join(BUILTINS)}")
    return BUILTINS[name]()
