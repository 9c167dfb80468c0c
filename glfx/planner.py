"""From a scene and options to the passes that will run.

Effects declare what they need: a render option each rung of their ladder is chosen by, the
defines they add to an object's surface program, and the passes they must run before it.
``plan()`` asks every registered effect about every object, so a scene pays only for what its
materials call for, and a new effect adds passes by registering itself (in a module under
``glfx/passes/``), never by editing the renderer.
"""
from __future__ import annotations

import importlib
import math
import pkgutil
from dataclasses import dataclass, field

# ----------------------------------------------------------------------------- options


@dataclass(frozen=True)
class Option:
    """A render option: one rung of an accuracy ladder."""
    name: str
    default: object
    choices: tuple | None = None     # allowed values, or None for a numeric range
    low: float | None = None
    high: float | None = None
    kind: type = str
    doc: str = ""

    def check(self, value):
        if self.choices is not None:
            if value not in self.choices:
                raise ValueError(f"option {self.name}={value!r} is not one of {', '.join(map(repr, self.choices))}"
                                 f" ({self.doc})")
            return value
        what = "an integer" if self.kind is int else f"a {self.kind.__name__}"
        if isinstance(value, bool):   # int(True) == 1 would slip through the range check
            raise ValueError(f"option {self.name} must be {what}, not a bool; got {value!r}")
        if isinstance(value, str) and self.kind is not str:
            raise ValueError(f"option {self.name} must be {what}, not a string; got {value!r}")
        try:
            v = self.kind(value)
        except (TypeError, ValueError, OverflowError):   # int(inf) overflows, int(nan) is a ValueError
            raise ValueError(f"option {self.name} must be {'a finite number' if self.kind is float else what} "
                             f"in [{self.low}, {self.high}]; got {value!r}") from None
        if self.kind is int and v != value:
            raise ValueError(f"option {self.name} must be an integer; got {value!r}")
        if self.kind is float and not math.isfinite(v):
            raise ValueError(f"option {self.name} must be a finite number; got {value!r}")
        if (self.low is not None and v < self.low) or (self.high is not None and v > self.high):
            raise ValueError(f"option {self.name}={value!r} is outside [{self.low}, {self.high}] ({self.doc})")
        return v


OPTIONS: dict[str, Option] = {}


def register_option(opt: Option) -> Option:
    OPTIONS[opt.name] = opt
    return opt


for _o in (
    Option("envmap", "latlong", ("latlong", "cube", "sphere", "procedural"),
           doc="how the environment is looked up; 'procedural' evaluates a procedural environment exactly"),
    Option("envmap_size", 512, low=4, high=8192, kind=int, doc="lat-long height / sphere size when a map is baked"),
    Option("cube_size", 256, low=2, high=4096, kind=int, doc="cube face size in texels"),
    Option("dynamic_cube", "auto", ("auto", "on", "off"),
           doc="render a cube map from each glass or mirror object's centre "
               "('auto': when the scene has other objects for it to see)"),
    Option("shading", "fragment", ("fragment", "vertex"),
           doc="where glass computes reflection and refraction (opaque materials always shade per fragment)"),
    Option("fresnel", "exact", ("exact", "schlick"), doc="Fresnel reflectance formula"),
    Option("refraction", "single", ("single", "wyman", "two-interface", "davis-wyman", "traced"),
           doc="how many interfaces the refracted ray crosses and how"),
    Option("dispersion", "rgb", ("none", "rgb", "spectral"), doc="how a dispersive glass spreads colours"),
    Option("wavelengths", 16, low=1, high=256, kind=int, doc="samples for dispersion='spectral'"),
    Option("thickness", "auto", ("auto", "two-pass", "peel", "additive", "kbuffer"),
           doc="how the distance travelled inside an absorbing object is found"),
    Option("peel_layers", 4, low=1, high=32, kind=int, doc="layers kept by thickness='peel' (one pass each) and 'kbuffer' (its k)"),
    Option("march_steps", 32, low=1, high=1024, kind=int, doc="linear steps of the image-space ray march"),
    Option("tir_bounces", 2, low=0, high=16, kind=int, doc="total internal reflections followed (Davis & Wyman)"),
    Option("trace_depth", 8, low=1, high=32, kind=int, doc="bounce depth of the traced reference"),
):
    register_option(_o)


def normalise_options(options: dict) -> dict:
    """Validate ``options`` against the registered ones and fill in defaults."""
    _load_effects()
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise ValueError(f"unknown render option(s) {', '.join(unknown)}; known: {', '.join(sorted(OPTIONS))}")
    return {k: OPTIONS[k].check(options[k]) if k in options else o.default for k, o in OPTIONS.items()}


# ----------------------------------------------------------------------------- passes and effects

@dataclass
class Pass:
    """One step of a plan.

    Attributes
    ----------
    name : str
        Unique within a plan (``"surface[0]"``).
    kind : str
        Which executor runs it (see :data:`glfx.renderer.EXECUTORS`).
    reason : str
        Why the plan contains it, in words.
    object : int or None
        Index of the scene object it draws, if any.
    defines : dict
        Compile-time defines of its program.
    params : dict
        Anything else the executor needs (sizes, uniforms chosen on the CPU).
    reads, writes : tuple of str
        Names of the frame resources it uses and produces.
    """
    name: str
    kind: str
    reason: str
    object: int | None = None
    defines: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    reads: tuple = ()
    writes: tuple = ()

    def describe(self) -> str:
        d = " ".join(f"{k}={v}" if v is not True else k for k, v in sorted(self.defines.items()))
        return f"{self.name:<22} {self.reason}" + (f"\n{'':<22}   defines: {d}" if d else "")


class Effect:
    """Something a material can call for. Subclass and decorate with :func:`register_effect`.

    ``order`` sorts effects (smaller first); ``scene_passes`` run once before the objects'
    passes; ``object_passes`` run before that object's surface pass; ``defines`` go into the
    object's surface program.
    """
    name = "effect"
    order = 100

    def applies(self, scene, index, obj, opts) -> bool:  # pragma: no cover - interface
        return False

    def defines(self, scene, index, obj, opts) -> dict:
        return {}

    def params(self, scene, index, obj, opts) -> dict:
        return {}

    def object_passes(self, scene, index, obj, opts) -> list:
        return []

    def scene_passes(self, scene, opts) -> list:
        return []

    def applies_to_scene(self, scene, opts) -> bool:
        return False


EFFECTS: list[Effect] = []


def register_effect(cls):
    """Class decorator: register an effect (instantiated once)."""
    EFFECTS.append(cls())
    EFFECTS.sort(key=lambda e: (e.order, e.name))
    return cls


_loaded = False


def _load_effects():
    """Import every module in ``glfx.passes`` so their effects and executors register."""
    global _loaded
    if _loaded:
        return
    from . import passes
    for m in sorted(pkgutil.iter_modules(passes.__path__), key=lambda m: m.name):
        importlib.import_module(f"{passes.__name__}.{m.name}")
    _loaded = True


# ----------------------------------------------------------------------------- the plan

@dataclass
class Plan:
    """The passes that will run for a scene and options, in order."""
    passes: list
    options: dict
    scene: object = None
    notes: list = field(default_factory=list)

    @property
    def kinds(self) -> list:
        return [p.kind for p in self.passes]

    def names(self) -> list:
        return [p.name for p in self.passes]

    def find(self, kind: str) -> list:
        return [p for p in self.passes if p.kind == kind]

    def explain(self) -> str:
        """The plan in words: each pass and why it runs."""
        s = self.scene
        head = [f"{len(self.passes)} pass(es) for a scene with {len(s.objects)} object(s) "
                f"and a {s.environment.kind} environment"]
        changed = {k: v for k, v in self.options.items() if v != OPTIONS[k].default}
        head.append("options: " + (", ".join(f"{k}={v!r}" for k, v in changed.items()) or "all defaults"))
        body = [f"{i + 1:>2}. {p.describe()}" for i, p in enumerate(self.passes)]
        return "\n".join(head + body + [f"note: {n}" for n in self.notes])

    def __str__(self):
        return self.explain()


def plan(scene, **options) -> Plan:
    """Derive the passes and defines a render of ``scene`` with ``options`` needs.

    Returns
    -------
    Plan
        ``plan.passes`` in execution order. :func:`glfx.render` runs exactly these.
    """
    from .scene import Scene
    if not isinstance(scene, Scene):
        raise TypeError(f"plan() needs a glfx.Scene; got {type(scene).__name__}")
    opts = _Tracked(normalise_options(options))
    passes: list[Pass] = []
    for eff in EFFECTS:
        if eff.applies_to_scene(scene, opts):
            passes += eff.scene_passes(scene, opts)
    for i, obj in enumerate(scene.objects):
        defines, params, pre = {}, {}, []
        for eff in EFFECTS:
            if eff.applies(scene, i, obj, opts):
                defines.update(eff.defines(scene, i, obj, opts))
                new = eff.params(scene, i, obj, opts)
                textures = {**params.get("textures", {}), **new.get("textures", {})}
                params.update(new)
                if textures:  # several effects may each bind a texture
                    params["textures"] = textures
                pre += eff.object_passes(scene, i, obj, opts)
        passes += pre
        defines = {k: v for k, v in defines.items() if v is not None and v is not False}  # False/None: withdrawn
        passes.append(Pass(f"surface[{i}]", "surface",
                           f"shade object {i} ({obj.name or type(obj.material).__name__}) "
                           f"as {obj.material.kind}",
                           object=i, defines=defines, params=params,
                           reads=tuple(sorted({r for p in pre for r in p.writes} | {"env"})), writes=("color",)))
    names = [p.name for p in passes]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise RuntimeError(f"plan has duplicate pass names {sorted(dup)}: two effects added the same pass")
    unused = [k for k in options if k not in opts.read]
    notes = [f"option {k}={options[k]!r} changes nothing here: nothing in this scene calls for it"
             for k in unused]
    return Plan(passes, dict(opts), scene, notes)


class _Tracked(dict):
    """Options that remember which of them the effects read, so a plan can say which options
    the scene gives no work to (``refraction`` for a mirror, ``thickness`` for clear glass)."""

    def __init__(self, *a):
        super().__init__(*a)
        self.read = set()

    def __getitem__(self, k):
        self.read.add(k)
        return super().__getitem__(k)

    def get(self, k, default=None):
        self.read.add(k)
        return super().get(k, default)
