"""What a live view shows: a :class:`glfx.Scene` rendered with options, or water caustics.

A source knows its controls, renders an image for a set of options at a size, describes its
plan, and reports what state a frame depends on (so the reference image is cached).
"""
from __future__ import annotations

import math

import numpy as np

from . import controls as C


class SceneSource:
    """A scene rendered by :class:`glfx.renderer.Renderer` through :func:`glfx.plan`."""

    kind = "scene"
    orbit = True

    def __init__(self, scene):
        from ..scene import Scene
        if not isinstance(scene, Scene):
            raise TypeError(f"glfx.live needs a glfx.Scene (or a glfx.caustics.WaterCaustics); "
                            f"got {type(scene).__name__}")
        self.scene = scene

    # ---- state
    @property
    def camera(self):
        return self.scene.camera

    @camera.setter
    def camera(self, cam):
        self.scene.camera = cam

    def signature(self):
        """Everything but the options that a frame depends on."""
        cam = self.scene.camera
        mats = tuple((id(o.material), repr(o.material)) for o in self.scene.objects)
        return (id(self.scene), cam.eye, cam.target, cam.up, cam.fov_y, mats, id(self.scene.environment))

    def normalise(self, options):
        from ..planner import normalise_options
        return normalise_options(dict(options))

    def plan(self, options):
        from ..planner import plan
        return plan(self.scene, **options)

    def render(self, renderer, width, height, options, plan=None):
        return renderer.render(self.scene, width, height, plan=plan if plan is not None else self.plan(options))

    def default(self, name):
        from ..planner import OPTIONS
        return OPTIONS[name].default if name in OPTIONS else None

    def option_names(self):
        from ..planner import OPTIONS, _load_effects
        _load_effects()
        return list(OPTIONS)

    def controls(self, options, plan=None):
        out = C.option_controls(options, self.option_names())
        if plan is not None:
            unused = C.unused_options(plan, options)
            for c in out:
                c.disabled = unused.get(c.label)
        for i, obj in enumerate(self.scene.objects):
            out += C.material_controls(i, obj)
        return out

    def set_param(self, index, param, value):
        obj = self.scene.objects[index]
        obj.material = C.apply_material_control(obj.material, param, value)

    def describe(self, plan):
        return [p.name for p in plan.passes]

    def state(self):
        """JSON-able state: camera and each object's material parameters."""
        cam = self.scene.camera
        mats = []
        for o in self.scene.objects:
            p = C.material_params(o.material)
            mats.append({"type": type(o.material).__name__, **{k: _jsonable(v) for k, v in p.items()}})
        return {"camera": {"eye": list(cam.eye), "target": list(cam.target), "up": list(cam.up),
                           "fov_y": cam.fov_y}, "materials": mats}


def _jsonable(v):
    if isinstance(v, (tuple, list, np.ndarray)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    return v


class CausticsSource:
    """Water caustics (:class:`glfx.caustics.WaterCaustics`): the irradiance on the pool floor seen
    from above. The knobs are the wave height (a scale of the surface's amplitudes), the sun's
    elevation and azimuth, the method and the grid; the floor is at the caustics' depth.
    """

    kind = "caustics"
    orbit = False
    OPTIONS = {  # name: (default, choices or (low, high), doc)
        "method": ("mesh", ("gsc", "mesh", "photons"), "how the caustic is computed: Guardado & Sanchez-Crespo's "
                   "sun lookup, the forward mesh (area ratios), or float64 photons (the reference)"),
        "wave_height": (1.0, (0.0, 3.0), "scale of every wave amplitude (0: still water, no caustic)"),
        "sun_elevation": (90.0, (5.0, 90.0), "degrees above the horizon (90: the zenith)"),
        "sun_azimuth": (0.0, (-180.0, 180.0), "degrees from +X toward +Z"),
        "depth": (None, (0.05, 3.0), "pool depth, world units: the floor is at y = -depth"),
        "grid": (128, (16, 512), "grid cells per patch side (mesh, gsc)"),
        "exposure": (0.0, (-6.0, 6.0), "stops applied before the tone map"),
        "time": (0.0, (0.0, 10.0), "seconds: the waves travel"),
    }

    def __init__(self, caustics):
        from ..caustics import WaterCaustics
        if not isinstance(caustics, WaterCaustics):
            raise TypeError(f"expected a glfx.caustics.WaterCaustics; got {type(caustics).__name__}")
        self.base = caustics
        self.surface = caustics.surface
        self.scene = None
        self.camera = None

    def signature(self):
        return (id(self.base),)

    def normalise(self, options):
        out = {}
        for k, (default, rng, _) in self.OPTIONS.items():
            v = options.get(k, default if default is not None else self.base.depth if k == "depth" else None)
            if k == "method":
                if v not in rng:
                    raise ValueError(f"option method={v!r} is not one of {', '.join(rng)}")
            else:
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise ValueError(f"option {k} must be a number; got {v!r}")
                if not rng[0] <= v <= rng[1]:
                    raise ValueError(f"option {k}={v!r} is outside [{rng[0]}, {rng[1]}]")
                v = int(v) if k == "grid" else float(v)
            out[k] = v
        unknown = sorted(set(options) - set(self.OPTIONS))
        if unknown:
            raise ValueError(f"unknown caustics option(s) {', '.join(unknown)}; known: {', '.join(self.OPTIONS)}")
        return out

    def build(self, options):
        """The :class:`WaterCaustics` for ``options``."""
        from ..caustics import WaterCaustics, WaterSurface
        from ..scene import Light
        b = self.base
        s = self.surface
        w = np.array(s.waves, copy=True)
        w[:, 0] *= options["wave_height"]
        surf = WaterSurface.__new__(WaterSurface)
        surf.waves = w
        surf.waves.setflags(write=False)
        el, az = math.radians(options["sun_elevation"]), math.radians(options["sun_azimuth"])
        d = (-math.cos(el) * math.cos(az), -math.sin(el), -math.cos(el) * math.sin(az))
        depth = max(options["depth"], surf.max_height() * 1.01 + 1e-6)
        return WaterCaustics(surf, depth, light=Light(direction=d, color=b.light.color), grid=options["grid"],
                             ior=b.ior, sigma=b.sigma, method=options["method"], size=b.size,
                             center=tuple(b.center), area=b.area, photons=b.photons)

    def plan(self, options):
        return _CausticsPlan(self.build(options), options)

    def render(self, renderer, width, height, options, plan=None):
        wc = plan.caustics if plan is not None else self.build(options)
        img = wc.render(width, height, time=options["time"])
        return img * np.float32(2.0 ** options["exposure"])

    def default(self, name):
        d = self.OPTIONS[name][0]
        return self.base.depth if name == "depth" and d is None else d

    def option_names(self):
        return list(self.OPTIONS)

    def controls(self, options, plan=None):
        out = []
        for k, (default, rng, doc) in self.OPTIONS.items():
            v = options[k]
            if k == "method":
                out.append(C.Control(f"option:{k}", k, "choice", v, rng, doc=doc))
            elif k == "grid":
                out.append(C.Control(f"option:{k}", k, "steps", v, (16, 32, 64, 128, 256, 512), doc=doc,
                                     disabled="the photon reference has no grid" if options["method"] == "photons"
                                     else None))
            else:
                out.append(C.Control(f"option:{k}", k, "float", v, (), rng[0], rng[1], None, doc=doc))
        return out

    def describe(self, plan):
        return plan.names()

    def state(self):
        return {}


class _CausticsPlan:
    def __init__(self, caustics, options):
        self.caustics = caustics
        self.options = options
        self.notes = []
        try:
            self.passes = list(caustics.plan())
        except Exception:  # noqa: BLE001 - a description only
            self.passes = []

    def names(self):
        out = []
        for p in self.passes:
            out.append(getattr(p, "name", None) or (p.get("name") if isinstance(p, dict) else str(p)))
        return out or [f"caustics[{self.caustics.method}]"]

    def explain(self):
        return "\n".join(self.names())


def source_for(obj):
    """The live source of ``obj`` (a Scene, a WaterCaustics, or a source already)."""
    if hasattr(obj, "render") and hasattr(obj, "controls") and hasattr(obj, "signature"):
        return obj
    from ..caustics import WaterCaustics
    if isinstance(obj, WaterCaustics):
        return CausticsSource(obj)
    return SceneSource(obj)
