"""From a scene and options to the passes that will run.

Effects declare what they need: the render options each rung of their ladder is chosen by
(declared once, with the effect), the defines they add to an object's surface program, the
passes they must run before it, and how they look from another object's dynamic cube map.
``plan()`` asks every registered effect about every object, so a scene pays only for what its
materials call for, and a new effect adds passes by registering itself (in a module under
``glfx/passes/``, one per slide), never by editing the planner or the renderer.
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
        what = "an integer" if self.kind is int else "a number" if self.kind is float else f"a {self.kind.__name__}"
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


class _Options(dict):
    """The registered options, by name; reading it first imports every effect module, since each
    effect declares its own options (:attr:`Effect.options`)."""

    def _loaded(self):
        _load_effects()
        return self

    def __getitem__(self, k):
        return dict.__getitem__(self._loaded(), k)

    def __iter__(self):
        return dict.__iter__(self._loaded())

    def __len__(self):
        return dict.__len__(self._loaded())

    def __contains__(self, k):
        return dict.__contains__(self._loaded(), k)

    def get(self, k, default=None):
        return dict.get(self._loaded(), k, default)

    def keys(self):
        return dict.keys(self._loaded())

    def values(self):
        return dict.values(self._loaded())

    def items(self):
        return dict.items(self._loaded())


OPTIONS: dict[str, Option] = _Options()
"""Every render option, declared by the effect it belongs to (name -> :class:`Option`)."""

OWNERS: dict[str, str] = {}
"""Option name -> the name of the effect that declares it."""


def register_option(opt: Option, owner: str = "") -> Option:
    """Register ``opt`` once: a second declaration of the same name is an error."""
    if dict.__contains__(OPTIONS, opt.name):
        raise RuntimeError(f"option {opt.name!r} is declared twice: by {OWNERS.get(opt.name) or 'glfx'} "
                           f"and by {owner or 'glfx'}")
    dict.__setitem__(OPTIONS, opt.name, opt)
    OWNERS[opt.name] = owner
    return opt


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
        out = f"{self.name:<22} {self.reason}" + (f"\n{'':<22}   defines: {d}" if d else "")
        for q in self.params.get("faces", ()):          # a dynamic cube map's planned face passes
            qd = " ".join(f"{k}={v}" if v is not True else k for k, v in sorted(q.defines.items()))
            out += f"\n{'':<22}   draws {q.name}" + (f": {qd}" if qd else "")
        return out


@dataclass
class ObjectPart:
    """What one effect adds for one object: defines and params of its surface pass, and the
    passes that must run before it."""
    defines: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    passes: list = field(default_factory=list)


class Effect:
    """Something a scene can call for. Subclass and decorate with :func:`register_effect`.

    Attributes and methods a subclass defines (all optional but ``applies``):

    ``name``, ``order``
        Its name in plans and errors; effects run in ``order`` (smaller first).
    ``options``
        The render options the effect reads, declared here and nowhere else (:class:`Option`);
        registering the effect registers them.
    ``applies(scene, index, obj, opts)``
        Whether object ``index`` needs it. Then ``plan_object`` (by default: ``defines``,
        ``params`` and ``object_passes``) says what it adds to that object; an effect whose
        choices depend on each other (a mode resolved from the mesh) overrides ``plan_object``
        to work them out once.
    ``applies_to_scene(scene, opts)``, ``scene_passes(scene, opts)``
        Passes that run once, before every object's.
    ``in_cube(scene, index, obj, opts)``
        How the effect looks when its object is drawn into another object's dynamic cube map,
        where the main camera's screen-space resources do not exist: ``True`` (as in the camera
        view), ``False`` (left out) or a dict of option values that replace the camera view's
        there (a cheaper rung). The planner plans that view (:func:`plan_object` with
        ``cube=True``); nothing is rewritten while rendering.
    """
    name = "effect"
    order = 100
    options: tuple = ()

    def applies(self, scene, index, obj, opts) -> bool:  # pragma: no cover - interface
        return False

    def defines(self, scene, index, obj, opts) -> dict:
        return {}

    def params(self, scene, index, obj, opts) -> dict:
        return {}

    def object_passes(self, scene, index, obj, opts) -> list:
        return []

    def plan_object(self, scene, index, obj, opts) -> ObjectPart:
        return ObjectPart(self.defines(scene, index, obj, opts), self.params(scene, index, obj, opts),
                          self.object_passes(scene, index, obj, opts))

    def scene_passes(self, scene, opts) -> list:
        return []

    def applies_to_scene(self, scene, opts) -> bool:
        return False

    def in_cube(self, scene, index, obj, opts):
        return True


EFFECTS: list[Effect] = []


def register_effect(cls):
    """Class decorator: register an effect (instantiated once) and the options it declares."""
    for opt in cls.options:
        register_option(opt, owner=cls.name)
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

    def with_passes(self, passes) -> "Plan":
        """The same plan (scene, options, notes) running ``passes`` instead: how a probe or a
        named reference takes the place of some passes (:meth:`glfx.renderer.Renderer.run`)."""
        return Plan(list(passes), self.options, self.scene, list(self.notes))

    def explain(self) -> str:
        """The plan in words: each pass and why it runs."""
        s = self.scene
        head = [f"{len(self.passes)} pass(es) for a scene with {len(s.objects)} object(s) "
                f"and a {s.environment.kind} environment"]
        changed = {k: v for k, v in self.options.items() if v != OPTIONS[k].default}
        head.append("options: " + (", ".join(f"{k}={_plain(v)!r}" for k, v in changed.items()) or "all defaults"))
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
    from . import visibility
    hidden = []
    for i in range(len(scene.objects)):
        if not visibility.camera_sees(scene, i):
            hidden.append(i)        # its surface would be drawn behind the box: it costs nothing here
            continue
        pre, surface = plan_object(scene, i, opts)
        passes += pre + [surface]
    passes = _dedupe(passes)
    unused = [k for k in options if k not in opts.read]
    notes = [f"option {k}={_plain(options[k])!r} changes nothing here: {_unused_reason(k, scene, opts)}"
             for k in unused]
    notes += [f"{visibility.label(scene, i)} is not drawn: the camera cannot see it "
              f"({visibility.label(scene, visibility.hidden_by(scene, 'camera', i))}, an opaque box, hides it)"
              for i in hidden]
    for eff in EFFECTS:      # an effect may explain what an option costs (samples=N)
        notes += getattr(eff, "plan_notes", lambda scene, opts: [])(scene, opts)
    return Plan(passes, dict(opts), scene, notes)


def _plain(v):
    """A numpy scalar as the Python number it holds (messages print 0.5, not np.float64(0.5))."""
    return v.item() if hasattr(v, "item") and getattr(v, "ndim", None) == 0 else v


def _unused_reason(option, scene, opts) -> str:
    """Why ``option`` gives this scene no work: an effect's own ``unused_reason(option, scene,
    opts)`` when one explains it, else that nothing in the scene calls for it."""
    for eff in EFFECTS:
        why = getattr(eff, "unused_reason", lambda *a: None)(option, scene, opts)
        if why:
            return why
    return "nothing in this scene calls for it"


def plan_object(scene, index: int, opts, *, cube: bool = False) -> tuple:
    """``(passes before it, surface pass)`` of object ``index``.

    Parameters
    ----------
    scene : Scene
    index : int
    opts : dict
        Normalised options (:func:`normalise_options`).
    cube : bool, default False
        Plan the object as another object's dynamic cube map sees it: every effect's
        :meth:`Effect.in_cube` declaration applies (effects left out, cheaper option values).
    """
    obj = scene.objects[index]
    if cube:
        opts = _cube_options(scene, index, obj, opts)
    defines, params, pre = {}, {}, []
    for eff in EFFECTS:
        if not eff.applies(scene, index, obj, opts) or (cube and eff.in_cube(scene, index, obj, opts) is False):
            continue
        part = eff.plan_object(scene, index, obj, opts)
        defines.update(part.defines)
        textures = {**params.get("textures", {}), **part.params.get("textures", {})}
        params.update(part.params)
        if textures:  # several effects may each bind a texture
            params["textures"] = textures
        pre += part.passes
    defines = {k: v for k, v in defines.items() if v is not None and v is not False}  # False/None: withdrawn
    name = f"surface[{index}]" + ("@cube" if cube else "")
    view = " as a dynamic cube map sees it" if cube else ""
    nearest = [w for k, w in (("cull_back", "back faces culled"), ("depth_prepass", "a depth pre-pass")) if params.get(k)]
    nearest = f", its nearest fragment only ({' and '.join(nearest)}: the shader sees what is behind)" if nearest else ""
    surface = Pass(name, "surface", f"shade object {index} ({obj.name or type(obj.material).__name__}) "
                   f"as {obj.material.kind}{view}{nearest}", object=index, defines=defines, params=params,
                   reads=tuple(sorted({r for p in pre for r in p.writes} | {"env"})), writes=("color",))
    return pre, surface


def _cube_options(scene, index, obj, opts):
    overrides = {}
    for eff in EFFECTS:
        if eff.applies(scene, index, obj, opts):
            r = eff.in_cube(scene, index, obj, opts)
            if isinstance(r, dict):
                overrides.update(r)
    out = _Tracked({**opts, **overrides})
    out.read = opts.read if isinstance(opts, _Tracked) else out.read
    return out


def _dedupe(passes):
    """Drop a pass planned twice (one object's pass that another object's dynamic cube map needs
    first); two different passes of one name are an error."""
    seen, out = {}, []
    for p in passes:
        q = seen.get(p.name)
        if q is None:
            seen[p.name] = p
            out.append(p)
        elif (q.kind, q.object, q.writes) != (p.kind, p.object, p.writes):
            raise RuntimeError(f"plan has two different passes named {p.name!r}: two effects added the same pass")
    return out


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
