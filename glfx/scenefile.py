"""Scene files: TOML that mirrors the Python API, for ``glfx render`` and ``glfx plan``.

::

    # a glass sphere in the studio
    [camera]
    eye = [0, 0, 4]            # world units
    target = [0, 0, 0]
    up = [0, 1, 0]
    fov_y = 40                 # degrees, vertical

    [environment]
    procedural = "studio"      # or: latlong = "maps/sky.hdr" | cube = "faces.npy" | sphere = "ball.png"

    [[objects]]
    name = "ball"
    mesh = "sphere"            # a built-in mesh (sphere, box, torus, wine_glass, prism) or a file
    mesh_params = { radius = 1.0 }
    transform = { translate = [0, 0, 0], rotate = [0, 30, 0], scale = 1.0 }   # or { matrix = [[...], ...] }
    material = { type = "glass", ior = 1.5, absorption_color = "#ffb070", absorption_depth = 0.5 }
    inside = 0                 # optional: index of an earlier object whose medium surrounds this one

    # water: material = { type = "water", surface = { pool = 1.0 }, sigma = [0.34, 0.057, 0.0092] }
    #        (surface: { pool = SIZE, scale = 1.0 } or { waves = [[A, k_x, k_z, omega, phase], ...] })

    [[lights]]                 # only effects lit by a light read them (caustics, subsurface)
    direction = [0, -1, 0]     # the way the light travels
    color = [1, 1, 1]

    [options]                  # render options: rungs of the accuracy ladders
    fresnel = "exact"

Paths (mesh and map files) are relative to the TOML file. ``rotate`` is in degrees about X,
then Y, then Z (world axes); the transform is ``translate * Rz * Ry * Rx * scale``. Every
error names the file and the key.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

TRANSLUCENT_KEYS = ("albedo", "sigma_a", "sigma_s", "g", "ior", "wrap", "scatter_color", "scatter_width",
                    "distortion", "power", "scale", "ambient")
MATERIAL_KEYS = {"glass": {"ior", "absorption_color", "absorption_depth", "abbe", "name"},
                 "mirror": {"color"}, "diffuse": {"color", "checker", "checker_size"},
                 "translucent": set(TRANSLUCENT_KEYS) | {"name"},
                 "water": {"surface", "ior", "sigma", "time", "sun_radius", "halo_radius", "max_ratio", "name"}}
ENV_KINDS = ("procedural", "latlong", "cube", "sphere")


class SceneFileError(ValueError):
    """A scene file is malformed; the message names the file and the key."""


class _Where:
    """Builds error messages that name the file and key."""

    def __init__(self, path):
        self.path = path

    def fail(self, key, msg):
        raise SceneFileError(f"{self.path}: {key}: {msg}")

    def table(self, data, key, allowed, required=()):
        if not isinstance(data, dict):
            self.fail(key, f"must be a table, got {type(data).__name__}")
        unknown = sorted(set(data) - set(allowed))
        if unknown:
            self.fail(key, f"unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(allowed))}")
        missing = [k for k in required if k not in data]
        if missing:
            self.fail(key, f"missing required key(s) {', '.join(missing)}")
        return data

    def call(self, key, fn, *args, **kwargs):
        """Run a glfx constructor, re-raising its ValueError/TypeError with the key named."""
        try:
            return fn(*args, **kwargs)
        except (ValueError, TypeError, FileNotFoundError) as e:
            self.fail(key, str(e))


# ----------------------------------------------------------------------------- loading

def load_scene(path):
    """Read a TOML scene file.

    Parameters
    ----------
    path : str or Path
        The ``.toml`` file.

    Returns
    -------
    (Scene, dict)
        The scene and its ``[options]`` (validated against the registered render options).

    Raises
    ------
    SceneFileError
        A ValueError naming the file and key of the first problem.
    FileNotFoundError
        If ``path`` does not exist.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no scene file {path}")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as e:
        raise SceneFileError(f"{path}: not valid TOML: {e}") from None
    return scene_from_dict(data, base=path.parent, where=str(path))


def scene_from_dict(data: dict, base=".", where="<scene>"):
    """Build ``(Scene, options)`` from the parsed TOML ``data``; relative paths start at ``base``."""
    from .planner import normalise_options
    from .scene import Scene
    w = _Where(where)
    w.table(data, "top level", {"camera", "environment", "objects", "lights", "options"})
    base = Path(base)
    camera = _camera(w, data.get("camera", {}))
    env = _environment(w, data.get("environment", {"procedural": "studio"}), base)
    objs = data.get("objects", [])
    if not isinstance(objs, list):
        w.fail("objects", "must be an array of tables ([[objects]])")
    objects = []
    for i, o in enumerate(objs):
        objects.append(_object(w, f"objects[{i}]", o, base, objects))
    lights = data.get("lights", [])
    if not isinstance(lights, list):
        w.fail("lights", "must be an array of tables ([[lights]])")
    lights = [_light(w, f"lights[{i}]", li) for i, li in enumerate(lights)]
    options = w.table(data.get("options", {}), "options", _option_names())
    w.call("options", normalise_options, dict(options))
    return w.call("scene", Scene, camera=camera, environment=env, objects=objects, lights=lights), dict(options)


def _light(w, key, li):
    from .scene import Light
    w.table(li, key, {"direction", "color"})
    return w.call(key, Light, **{k: tuple(v) if isinstance(v, list) else v for k, v in li.items()})


def _option_names():
    from .planner import OPTIONS, normalise_options
    normalise_options({})  # registers the effects' options
    return set(OPTIONS)


def _camera(w, c):
    from .scene import Camera
    w.table(c, "camera", {"eye", "target", "up", "fov_y"})
    return w.call("camera", Camera, **c)


def _environment(w, e, base):
    from .scene import Environment
    w.table(e, "environment", set(ENV_KINDS))
    if len(e) != 1:
        w.fail("environment", f"give exactly one of {', '.join(ENV_KINDS)}; got {sorted(e) or 'none'}")
    (kind, value), = e.items()
    key = f"environment.{kind}"
    if not isinstance(value, str):
        w.fail(key, f"must be a string (a procedural name or a file path), got {value!r}")
    if kind == "procedural":
        return w.call(key, Environment.procedural, value)
    p = _resolve(w, key, value, base)
    if p.suffix.lower() == ".npy":
        from .imageio import read_npy
        return w.call(key, getattr(Environment, kind), w.call(key, read_npy, p, "environment map"), name=p.stem)
    return w.call(key, Environment.load, p, kind)


def _resolve(w, key, value, base):
    p = Path(value).expanduser()
    p = p if p.is_absolute() else base / p
    if not p.is_file():
        w.fail(key, f"no file {p}")
    return p


def _object(w, key, o, base, earlier=()):
    from .scene import Object
    w.table(o, key, {"name", "mesh", "mesh_params", "transform", "material", "inside"}, required=("mesh", "material"))
    m = _mesh(w, key, o["mesh"], o.get("mesh_params", {}), base)
    mat = _material(w, f"{key}.material", o["material"])
    t = _transform(w, f"{key}.transform", o.get("transform", {}))
    inside = o.get("inside")
    if inside is not None:
        if isinstance(inside, bool) or not isinstance(inside, int) or not 0 <= inside < len(earlier):
            w.fail(f"{key}.inside", f"must be the index of an earlier object (0 to {len(earlier) - 1}); got {inside!r}")
        inside = earlier[inside]
    return w.call(key, Object, m, mat, t, name=str(o.get("name", "")), inside=inside)


def _mesh(w, key, name, params, base):
    from . import meshes, scenes
    w.table(params, f"{key}.mesh_params", set(params))
    if not isinstance(name, str):
        w.fail(f"{key}.mesh", f"must be a built-in mesh name {meshes.BUILTIN_NAMES} or a file path")
    if name in meshes.BUILTIN_NAMES and not (base / name).exists():
        return w.call(f"{key}.mesh", scenes.mesh, name, **params)
    if params:
        w.fail(f"{key}.mesh_params", f"apply only to built-in meshes {meshes.BUILTIN_NAMES}")
    p = Path(name).expanduser()
    p = p if p.is_absolute() else base / p
    if not p.is_file():
        w.fail(f"{key}.mesh", f"{name!r} is neither a built-in mesh {meshes.BUILTIN_NAMES} nor a file ({p})")
    m = w.call(f"{key}.mesh", meshes.load, p)
    m.metadata["glfx_mesh"] = {"path": str(p)}
    return m


def _material(w, key, m):
    from .materials import Diffuse, Glass, Mirror
    from .materials import Translucent
    if isinstance(m, str):
        m = {"type": m}
    if not isinstance(m, dict) or "type" not in m:
        w.fail(key, 'must be a table with a type, e.g. { type = "glass", ior = 1.5 }')
    typ = m["type"]
    if typ not in MATERIAL_KEYS:
        w.fail(f"{key}.type", f"unknown material {typ!r}; known: {', '.join(MATERIAL_KEYS)}")
    args = {k: v for k, v in m.items() if k != "type"}
    w.table(args, key, MATERIAL_KEYS[typ])
    for k, v in args.items():
        if isinstance(v, list):
            args[k] = tuple(v)
    if typ == "water":
        from .caustics import Water
        args["surface"] = _surface(w, f"{key}.surface", m.get("surface"))
        return w.call(key, Water, **args)
    cls = {"glass": Glass, "mirror": Mirror, "diffuse": Diffuse, "translucent": Translucent}[typ]
    return w.call(key, cls, **args)


def _surface(w, key, v):
    from .caustics import WaterSurface
    if not isinstance(v, dict):
        w.fail(key, "must be a table: { pool = 1.0 } or { waves = [[A, k_x, k_z, omega, phase], ...] }")
    if "pool" in v:
        w.table(v, key, {"pool", "scale"})
        return w.call(key, WaterSurface.pool, v["pool"], v.get("scale", 1.0))
    w.table(v, key, {"waves"}, required=("waves",))
    return w.call(key, WaterSurface.from_waves, v["waves"])


def _matrix(w, key, v, shape):
    try:
        a = np.asarray(v, np.float64)
    except (TypeError, ValueError):
        w.fail(key, f"must be numbers of shape {shape}")
    if a.shape != shape and not (shape == (3,) and a.shape == ()):
        w.fail(key, f"must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        w.fail(key, "must be finite")
    return a


def _transform(w, key, t):
    w.table(t, key, {"translate", "rotate", "scale", "matrix"})
    if "matrix" in t:
        if len(t) > 1:
            w.fail(key, "give either matrix or translate/rotate/scale, not both")
        return _matrix(w, f"{key}.matrix", t["matrix"], (4, 4))
    s = np.broadcast_to(_matrix(w, f"{key}.scale", t.get("scale", 1.0), (3,)), (3,))
    rx, ry, rz = np.radians(_matrix(w, f"{key}.rotate", t.get("rotate", [0, 0, 0]), (3,)))
    m = np.eye(4)
    m[:3, :3] = _rot(2, rz) @ _rot(1, ry) @ _rot(0, rx) @ np.diag(s)
    m[:3, 3] = _matrix(w, f"{key}.translate", t.get("translate", [0, 0, 0]), (3,))
    return m


def _rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


# ----------------------------------------------------------------------------- saving

def save_scene(scene, path, options=None):
    """Write ``scene`` (and render ``options``) as a TOML scene file that :func:`load_scene` reads back.

    Built-in meshes made by :func:`glfx.scenes.mesh` are written by name; other meshes as PLY
    files beside the TOML; environment maps as ``.npy`` beside it.

    Parameters
    ----------
    scene : Scene
    path : str or Path
        The ``.toml`` file to write.
    options : dict, optional
        Render options for the ``[options]`` table.

    Returns
    -------
    Path
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    cam = scene.camera
    doc = {"camera": {"eye": list(cam.eye), "target": list(cam.target), "up": list(cam.up), "fov_y": cam.fov_y},
           "environment": _env_entry(scene.environment, path),
           "objects": [_object_entry(o, i, path, scene.objects) for i, o in enumerate(scene.objects)]}
    if scene.lights:
        doc["lights"] = [{"direction": list(li.direction), "color": list(li.color)} for li in scene.lights]
    if options:
        doc["options"] = dict(options)
    path.write_text(dumps(doc))
    return path


def _env_entry(env, path):
    if env.kind == "procedural":
        return {"procedural": env.name}
    f = path.with_name(f"{path.stem}_env.npy")
    np.save(f, env.data)
    return {env.kind: f.name}


def _object_entry(o, i, path, objects=()):
    src = o.mesh.metadata.get("glfx_mesh", {})
    e = {"name": o.name} if o.name else {}
    if o.inside is not None:
        e["inside"] = next(k for k, x in enumerate(objects) if x is o.inside)
    if "name" in src:
        e["mesh"] = src["name"]
        params = {k: v for k, v in src.items() if k != "name"}
        if params:
            e["mesh_params"] = params
    else:
        f = path.with_name(f"{path.stem}_object{i}.ply")
        o.mesh.export(f)
        e["mesh"] = f.name
    e["transform"] = {"matrix": o.transform.tolist()}
    e["material"] = _material_entry(o.material)
    return e


def _material_entry(m):
    from .caustics import Water
    from .materials import Glass
    from .materials import Translucent
    if isinstance(m, Water):
        return {"type": "water", "name": m.name, "surface": {"waves": m.surface.waves.tolist()}, "ior": m.ior,
                "sigma": [float(x) for x in m.water_sigma], "time": m.time, "sun_radius": m.sun_radius,
                "halo_radius": m.halo_radius, "max_ratio": m.max_ratio}
    if isinstance(m, Translucent):
        d = {"type": "translucent", "name": m.name}
        for k in TRANSLUCENT_KEYS:
            v = getattr(m, k)
            d[k] = [float(x) for x in v] if isinstance(v, (tuple, list, np.ndarray)) else float(v)
        return d
    if isinstance(m, Glass):
        d = {"type": "glass", "ior": list(m.ior) if isinstance(m.ior, tuple) else m.ior}
        if m.abbe is not None:
            d["abbe"] = m.abbe
        if m.absorption_color is not None:
            d["absorption_color"] = list(m.absorption_color)
            d["absorption_depth"] = m.absorption_depth
        return d
    d = {"type": m.kind, "color": list(m.color)}
    if getattr(m, "checker", None) is not None:
        d.update(checker=list(m.checker), checker_size=m.checker_size)
    return d


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v)) if math.isfinite(v) else ("nan" if math.isnan(v) else ("inf" if v > 0 else "-inf"))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def dumps(doc: dict) -> str:
    """TOML text of a scene document: top-level tables and arrays of tables, inline values below."""
    out = []
    for key, val in doc.items():
        rows = val if isinstance(val, list) else [val]
        for row in rows:
            out.append(f"[[{key}]]" if isinstance(val, list) else f"[{key}]")
            out += [f"{k} = {_value(v)}" for k, v in row.items()]
            out.append("")
    return "\n".join(out)


def resolve(spec: str):
    """``(scene, options, label)`` from a TOML scene file, a glTF 2.0 file (``.gltf``/``.glb``,
    :func:`glfx.gltf.load`) or a built-in scene name.

    Raises
    ------
    ValueError
        When ``spec`` is neither a readable scene file nor a built-in scene (the message lists them).
    """
    from . import scenes
    p = Path(spec)
    if p.suffix.lower() in (".gltf", ".glb"):
        from . import gltf
        if not p.is_file():
            raise ValueError(f"no glTF file {str(p)!r}")
        return gltf.load(p), {}, str(p)
    if p.suffix.lower() == ".toml" or p.is_file():
        scene, options = load_scene(p)
        return scene, options, str(p)
    if spec in scenes.BUILTINS:
        return scenes.builtin(spec), dict(scenes.DEMO_OPTIONS.get(spec, {})), f"built-in scene {spec!r}"
    raise ValueError(f"{spec!r} is neither a scene file (.toml) nor a built-in scene "
                     f"({', '.join(scenes.names())})")
