"""Controls generated from what the planner and the scene's materials declare.

Nothing here is written per lesson: every render option in :data:`glfx.planner.OPTIONS`
becomes a control with its valid values or range and its doc, and every material becomes
controls for the parameters of its constructor (``Glass``: catalogue glass or ior, Abbe
number, absorption colour and depth; ``Translucent``: coefficients and the cheap rungs'
constants; ``Mirror``/``Diffuse``: colour). A :class:`Control` is plain data; the notebook
widget (:mod:`glfx.live.widget`) and the desktop viewer turn it into sliders.

Options the scene gives no work to are marked ``disabled`` with the planner's reason: the
plan of the current state is asked which options it never read (:func:`unused_options`).
"""
from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Control:
    """One knob.

    Attributes
    ----------
    key : str
        ``"option:refraction"`` or ``"material:0:ior"`` (object index, parameter).
    label : str
    kind : str
        ``"choice"`` (one of ``choices``), ``"int"``/``"float"`` (``low``..``high`` by ``step``),
        ``"log"`` (a float on a log scale), ``"steps"`` (one of ``choices``, ordered numbers),
        ``"color"`` (``"#rrggbb"``, sRGB as a colour picker gives it) or ``"vec3"`` (3 floats,
        log scale).
    value : object
    doc : str
    group : str
        ``"options"`` or the object's label.
    disabled : str or None
        Why the control changes nothing now, in the planner's words.
    """
    key: str
    label: str
    kind: str
    value: object
    choices: tuple = ()
    low: float | None = None
    high: float | None = None
    step: float | None = None
    doc: str = ""
    group: str = "options"
    disabled: str | None = None
    extra: dict = field(default_factory=dict)


# ----------------------------------------------------------------------------- render options

def _steps(low, high, default):
    """Powers of two from ``low`` to ``high`` (both included) and the default, sorted."""
    vals = {int(low), int(high), int(default)}
    v = 1
    while v <= high:
        if v >= low:
            vals.add(v)
        v *= 2
    return tuple(sorted(vals))


def option_controls(options: dict, names=None) -> list:
    """A control per registered render option (``names``: only these), valued from ``options``."""
    from ..planner import OPTIONS, _load_effects
    _load_effects()
    out = []
    for name, opt in OPTIONS.items():
        if names is not None and name not in names:
            continue
        value = options.get(name, opt.default)
        key = f"option:{name}"
        if opt.choices is not None:
            out.append(Control(key, name, "choice", value, tuple(opt.choices), doc=opt.doc))
        elif getattr(opt, "auto", False):      # "auto" or a number (trace_depth)
            out.append(Control(key, name, "choice", value, ("auto",) + _steps(opt.low, opt.high, opt.low),
                               doc=opt.doc))
        elif opt.kind is int and opt.low is not None and opt.high is not None and opt.high - opt.low > 32:
            out.append(Control(key, name, "steps", int(value), _steps(opt.low, opt.high, opt.default), opt.low,
                               opt.high, doc=opt.doc))
        elif opt.kind is int:
            out.append(Control(key, name, "int", int(value), (), opt.low, opt.high, 1, doc=opt.doc))
        else:
            out.append(Control(key, name, "float", float(value), (), opt.low, opt.high, None, doc=opt.doc))
    return out


def unused_options(plan, options: dict) -> dict:
    """``{option: reason}`` for the options the plan says change nothing for this scene.

    Uses ``plan.unused`` where the planner gives it (a dict or set of names), else the plan's
    notes, which name each unused option as ``"option NAME=..."``.
    """
    unused = getattr(plan, "unused", None)
    if isinstance(unused, dict):
        return {k: str(v) for k, v in unused.items()}
    notes = list(getattr(plan, "notes", []) or [])
    out = {}
    for name in options:
        hit = [n for n in notes if n.startswith(f"option {name}=")]
        if hit:
            out[name] = hit[0]
        elif unused is not None and name in unused:
            out[name] = f"option {name} changes nothing here: nothing in this scene calls for it"
    return out


# ----------------------------------------------------------------------------- materials

def linear_to_hex(rgb) -> str:
    """``"#rrggbb"`` (sRGB, as a colour picker shows it) of a linear colour in [0, 1]."""
    from ..optics import linear_to_srgb
    s = np.clip(linear_to_srgb(np.clip(np.asarray(rgb, np.float64), 0.0, 1.0)), 0.0, 1.0)
    return "#" + "".join(f"{int(round(float(c) * 255)):02x}" for c in s)


def material_params(material) -> dict:
    """The constructor arguments that rebuild ``material`` (``type(material)(**params)``).

    Derived defaults stay ``None`` (a ``Translucent`` albedo left to the dipole), so changing a
    coefficient re-derives them.
    """
    sig = inspect.signature(type(material).__init__)
    out = {}
    for name in list(sig.parameters)[1:]:
        if not hasattr(material, name):
            continue
        out[name] = getattr(material, name)
    kind = type(material).__name__
    if kind == "Glass":
        out["ior"] = material.glass if material.glass is not None else (
            material.ior_rgb if material.ior_rgb is not None else float(material.ior))
        out["name"] = material.name
    if kind == "Translucent":
        if np.allclose(material.albedo, material.dipole_albedo()):
            out["albedo"] = None
        if np.allclose(material.scatter_color, [0.5 * a * a for a in material.albedo]):
            out["scatter_color"] = None
    return out


def rebuild(material, **changes):
    """A new material of the same type with ``changes`` applied to its parameters."""
    params = {**material_params(material), **changes}
    return type(material)(**params)


_TRANSLUCENT = {  # parameter: (kind, low, high, label)
    "g": ("float", -0.9, 0.9, "g (phase mean cosine)"),
    "ior": ("float", 1.0, 3.0, "ior"),
    "wrap": ("float", 0.0, 1.0, "wrap w (Green)"),
    "scatter_width": ("float", 0.02, 0.5, "scatter band width W"),
    "distortion": ("float", 0.0, 1.0, "distortion (Frostbite)"),
    "power": ("float", 0.25, 16.0, "power p (Frostbite)"),
    "scale": ("float", 0.0, 4.0, "scale (Frostbite)"),
    "ambient": ("float", 0.0, 1.0, "ambient (Frostbite)"),
}


def material_controls(index: int, obj) -> list:
    """Controls for the parameters of object ``index``'s material."""
    m = obj.material
    kind = type(m).__name__
    group = f"object {index}: {obj.name or kind} ({kind})"
    k = f"material:{index}:"
    if kind == "Glass":
        from .. import glasses
        names = ("custom",) + tuple(sorted(glasses.GLASSES))
        out = [Control(k + "glass", "glass", "choice", m.glass or "custom", names, group=group,
                       doc="a catalogue glass (dispersive, Sellmeier) or 'custom' for a number below")]
        if m.ior_rgb is not None:
            for c, label in enumerate("rgb"):
                out.append(Control(k + f"ior_{label}", f"ior ({label})", "float", float(m.ior_rgb[c]), (), 1.0, 2.5,
                                   0.001, group=group, doc="the slide's per-channel index"))
        else:
            nd = m.ior_d
            out.append(Control(k + "ior", "ior", "float", float(nd), (), 1.0, 2.5, 0.001, group=group,
                               doc="absolute index of refraction n_d (air = 1)",
                               disabled=("a catalogue glass gives its own index; choose glass 'custom' to set it"
                                         if m.glass else None)))
            out.append(Control(k + "abbe", "Abbe V_d (0: none)", "float", float(m.abbe or 0.0), (), 0.0, 90.0, 0.5,
                               group=group, doc="Abbe number: lower is more dispersive (flint ~30, crown ~60); "
                               "0 leaves the glass non-dispersive",
                               disabled=("a catalogue glass has its own dispersion" if m.glass else None)))
        col = m.absorption_color or (1.0, 1.0, 1.0)
        out.append(Control(k + "absorption_color", "colour at depth", "color", linear_to_hex(col), group=group,
                           doc="transmittance reached at the depth below (white: clear glass); "
                           "KHR_materials_volume's attenuationColor"))
        out.append(Control(k + "absorption_depth", "depth", "log", float(m.absorption_depth), (), 0.02, 20.0,
                           group=group, doc="world units at which the colour above is reached",
                           disabled=None if m.absorbs else "clear glass: pick a colour at depth first"))
        return out
    if kind == "Translucent":
        out = [Control(k + "sigma_a", "sigma_a (absorption)", "vec3", tuple(m.sigma_a), (), 1e-3, 10.0, group=group,
                       doc="absorption coefficient per channel, 1 / world unit"),
               Control(k + "sigma_s", "sigma_s (scattering)", "vec3", tuple(m.sigma_s), (), 0.05, 50.0, group=group,
                       doc="scattering coefficient per channel, 1 / world unit")]
        for name, (kd, lo, hi, label) in _TRANSLUCENT.items():
            out.append(Control(k + name, label, kd, float(getattr(m, name)), (), lo, hi, None, group=group))
        return out
    if hasattr(m, "color"):
        return [Control(k + "color", "colour", "color", linear_to_hex(m.color), group=group,
                        doc="linear reflectance / albedo, picked in sRGB")]
    return []


def apply_material_control(material, param: str, value):
    """The material with control ``param`` set to ``value`` (a new object; the old one is kept
    unchanged, so a bad value leaves the scene as it was)."""
    from ..optics import hex_to_linear
    kind = type(material).__name__
    if kind == "Glass":
        if param == "glass":
            if value == "custom":
                return rebuild(material, ior=float(material.ior_d), abbe=None)
            return rebuild(material, ior=value, abbe=None)
        if param in ("ior_r", "ior_g", "ior_b"):
            rgb = list(material.ior_rgb)
            rgb["rgb".index(param[-1])] = float(value)
            return rebuild(material, ior=tuple(rgb))
        if param == "ior":
            return rebuild(material, ior=float(value))
        if param == "abbe":
            v = float(value)
            if v > 0 and material.ior_d < 1.0:
                raise ValueError("an Abbe number needs ior >= 1")
            return rebuild(material, abbe=v if v > 0 else None)
        if param == "absorption_color":
            lin = tuple(float(c) for c in hex_to_linear(value)) if isinstance(value, str) else tuple(value)
            clear = all(c >= 1.0 - 1e-9 for c in lin)
            return rebuild(material, absorption_color=None if clear else tuple(max(c, 1e-4) for c in lin))
        if param == "absorption_depth":
            return rebuild(material, absorption_depth=float(value))
    if param == "color" and isinstance(value, str):
        value = tuple(float(c) for c in hex_to_linear(value))
    if kind == "Translucent" and param in ("sigma_a", "sigma_s"):
        value = tuple(float(v) for v in value)
    if param not in material_params(material):
        raise ValueError(f"{kind} has no parameter {param!r}")
    return rebuild(material, **{param: value})


def fmt(value) -> str:
    """A short text of a control value."""
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, tuple):
        return "(" + ", ".join(fmt(v) for v in value) + ")"
    return str(value)


def log_range(low, high):
    """``(min, max)`` exponents (base 10) of a log control."""
    return math.log10(low), math.log10(high)
