"""The lessons' live scenes, by lesson name: what ``glfx view LESSON --window`` shows, what the
notebooks' live cells open, and which rungs the number keys step through.

Each :class:`Lesson` builds a fresh source (a :class:`glfx.Scene`, or water caustics for
lesson 07), names the ladder rungs worth comparing (as render options), the options it starts
with and the assignment whose student chunk re-renders it (``glfx view ASSIGNMENT_DIR
--window``).
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Lesson:
    name: str
    title: str
    build: object                       # () -> Scene or WaterCaustics
    rungs: tuple                        # ((label, options), ...)
    options: dict = field(default_factory=dict)
    assignments: tuple = ()


def _refraction():
    from .. import scenes
    return scenes.glass_sphere(subdivisions=1)   # coarse: per-vertex shading shows its facets


def _fresnel():
    from .. import scenes
    return scenes.glass_sphere()


def _dispersion():
    from .. import scenes
    from ..materials import Glass
    s = scenes.builtin("prism")
    s.objects[0].material = Glass(ior=1.62, abbe=25.0, name="dense flint (Abbe)")
    return s


def _transmittance():
    from .. import scenes
    return scenes.builtin("wine_glass")          # wine-coloured glass: non-convex (bowl and stem)


def _multiple():
    from ..ladders.multiple_refraction import torus_scene
    return torus_scene()


def _caustics():
    from ..caustics import WaterCaustics, WaterSurface
    return WaterCaustics(WaterSurface.pool(1.0), 0.8, grid=128)


def _envmaps():
    from ..figures.envmap import mirror_scene
    return mirror_scene()


def _sss():
    from ..ladders.sss import ladder_scene
    return ladder_scene()


LESSONS = {l.name: l for l in (
    Lesson("01_environment_maps", "a mirror sphere in the studio, each map kind", _envmaps,
           (("lat-long", {"envmap": "latlong"}), ("cube", {"envmap": "cube"}), ("sphere map", {"envmap": "sphere"}),
            ("exact", {"envmap": "procedural"})), {}, ("envmap",)),
    Lesson("02_refraction", "the slide's refraction shader on a coarse glass sphere", _refraction,
           (("per vertex", {"shading": "vertex"}), ("per fragment", {"shading": "fragment"})), {}, ("refract",)),
    Lesson("03_fresnel", "Fresnel reflectance on a glass sphere", _fresnel,
           (("Schlick", {"fresnel": "schlick"}), ("exact", {"fresnel": "exact"})), {}, ("fresnel",)),
    Lesson("04_dispersion", "a dense flint prism (Abbe number 25)", _dispersion,
           (("one index", {"dispersion": "none"}), ("rgb", {"dispersion": "rgb"}),
            ("spectral, 16", {"dispersion": "spectral", "wavelengths": 16})), {}, ()),
    Lesson("05_transmittance", "a wine glass (non-convex): Beer-Lambert and thickness", _transmittance,
           (("two-pass", {"thickness": "two-pass"}), ("peel, 4 layers", {"thickness": "peel", "peel_layers": 4}),
            ("additive", {"thickness": "additive"}), ("k-buffer", {"thickness": "kbuffer"})),
           {"thickness": "two-pass"}, ("beer_lambert", "thickness")),
    Lesson("06_multiple_refractions", "a clear glass torus: one, two and traced interfaces", _multiple,
           (("single", {"refraction": "single"}), ("Wyman", {"refraction": "wyman"}),
            ("Oliveira & Brauwers", {"refraction": "two-interface"}),
            ("Davis & Wyman", {"refraction": "davis-wyman"}), ("traced", {"refraction": "traced", "trace_depth": 4})),
           {}, ()),
    Lesson("07_caustics", "water caustics on a pool floor", _caustics,
           (("GSC", {"method": "gsc"}), ("mesh", {"method": "mesh"}), ("photons", {"method": "photons"})), {},
           ("caustics",)),
    Lesson("08_subsurface_scattering", "a wax sphere lit from the side", _sss,
           (("wrap", {"sss": "wrap"}), ("frostbite", {"sss": "frostbite"}), ("depth map", {"sss": "depth-map"}),
            ("dipole", {"sss": "dipole"})), {}, ("subsurface",)),
)}


def names() -> list:
    return list(LESSONS)


def lesson(name: str) -> Lesson:
    """The lesson ``name`` (``"02_refraction"``; ``"02"`` and ``"refraction"`` also match)."""
    if name in LESSONS:
        return LESSONS[name]
    hits = [n for n in LESSONS if n.split("_", 1)[0] == name or n.split("_", 1)[1] == name or
            name.removesuffix(".ipynb").endswith(n)]
    if len(hits) == 1:
        return LESSONS[hits[0]]
    raise ValueError(f"no lesson {name!r}; known: {', '.join(LESSONS)}")


def for_assignment(assignment: str) -> Lesson:
    """The lesson whose scene an assignment's chunk changes."""
    for l in LESSONS.values():
        if assignment in l.assignments:
            return l
    return LESSONS["02_refraction"]
