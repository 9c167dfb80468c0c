"""The bad-input battery: bad and edge inputs across the API, the CLI and scene files.

Every case is classified by what glfx does with it:

========  ==================================================================================
clear     raised one of glfx's own errors or ValueError / TypeError / FileNotFoundError whose
          message says what and why (the case's pattern); no library's exception type
correct   rendered: finite, and the object is drawn (and, where the case says so, the image
          equals a reference render of the same thing stated another way)
unclear   raised, but another type (a library's, OverflowError, ...) or a message that does not
          say what and why; or a valid input that raised
silent    no error, and a wrong result: black, NaN, the object missing, exit code 0 with a bad
          image, an image that differs from its reference
========  ==================================================================================

``tests/test_bad_input_battery.py`` requires every case to be clear (where an error is
expected) or correct (where a render is). Run this file as a script to count the four classes
against whichever glfx is importable (``PYTHONPATH=/path/to/other/checkout python
tests/bad_inputs.py``)::

    python tests/bad_inputs.py [--verbose]
"""
from __future__ import annotations

import contextlib
import io
import math
import os
import re
import sys
import tempfile
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

OK_TYPES = (ValueError, TypeError, FileNotFoundError, KeyError)
W = H = 16


@dataclass
class Case:
    """One input and what glfx should do with it."""
    id: str
    area: str                 # "api", "cli" or "scenefile"
    run: object               # fn(tmp: Path) -> Outcome-like (see below)
    expect: str               # "error" or "render"
    match: str = ""           # regex the error message must match (case-insensitive)
    types: tuple = OK_TYPES
    note: str = ""


CASES: list = []


def add(case: Case) -> Case:
    CASES.append(case)
    return case


# ----------------------------------------------------------------------------- outcomes

class Silent(Exception):
    """A result that is wrong without an error."""


def _glfx_error_types():
    try:
        from glfx.errors import GlfxError
        return (GlfxError,)
    except ImportError:  # pragma: no cover
        return ()


def classify(case: Case, tmp: Path) -> tuple[str, str]:
    """Run ``case`` in folder ``tmp``; return ``(class, detail)``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            out = case.run(tmp)
        except Silent as e:
            return ("silent", str(e))
        except AssertionError as e:
            return ("silent", f"check failed: {e}")
        except BaseException as e:  # noqa: BLE001 - anything a user would see
            if isinstance(e, KeyboardInterrupt):
                raise
            return _classify_error(case, e)
    if case.expect == "error":
        if isinstance(out, CliResult) and out.code != 0:
            return _classify_cli_error(case, out)
        return ("silent", f"no error; got {_describe(out)}")
    if isinstance(out, CliResult):
        if out.code != 0:
            return ("unclear", f"valid input failed: exit {out.code}: {out.err.strip()[-300:]}")
    return ("correct", _describe(out))


def _classify_error(case, e):
    name = f"{type(e).__module__}.{type(e).__qualname__}"
    msg = str(e)
    if isinstance(e, SystemExit):
        return ("unclear", f"SystemExit {e.code}")
    if case.expect == "render":
        return ("unclear", f"valid input raised {name}: {msg[:300]}")
    ours = isinstance(e, _glfx_error_types()) or (type(e).__module__.startswith("glfx") and isinstance(e, case.types))
    builtin = type(e).__module__ == "builtins" and isinstance(e, case.types)
    if not (ours or builtin) or isinstance(e, (OverflowError, ModuleNotFoundError)):
        return ("unclear", f"{name}: {msg[:300]}")
    if case.match and not re.search(case.match, msg, re.I | re.S):
        return ("unclear", f"{name} without what/why ({case.match!r}): {msg[:300]}")
    return ("clear", f"{name}: {msg[:200]}")


def _classify_cli_error(case, r):
    text = r.err + r.out
    if "Traceback" in text:
        return ("unclear", "traceback: " + text.strip().splitlines()[-1][:300])
    if case.match and not re.search(case.match, text, re.I | re.S):
        return ("unclear", f"exit {r.code} without what/why ({case.match!r}): {text.strip()[-300:]}")
    return ("clear", f"exit {r.code}: {text.strip()[-200:]}")


def _describe(out):
    if isinstance(out, np.ndarray):
        return f"image {out.shape} mean {float(np.nanmean(out)) if out.size else 0:.3g}"
    if isinstance(out, CliResult):
        return f"exit {out.code}"
    return type(out).__name__


# ----------------------------------------------------------------------------- render checks

def _scene(objects=(), camera=None, environment=None, lights=()):
    import glfx
    kw = {"objects": list(objects), "lights": list(lights)}
    if camera is not None:
        kw["camera"] = camera
    if environment is not None:
        kw["environment"] = environment
    return glfx.Scene(**kw)


_BACKGROUNDS: dict = {}


def drawn(scene, w=W, h=H, min_frac=0.03, **opts):
    """Render ``scene``; raise Silent unless finite, not black, and its objects change at least
    ``min_frac`` of the pixels against the same scene without objects."""
    import glfx
    img = glfx.render(scene, w, h, **opts)
    if not np.isfinite(img).all():
        raise Silent(f"{int((~np.isfinite(img)).any(-1).sum())} NaN/inf pixels")
    if not img.any():
        raise Silent("black image")
    if scene.objects:
        env_opts = {k: v for k, v in opts.items() if k in ("envmap", "envmap_size", "cube_size")}
        c, e = scene.camera, scene.environment
        key = (c.eye, c.target, c.up, c.fov_y, e.kind, e.name if e.kind == "procedural" else e.uid, w, h,
               tuple(sorted(env_opts.items())))
        bg = _BACKGROUNDS.get(key)
        if bg is None:
            bg = _BACKGROUNDS[key] = glfx.render(_scene(camera=c, environment=e), w, h, **env_opts)
        frac = float(np.mean(np.abs(img - bg).max(-1) > 1e-3))
        if frac < min_frac:
            raise Silent(f"the object is missing: only {frac:.1%} of pixels differ from the background")
    return img


def same_as(img, ref, tol=2e-3, what="the reference"):
    """Raise Silent unless ``img`` equals ``ref`` within ``tol`` (max abs, linear)."""
    if img.shape != ref.shape or not np.isfinite(img).all():
        raise Silent(f"image {img.shape} does not match {what} {ref.shape}")
    err = float(np.abs(img - ref).max())
    if err > tol:
        raise Silent(f"differs from {what} by {err:.3g} (max abs)")
    return img


# ----------------------------------------------------------------------------- CLI

@dataclass
class CliResult:
    code: int
    out: str
    err: str
    files: dict = field(default_factory=dict)


def cli(argv, cwd: Path) -> CliResult:
    """Run ``glfx ARGV`` in-process in ``cwd``; an uncaught exception propagates (unclear)."""
    from glfx.cli import main
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(argv))
            except SystemExit as e:   # argparse's usage errors
                code = e.code if isinstance(e.code, int) else 2
    finally:
        os.chdir(old)
    return CliResult(int(code or 0), out.getvalue(), err.getvalue())


def cli_image_ok(r: CliResult, path: Path, min_mean=1e-3):
    """A successful ``glfx render``/``view``: exit 0 and a non-black PNG/NPY written."""
    if r.code != 0:
        return r
    if not path.is_file():
        raise Silent(f"exit 0 but no {path.name}")
    if path.suffix == ".npy":
        img = np.load(path)
    else:
        import imageio.v3 as iio
        img = iio.imread(path).astype(np.float64) / 255.0
    if not np.isfinite(img).all() or float(np.mean(img)) < min_mean:
        raise Silent(f"exit 0 with a black or NaN image {path.name} (mean {float(np.nanmean(img)):.3g})")
    return r


# ----------------------------------------------------------------------------- builders

def _m():
    from glfx import meshes
    return meshes


def tri(v, f):
    import trimesh
    return trimesh.Trimesh(np.asarray(v, float), np.asarray(f), process=False)


def sphere_obj(material=None, transform=None, radius=1.0, subdivisions=3, **kw):
    import glfx
    return glfx.Object(_m().sphere(radius, subdivisions), material or glfx.Glass(ior=1.5), transform, **kw)


def glass_scene(material=None, **kw):
    return _scene([sphere_obj(material, **kw)])


def T(x=0.0, y=0.0, z=0.0, s=1.0):
    m = np.diag([s, s, s, 1.0])
    m[:3, 3] = (x, y, z)
    return m


def env_img(h=8, w=16, value=0.5, dtype=np.float32):
    """A lat-long map with a gradient and colour (a uniform one would hide glass: the furnace)."""
    y, x = np.mgrid[0:h, 0:w]
    a = np.stack([x / max(w - 1, 1), y / max(h - 1, 1), 0.5 + 0.5 * ((x + y) % 2)], -1) * (2 * value) + 0.05 * value
    return a.astype(dtype)


def write(tmp: Path, name: str, data) -> Path:
    p = tmp / name
    p.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(data, str):
        p.write_text(data)
    else:
        p.write_bytes(data)
    return p


def good_png_bytes():
    import imagecodecs
    return imagecodecs.png_encode((np.clip(env_img(), 0, 1) * 255).astype(np.uint8))


def good_hdr_bytes():
    import imagecodecs
    return imagecodecs.rgbe_encode(env_img())


# ============================================================================= API cases

def _call(fn, tmp):
    """``fn(tmp)`` when its first parameter is named ``tmp``, else ``fn()``."""
    code = fn.__code__
    return fn(tmp) if code.co_argcount and code.co_varnames[0] == "tmp" else fn()


def api_error(id, fn, match, types=OK_TYPES, note=""):
    add(Case(id, "api", lambda tmp: _call(fn, tmp), "error", match, types, note))


def api_render(id, fn, note=""):
    add(Case(id, "api", lambda tmp: _call(fn, tmp), "render", note=note))


def _glfx():
    import glfx
    return glfx


# ---- camera
for i, (kw, match) in enumerate([
    ({"eye": (0, 0, 0), "target": (0, 0, 0)}, "same point"),
    ({"eye": (1, 2, 3), "target": (1, 2, 3)}, "same point"),
    ({"up": (0, 0, 1)}, "parallel"),
    ({"up": (0, 0, -5)}, "parallel"),
    ({"up": (0, 0, 0)}, "zero vector"),
    ({"fov_y": 0.0}, r"fov_y.*\(0, 180\)"),
    ({"fov_y": 180.0}, r"fov_y.*\(0, 180\)"),
    ({"fov_y": -10.0}, r"fov_y.*\(0, 180\)"),
    ({"fov_y": 360.0}, r"fov_y.*\(0, 180\)"),
    ({"fov_y": float("nan")}, r"fov_y.*\(0, 180\)"),
    ({"fov_y": float("inf")}, r"fov_y.*\(0, 180\)"),
    ({"fov_y": "wide"}, r"fov_y.*number"),
    ({"fov_y": None}, r"fov_y.*number"),
    ({"eye": (0, 4)}, "eye.*3 numbers"),
    ({"eye": (0, 0, 4, 1)}, "eye.*3 numbers"),
    ({"eye": "here"}, "eye.*3 numbers"),
    ({"target": (0, float("nan"), 0)}, "target.*finite"),
    ({"eye": (0, 0, float("inf"))}, "eye.*finite"),
    ({"up": (float("nan"), 1, 0)}, "up.*finite"),
    ({"eye": (0, 0, 1e30)}, r"eye.*beyond.*float32"),
    ({"target": (1e20, 0, 0)}, r"target.*beyond.*float32"),
    ({"eye": None}, "eye.*3 numbers"),
]):
    api_error(f"camera-{i}-{'-'.join(kw)}", (lambda kw=kw: _glfx().Camera(**kw)), match)

for i, kw in enumerate([{"fov_y": 179.0, "eye": (0, 0, 1.01)}, {"fov_y": 0.5, "eye": (0, 0, 300)},
                        {"eye": (0, 0, 4), "up": (0, 1, 1e-3)},
                        {"eye": (3, 3, 3)}, {"eye": (0, 4, 0), "up": (0, 0, -1)}, {"eye": (0, -4, 0), "up": (1, 0, 0)},
                        {"eye": (0, 0, 40), "fov_y": 4.0}]):
    api_render(f"camera-valid-{i}", lambda kw=kw: drawn(_scene([sphere_obj()], camera=_glfx().Camera(**kw)),
                                                          *((32, 32) if kw.get("fov_y") == 179.0 else (W, H)),
                                                          min_frac=0.001 if kw.get("fov_y") == 179.0 else 0.03))

# ---- meshes and objects
for bad in (np.nan, np.inf, -np.inf):
    def f(bad=bad):
        m = _m().box()
        v = m.vertices.copy()
        v[3, 1] = bad
        return _glfx().Object(tri(v, m.faces), _glfx().Glass())
    api_error(f"mesh-vertex-{bad}", f, "NaN or inf")

api_error("mesh-empty", lambda: _glfx().Object(__import__("trimesh").Trimesh(), _glfx().Glass()), "empty")
api_error("mesh-not-a-mesh-array", lambda: _glfx().Object(np.zeros((3, 3)), _glfx().Glass()), "trimesh")
api_error("mesh-not-a-mesh-str", lambda: _glfx().Object("sphere", _glfx().Glass()), "trimesh")
api_error("mesh-not-a-mesh-none", lambda: _glfx().Object(None, _glfx().Glass()), "trimesh")
api_error("mesh-face-index-out-of-range", lambda: _glfx().Object(tri([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 5]]),
                                                                  _glfx().Glass()), "outside")
api_error("mesh-only-degenerate-faces", lambda: _glfx().Object(tri([[0, 0, 0], [1, 1, 1], [2, 2, 2]], [[0, 1, 2]]),
                                                                _glfx().Glass()), "zero area")
api_error("mesh-huge-vertices-1e38", lambda: _glfx().Object(tri(_m().box().vertices * 1e38, _m().box().faces),
                                                             _glfx().Glass()), r"beyond.*float32")
api_error("mesh-huge-vertices-1e20", lambda: _glfx().Object(tri(_m().box().vertices * 1e20, _m().box().faces),
                                                             _glfx().Glass()), r"beyond.*float32")
api_error("object-material-str", lambda: _glfx().Object(_m().box(), "glass"), "material must be a glfx material")
api_error("object-material-none", lambda: _glfx().Object(_m().box(), None), "material must be a glfx material")
api_error("object-material-class", lambda: _glfx().Object(_m().box(), _glfx().Glass), "material must be a glfx material")
api_error("object-transform-singular", lambda: _glfx().Object(_m().box(), _glfx().Glass(), np.diag([1.0, 0.0, 1.0, 1.0])),
          "singular")
api_error("object-transform-3x3", lambda: _glfx().Object(_m().box(), _glfx().Glass(), np.eye(3)), "finite 4x4")
api_error("object-transform-nan", lambda: _glfx().Object(_m().box(), _glfx().Glass(), np.full((4, 4), np.nan)), "finite 4x4")
api_error("object-transform-projective", lambda: _glfx().Object(
    _m().box(), _glfx().Glass(), np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5, 1.0]])), "affine")
api_error("object-transform-projective-w", lambda: _glfx().Object(_m().box(), _glfx().Glass(), np.diag([1, 1, 1, 2.0])),
          "affine")
api_error("object-transform-translate-1e38", lambda: _glfx().Object(_m().box(), _glfx().Glass(), T(1e38)),
          r"beyond.*float32")
api_error("object-transform-scale-1e30", lambda: _glfx().Object(_m().box(), _glfx().Glass(), T(s=1e30)),
          r"beyond.*float32")
api_error("object-transform-str", lambda: _glfx().Object(_m().box(), _glfx().Glass(), "identity"), "4x4")


def _edited_nan():
    obj = sphere_obj()
    obj.mesh.vertices[5] = np.nan            # edited in place after the Object was made
    return _glfx().render(_scene([obj]), W, H)


def _edited_transform():
    obj = sphere_obj()
    obj.transform = np.diag([1.0, 1.0, 1.0, 0.0])
    return _glfx().render(_scene([obj]), W, H)


def _edited_faces():
    obj = sphere_obj()
    obj.mesh.faces[0] = [0, 1, 10 ** 6]
    return _glfx().render(_scene([obj]), W, H)


api_error("object-mesh-edited-to-nan", _edited_nan, r"changed after.*NaN")
api_error("object-transform-replaced-bad", _edited_transform, r"changed after.*(affine|singular)")
api_error("object-mesh-faces-edited-out-of-range", _edited_faces, r"changed after.*outside")


def _absorbing():
    return _glfx().Glass(ior=1.5, absorption_color=(0.3, 0.6, 0.9), absorption_depth=0.5)


def _inverted_winding():
    m = _m().sphere(1.0, 3)
    bad = tri(m.vertices, m.faces[:, ::-1])
    ref = drawn(_scene([_glfx().Object(m, _absorbing())]))
    return same_as(drawn(_scene([_glfx().Object(bad, _absorbing())])), ref, what="the correctly wound sphere")


def _duplicated_faces():
    m = _m().sphere(1.0, 3)
    dup = tri(m.vertices, np.vstack([m.faces, m.faces[:200]]))
    ref = drawn(_scene([_glfx().Object(m, _absorbing())]))
    return same_as(drawn(_scene([_glfx().Object(dup, _absorbing())])), ref, what="the sphere without duplicates")


def _mixed_winding():
    m = _m().box((1.2, 1.2, 1.2))
    f = m.faces.copy()
    f[::3] = f[::3, ::-1]                    # a third of the faces turned inside out
    ref = drawn(_scene([_glfx().Object(m, _absorbing())]))
    return same_as(drawn(_scene([_glfx().Object(tri(m.vertices, f), _absorbing())])), ref, what="the consistent box")


api_render("mesh-inverted-winding-absorbing", _inverted_winding)
api_render("mesh-duplicated-faces-absorbing", _duplicated_faces)
api_render("mesh-mixed-winding-absorbing", _mixed_winding)


def _zero_area_dropped():
    m = _m().box()
    v = np.vstack([m.vertices, [[2.0, 2.0, 2.0]]])
    f = np.vstack([m.faces, [[0, 0, 1], [8, 8, 8]]])
    return drawn(_scene([_glfx().Object(tri(v, f), _glfx().Diffuse())]))


api_render("mesh-zero-area-faces-dropped", _zero_area_dropped)
api_render("mesh-open-plane", lambda: drawn(_scene([_glfx().Object(_m().plane(2.0, 0.0), _glfx().Diffuse())],
                                                   camera=_glfx().Camera(eye=(0, 3, 3)))))
api_render("mesh-single-triangle", lambda: drawn(_scene([_glfx().Object(tri([[-1, -1, 0], [1, -1, 0], [0, 1, 0]], [[0, 1, 2]]),
                                                                         _glfx().Diffuse())])))


def _scaled(s):
    """The unit glass sphere scene scaled by ``s`` (camera too): the same picture."""
    ref = drawn(_scene([sphere_obj()], camera=_glfx().Camera(eye=(0, 0, 4))))
    img = drawn(_scene([sphere_obj(transform=T(s=s))], camera=_glfx().Camera(eye=(0, 0, 4 * s))))
    return same_as(img, ref, tol=5e-3, what="the unit-scale scene")


for s in (1e-6, 1e-4, 1e-2, 1e2, 1e4, 1e6):
    api_render(f"scale-{s:g}", lambda s=s: _scaled(s))


def _tiny_mesh(s):
    import glfx
    ref = drawn(_scene([sphere_obj()], camera=glfx.Camera(eye=(0, 0, 4))))
    obj = glfx.Object(_m().sphere(s, 3), glfx.Glass(ior=1.5))
    return same_as(drawn(_scene([obj], camera=glfx.Camera(eye=(0, 0, 4 * s)))), ref, tol=5e-3, what="the unit sphere")


api_render("mesh-radius-1e-7", lambda: _tiny_mesh(1e-7))


def _near_and_far(ratio):
    """A near sphere beside one ``ratio`` times farther away: the near one is still drawn."""
    import glfx
    cam = glfx.Camera(eye=(0, 0, 4))
    near = sphere_obj(glfx.Diffuse((0.9, 0.2, 0.2)), transform=T(0, 0, 0, 0.5))
    far = sphere_obj(glfx.Diffuse((0.2, 0.9, 0.2)), transform=T(0, 0, -4 * ratio, ratio))
    alone = drawn(_scene([near], camera=cam), dynamic_cube="off")
    both = drawn(_scene([near, far], camera=cam), dynamic_cube="off")
    centre = slice(H // 2 - 2, H // 2 + 2)
    return same_as(both[centre, centre], alone[centre, centre], tol=1e-4, what="the near sphere alone")


for ratio in (1e2, 1e4, 1e6):
    api_render(f"near-object-beside-one-{ratio:g}-farther", lambda ratio=ratio: _near_and_far(ratio))
api_render("camera-inside-glass", lambda: drawn(_scene([sphere_obj(_absorbing(), transform=T(s=3))]), min_frac=0.5))

# ---- scene
api_error("scene-objects-mesh", lambda: _glfx().Scene(objects=[_m().box()]), "objects must be glfx.Object")
api_error("scene-objects-none-item", lambda: _glfx().Scene(objects=[None]), "objects must be glfx.Object")
api_error("scene-camera-tuple", lambda: _glfx().Scene(camera=(0, 0, 4)), "camera must be a glfx.Camera")
api_error("scene-environment-array", lambda: _glfx().Scene(environment=env_img()), "environment must be a glfx.Environment")
api_error("scene-environment-str", lambda: _glfx().Scene(environment="studio"), "environment must be a glfx.Environment")
api_error("scene-lights-tuple", lambda: _glfx().Scene(lights=[(0, -1, 0)]), "lights must be glfx.Light")
api_error("scene-objects-not-iterable", lambda: _glfx().Scene(objects=5), "objects")
api_error("render-not-a-scene", lambda: _glfx().render("sphere", W, H), "Scene")
api_error("plan-not-a-scene", lambda: _glfx().plan(None), "Scene")
api_render("scene-empty-renders-environment", lambda: drawn(_scene()))

# ---- lights
api_error("light-zero-direction", lambda: _glfx().Light(direction=(0, 0, 0)), "zero vector")
api_error("light-nan-direction", lambda: _glfx().Light(direction=(0, np.nan, 0)), "direction.*finite")
api_error("light-negative-color", lambda: _glfx().Light(color=(1, -1, 1)), "color.*>= 0")
api_error("light-inf-color", lambda: _glfx().Light(color=(1, np.inf, 1)), "color.*finite")
api_error("light-2-direction", lambda: _glfx().Light(direction=(0, -1)), "direction.*3 numbers")
api_error("translucent-without-lights", lambda: _glfx().render(_scene([sphere_obj(_glfx().Translucent())]), W, H),
          "lights")

# ---- environments
for shape in [(8, 16), (8, 16, 2), (8, 16, 5), (2, 8, 16, 3), (1, 1, 3), (0, 16, 3)]:
    api_error(f"env-latlong-shape-{shape}", lambda shape=shape: _glfx().Environment.latlong(np.ones(shape, np.float32)),
              "expected shape|too small")
for dt in (np.uint8, np.int32, np.bool_, np.complex64, object):
    api_error(f"env-latlong-dtype-{np.dtype(dt).name}", lambda dt=dt: _glfx().Environment.latlong(np.ones((8, 16, 3), dt)),
              "dtype")


def _env_with(v):
    a = env_img()
    a[2, 3, 1] = v
    return _glfx().Environment.latlong(a)


api_error("env-nan", lambda: _env_with(np.nan), "NaN or infinite")
api_error("env-inf", lambda: _env_with(np.inf), "NaN or infinite")
api_error("env-negative", lambda: _env_with(-0.5), "negative")
api_error("env-cube-5-faces", lambda: _glfx().Environment.cube(np.ones((5, 8, 8, 3), np.float32)), "6 square faces")
api_error("env-cube-not-square", lambda: _glfx().Environment.cube(np.ones((6, 8, 4, 3), np.float32)), "6 square faces")
api_error("env-sphere-not-square", lambda: _glfx().Environment.sphere(np.ones((8, 12, 3), np.float32)), "must be square")
api_error("env-procedural-unknown", lambda: _glfx().Environment.procedural("mars"), "unknown procedural environment")
api_error("env-procedural-none", lambda: _glfx().Environment.procedural(None), "unknown procedural environment")
api_error("env-load-missing", lambda tmp: _glfx().Environment.load(tmp / "nope.hdr"), "no image file")
api_error("env-load-bad-kind", lambda tmp: _glfx().Environment.load(write(tmp, "a.png", good_png_bytes()), kind="cube"),
          "lat-long or sphere")
api_error("env-procedural-with-envmap-procedural",
          lambda: _glfx().render(_scene(environment=_glfx().Environment.latlong(env_img())), W, H, envmap="procedural"),
          "procedural")


def _wide_env(tmp=None):
    from glfx import context
    limit = context.default().info["GL_MAX_TEXTURE_SIZE"]
    env = _glfx().Environment.latlong(np.full((2, limit + 2, 3), 0.5, np.float32))
    return drawn(_scene([sphere_obj()], environment=env))


api_error("env-wider-than-max-texture", _wide_env, r"GL_MAX_TEXTURE_SIZE")
api_render("env-2x2", lambda: drawn(_scene([sphere_obj()], environment=_glfx().Environment.latlong(
    np.array([[[1, 0.5, 0.2], [0.2, 0.5, 1]], [[0.1, 0.1, 0.1], [0.3, 0.3, 0.3]]], np.float32)))))
api_render("env-huge-radiance", lambda: drawn(_scene([sphere_obj()], environment=_glfx().Environment.latlong(
    env_img(value=1e30)))))
api_render("env-black-map-with-a-mirror", lambda: _black_env_mirror())
api_render("env-rgba-alpha-dropped", lambda: drawn(_scene([sphere_obj()], environment=_glfx().Environment.latlong(
    np.concatenate([env_img(), np.ones((8, 16, 1), np.float32)], -1)))))
api_render("env-float64-map", lambda: drawn(_scene([sphere_obj()], environment=_glfx().Environment.latlong(
    env_img(dtype=np.float64)))))
api_render("env-cube-2x2-faces", lambda: drawn(_scene([sphere_obj()], environment=_glfx().Environment.cube(
    np.random.default_rng(1).random((6, 2, 2, 3)).astype(np.float32))), envmap="cube"))


def _black_env_mirror():
    env = _glfx().Environment.latlong(np.zeros((8, 16, 3), np.float32))
    img = _glfx().render(_scene([sphere_obj(_glfx().Diffuse())], environment=env), W, H)
    if not np.isfinite(img).all():
        raise Silent("NaN")
    return np.ones(1)   # black is the right answer here (nothing lights it); glfx warns, does not fail


# ---- materials
for ior, match in [(0.0, "ior.*> 0"), (-1.5, "ior.*> 0"), (np.nan, "ior.*finite"), (np.inf, "ior.*finite"),
                   ("1.5x", "ior|glass"), ("unobtainium", "bk7"), (None, "ior.*number"), (True, "ior.*number"),
                   (1e39, r"ior.*\[0\.001, 1000\]"), (1e20, r"ior.*\[0\.001, 1000\]"), (1e-39, r"ior.*\[0\.001, 1000\]"),
                   (1e-5, r"ior.*\[0\.001, 1000\]"), ((1.5, 1.6), "3 values"), ((1.5, 0.0, 1.5), "ior component"),
                   ((1.5, np.nan, 1.5), "ior component"), ((1.5, 1e39, 1.5), r"ior component.*\[0\.001, 1000\]"),
                   (complex(1.5, 0.1), "ior.*number"), ({"n": 1.5}, "ior")]:
    api_error(f"glass-ior-{ior!r}"[:40], lambda ior=ior: _glfx().Glass(ior=ior), match)
for kw, match in [({"absorption_color": (1.2, 0.5, 0.5)}, "<= 1"),
                  ({"absorption_color": (0.5, -0.5, 0.5)}, ">= 0"),
                  ({"absorption_color": (0.5, np.nan, 0.5)}, "finite"),
                  ({"absorption_color": (0.5, 0.5)}, "3 values"),
                  ({"absorption_color": "#ggg000"}, "hex|colour|color"),
                  ({"absorption_color": "#12345"}, "hex|colour|color"),
                  ({"absorption_color": "red"}, "hex|colour|color"),
                  ({"absorption_color": (0.5, 0.5, 0.5), "absorption_depth": 0.0}, "absorption_depth"),
                  ({"absorption_color": (0.5, 0.5, 0.5), "absorption_depth": -1.0}, "absorption_depth"),
                  ({"absorption_color": (0.5, 0.5, 0.5), "absorption_depth": np.inf}, "absorption_depth"),
                  ({"absorption_color": (0.5, 0.5, 0.5), "absorption_depth": "1 cm"}, "absorption_depth"),
                  ({"abbe": 0.0}, "abbe"), ({"abbe": -30.0}, "abbe"), ({"abbe": np.nan}, "abbe"),
                  ({"ior": "bk7", "abbe": 40.0}, "abbe applies"), ({"ior": 0.9, "abbe": 40.0}, "ior >= 1"),
                  ({"ior": (1.5, 1.5, 1.5), "abbe": 40.0}, "abbe applies")]:
    api_error("glass-" + "-".join(f"{k}={v!r}" for k, v in kw.items())[:60], lambda kw=kw: _glfx().Glass(**kw), match)
for cls in ("Mirror", "Diffuse"):
    for c, match in [((1.5, 1, 1), r"in \[0, 1\]"), ((0.5, -0.1, 0.5), r"in \[0, 1\]"), ((0.5, np.nan, 0.5), r"in \[0, 1\]"),
                     ((0.5, 0.5), r"3 finite values"), ("white", r"3 finite values")]:
        api_error(f"{cls.lower()}-color-{c!r}", lambda cls=cls, c=c: getattr(_glfx(), cls)(c), match)
for kw, match in [({"sigma_a": -0.1}, "sigma_a"), ({"sigma_a": np.nan}, "sigma_a"), ({"sigma_s": 0.0}, "sigma_s.*> 0"),
                  ({"sigma_s": (1, 1)}, "sigma_s"), ({"g": 1.0}, r"g must.*\(-1"), ({"g": -1.0}, r"g must.*\(-1"),
                  ({"ior": 0.5}, r"ior.*\[1\.0, 3\.0\]"), ({"ior": 5.0}, r"ior.*\[1\.0, 3\.0\]"),
                  ({"wrap": 2.0}, "wrap"), ({"scatter_width": 0.0}, "scatter_width"), ({"power": 0.0}, "power"),
                  ({"albedo": (1.5, 0.5, 0.5)}, "albedo"), ({"sigma_s": 1e39}, "sigma_s.*(finite|1e\\+?6)"),
                  ({"sigma_a": 1e39}, "sigma_a.*(finite|1e\\+?6)"), ({"distortion": -1.0}, "distortion"),
                  ({"g": "forward"}, "g must be a number")]:
    api_error("translucent-" + "-".join(f"{k}={v!r}" for k, v in kw.items()),
              lambda kw=kw: _glfx().Translucent(**kw), match)

for ior in (1.0, 1.0 + 1e-6, 1.001, 0.999, 1e-3, 1e3, 2.42, 0.5):
    api_render(f"glass-valid-ior-{ior!r}", lambda ior=ior: drawn(glass_scene(_glfx().Glass(ior=ior)),
                                                                  min_frac=0.0 if abs(ior - 1.0) < 1e-3 else 0.03))
api_render("glass-valid-ior-0d-array", lambda: drawn(glass_scene(_glfx().Glass(ior=np.array(1.5)))))
api_render("glass-valid-ior-rgb", lambda: drawn(glass_scene(_glfx().Glass(ior=(1.49, 1.5, 1.52)))))
api_render("glass-valid-catalogue-sf11", lambda: drawn(glass_scene(_glfx().Glass(ior="sf11"))))
api_render("glass-valid-abbe", lambda: drawn(glass_scene(_glfx().Glass(ior=1.6, abbe=20.0)), dispersion="spectral",
                                             wavelengths=4))
api_render("glass-absorption-black-clamped", lambda: drawn(glass_scene(_glfx().Glass(absorption_color=(0.0, 0.5, 0.5)))))
api_render("glass-absorption-hex", lambda: drawn(glass_scene(_glfx().Glass(absorption_color="#ffb070"))))
api_render("glass-absorption-tiny-depth", lambda: drawn(glass_scene(_glfx().Glass(absorption_color=(0.5, 0.5, 0.5),
                                                                                  absorption_depth=1e-6))))
api_render("glass-absorption-huge-depth", lambda: drawn(glass_scene(_glfx().Glass(absorption_color=(0.5, 0.5, 0.5),
                                                                                  absorption_depth=1e6))))
api_render("mirror-black", lambda: drawn(glass_scene(_glfx().Mirror((0, 0, 0)))))
api_render("diffuse-white", lambda: drawn(glass_scene(_glfx().Diffuse((1, 1, 1)))))


def _translucent(**kw):
    import glfx
    return drawn(_scene([sphere_obj(glfx.Translucent(**kw.pop("mat", {})))], lights=[glfx.Light()]), **kw)


for mode in ("wrap", "frostbite", "depth-map", "dipole"):
    api_render(f"translucent-{mode}", lambda mode=mode: _translucent(sss=mode))
api_render("translucent-no-absorption", lambda: _translucent(mat={"sigma_a": 0.0}, sss="dipole"))
api_render("translucent-thin-medium", lambda: _translucent(mat={"sigma_a": 1e-6, "sigma_s": 1e-6}, sss="dipole"))
api_render("translucent-dense-medium", lambda: _translucent(mat={"sigma_a": 1e3, "sigma_s": 1e5}, sss="depth-map"))

# ---- render options
OPTION_BAD = {
    "envmap": ["cubic", 3, None],
    "envmap_size": [0, 3, 8193, 2.5, "512", True, float("inf"), float("nan"), -1],
    "cube_size": [1, 4097, 1.5, float("inf")],
    "dynamic_cube": ["yes", True],
    "shading": ["pixel"],
    "fresnel": ["schlik", None],
    "refraction": ["double"],
    "dispersion": ["full"],
    "wavelengths": [0, 257, 3.5, float("inf"), float("-inf"), float("nan"), "16"],
    "thickness": ["ray"],
    "peel_layers": [0, 33, float("inf")],
    "march_steps": [0, 1025, float("inf"), float("nan"), 10.5, True],
    "tir_bounces": [-1, 17, float("inf")],
    "trace_depth": [0, 33, float("nan")],
    "sss": ["jensen"],
    "sss_attenuation": ["exp"],
    "sss_map_size": [4, 2048, float("inf")],
}
for name, values in OPTION_BAD.items():
    for v in values:
        api_error(f"option-{name}={v!r}", lambda name=name, v=v: _glfx().render(glass_scene(), W, H, **{name: v}),
                  rf"{name}.*(not one of|outside|integer|must be)")
api_error("option-unknown", lambda: _glfx().render(glass_scene(), W, H, refractoin="single"), "unknown render option")
api_error("option-unknown-plan", lambda: _glfx().plan(glass_scene(), fresnell="exact"), "unknown render option")

OPTION_EDGE = [({"envmap_size": 4}, None), ({"envmap": "sphere", "envmap_size": 4}, None), ({"cube_size": 2, "envmap": "cube"}, None),
               ({"wavelengths": 1, "dispersion": "spectral"}, "sf11"), ({"wavelengths": 256, "dispersion": "spectral"}, "sf11"),
               ({"march_steps": 1, "refraction": "wyman"}, None), ({"march_steps": 1024, "refraction": "wyman"}, None),
               ({"tir_bounces": 0, "refraction": "davis-wyman"}, None), ({"tir_bounces": 16, "refraction": "davis-wyman"}, None),
               ({"trace_depth": 1, "refraction": "traced"}, None), ({"trace_depth": 32, "refraction": "traced"}, None),
               ({"peel_layers": 1, "thickness": "peel"}, "absorb"), ({"peel_layers": 32, "thickness": "kbuffer"}, "absorb"),
               ({"thickness": "additive"}, "absorb"), ({"envmap": "procedural"}, None), ({"dynamic_cube": "on"}, None),
               ({"shading": "vertex", "fresnel": "schlick"}, None), ({"refraction": "two-interface"}, None),
               ({"envmap_size": 2048}, None), ({"cube_size": 512, "envmap": "cube"}, None), ({"wavelengths": 16.0, "dispersion": "spectral"}, "sf11")]
for opts, mat in OPTION_EDGE:
    def f(opts=opts, mat=mat):
        import glfx
        m = glfx.Glass(ior="sf11") if mat == "sf11" else _absorbing() if mat == "absorb" else glfx.Glass(ior=1.5)
        return drawn(glass_scene(m), **opts)
    api_render("option-edge-" + ",".join(f"{k}={v}" for k, v in opts.items()), f)
api_render("option-sss-map-size-8", lambda: _translucent(sss="dipole", sss_map_size=8))
api_render("option-sss-map-size-128-dipole", lambda: _translucent(sss="dipole", sss_map_size=128))
api_error("option-sss-map-size-1024-dipole", lambda: _translucent(sss="dipole", sss_map_size=1024),
          r"sss_map_size=1024.*watchdog.*<= 128")
api_render("option-sss-map-size-1024-depth-map", lambda: _translucent(sss="depth-map", sss_map_size=1024))


def _envmap_8192():
    return drawn(glass_scene(), envmap_size=8192)


add(Case("option-envmap_size=8192", "api", lambda tmp: _envmap_8192(), "error", r"envmap_size=8192.*GiB.*could not allocate",
         note="a 16384x8192 RGBA32F lat-long map is 2 GiB: more than llvmpipe allocates (1 GiB a texture)"))

# ---- image size
for w, h in [(0, 16), (16, -1), (16.5, 16), ("64", 64), (True, 16), (None, 16), (16, float("nan")), (-5, -5)]:
    api_error(f"size-{w!r}x{h!r}", lambda w=w, h=h: _glfx().render(glass_scene(), w, h), "width|height")
api_error("size-beyond-max", lambda: _glfx().render(glass_scene(), 10 ** 6, 8), r"exceeds.*GL_MAX")
def _one_pixel():
    img = _glfx().render(glass_scene(), 1, 1)
    if not np.isfinite(img).all() or not img.any():
        raise Silent(f"1x1 render {img}")
    return img


api_render("size-1x1", _one_pixel)
api_render("size-1x64", lambda: drawn(glass_scene(), 1, 64))
api_render("size-97x13", lambda: drawn(glass_scene(), 97, 13))
api_render("size-numpy-int", lambda: drawn(glass_scene(), np.int64(16), np.int32(16)))

# ---- image files (glfx.imageio) and mesh files
CORRUPT = {
    "hdr-garbage": ("x.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 16\n" + b"\x02\x02" + b"\xff" * 40),
    "hdr-empty": ("x.hdr", b""),
    "hdr-text": ("x.hdr", b"hello world"),
    "hdr-truncated": ("x.hdr", None),
    "exr-garbage": ("x.exr", b"\x76\x2f\x31\x01" + b"\x00" * 64),
    "exr-text": ("x.exr", b"not an exr"),
    "exr-empty": ("x.exr", b""),
    "png-garbage": ("x.png", b"\x89PNG\r\n\x1a\n" + b"\x00" * 30),
    "png-text": ("x.png", b"not a png"),
    "png-truncated": ("x.png", None),
    "jpg-garbage": ("x.jpg", b"\xff\xd8\xff\xe0" + b"\x00" * 30),
    "jpg-text": ("x.jpg", b"not a jpeg"),
    "npy-text": ("x.npy", b"not numpy"),
    "npy-pickled-object": ("x.npy", None),
    "npy-truncated": ("x.npy", None),
    "npy-int": ("x.npy", None),
    "npy-4d": ("x.npy", None),
}


def _corrupt_file(tmp, key):
    name, data = CORRUPT[key]
    if data is None:
        if key == "hdr-truncated":
            data = good_hdr_bytes()[:30]
        elif key == "png-truncated":
            data = good_png_bytes()[:40]
        elif key == "npy-pickled-object":
            buf = io.BytesIO()
            np.save(buf, np.array([{"a": 1}], dtype=object), allow_pickle=True)
            data = buf.getvalue()
        elif key == "npy-truncated":
            buf = io.BytesIO()
            np.save(buf, env_img())
            data = buf.getvalue()[:100]
        elif key == "npy-int":
            buf = io.BytesIO()
            np.save(buf, np.ones((8, 16, 3), np.int32))
            data = buf.getvalue()
        elif key == "npy-4d":
            buf = io.BytesIO()
            np.save(buf, np.ones((2, 8, 16, 3), np.float32))
            data = buf.getvalue()
    return write(tmp, name, data)


for key in CORRUPT:
    ext = CORRUPT[key][0].split(".")[1]
    api_error(f"read-{key}", lambda tmp, key=key: _glfx().imageio.read_image(_corrupt_file(tmp, key)),
              rf"x\.{ext}.*(not a valid|cannot|could not|expected|dtype|holds)")
api_error("read-unknown-extension", lambda tmp: _glfx().imageio.read_image(write(tmp, "x.tif", b"II*\x00")), "unknown image extension")
api_error("read-missing", lambda tmp: _glfx().imageio.read_image(tmp / "missing.exr"), "no image file")
api_error("read-a-folder", lambda tmp: _glfx().imageio.read_image(tmp), "unknown image extension|no image file")
api_error("write-nan", lambda tmp: _glfx().imageio.write_image(tmp / "o.exr", np.full((4, 4, 3), np.nan)), "NaN")
api_error("write-negative-hdr", lambda tmp: _glfx().imageio.write_image(tmp / "o.hdr", -env_img()), "negative")
api_error("write-unknown-ext", lambda tmp: _glfx().imageio.write_image(tmp / "o.bmp", env_img()), "unknown image extension")
api_error("write-bad-shape", lambda tmp: _glfx().imageio.write_image(tmp / "o.png", np.ones((2, 4, 4, 3))), "shape")
api_error("write-strings", lambda tmp: _glfx().imageio.write_image(tmp / "o.png", np.array([["a"]])), "numeric")
api_error("env-load-corrupt-hdr", lambda tmp: _glfx().Environment.load(_corrupt_file(tmp, "hdr-garbage")),
          r"x\.hdr.*(not a valid|cannot|could not)")

MESH_FILES = {
    "stl-garbage": ("m.stl", b"solid x\n facet normal 0 0 nonsense\n"),
    "stl-binary-truncated": ("m.stl", b"\x00" * 80 + b"\x10\x00\x00\x00" + b"\x00" * 20),
    "stl-empty": ("m.stl", b""),
    "obj-garbage": ("m.obj", b"v 1 2\nf 1 2 9\n"),
    "obj-no-faces": ("m.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
    "ply-garbage": ("m.ply", b"ply\nformat nonsense\n"),
    "unknown-ext": ("m.xyz", b"1 2 3\n"),
}
for key, (name, data) in MESH_FILES.items():
    api_error(f"mesh-file-{key}", lambda tmp, name=name, data=data: _m().load(write(tmp, name, data)),
              rf"m\.\w+.*(not a valid|cannot|could not|empty|no faces|unsupported|unknown)")
api_error("mesh-file-missing", lambda tmp: _m().load(tmp / "missing.stl"), "no mesh file")
api_error("mesh-builtin-unknown-kw", lambda: _m().load("sphere", radiuss=2), "radiuss|keyword|argument")
api_error("mesh-builtin-bad-kw", lambda: _m().load("sphere", radius=-1), "radius")
api_error("mesh-kw-on-file", lambda tmp: _m().load(write(tmp, "m.obj", b"v 0 0 0\n"), scale=2), "built-in")


def _good_stl(tmp):
    p = tmp / "good.stl"
    _m().sphere(1.0, 2).export(p)
    return drawn(_scene([_glfx().Object(_m().load(p), _glfx().Glass())]))


api_render("mesh-file-stl-ok", _good_stl)

# ---- glsl.evaluate
api_error("evaluate-unknown-function", lambda: _glfx().glsl.evaluate("fresnel_exactt", cos_i=0.5, n1=1.0, n2=1.5),
          "no GLSL function")
api_error("evaluate-missing-arg", lambda: _glfx().glsl.evaluate("fresnel_exact", cos_i=0.5, n1=1.0), "missing")
api_error("evaluate-extra-arg", lambda: _glfx().glsl.evaluate("fresnel_exact", cos_i=0.5, n1=1.0, n2=1.5, n3=2.0),
          "unexpected")
api_error("evaluate-bad-vector-shape", lambda: _glfx().glsl.evaluate("reflect", I=np.ones((4, 2)), N=np.ones((4, 3))),
          "last axis must be 3")
api_error("evaluate-no-broadcast", lambda: _glfx().glsl.evaluate("fresnel_exact", cos_i=np.ones(3), n1=np.ones(4), n2=1.5),
          "broadcast|shape")
api_error("evaluate-strings", lambda: _glfx().glsl.evaluate("fresnel_exact", cos_i="half", n1=1.0, n2=1.5),
          "cos_i.*number|could not convert|cos_i")
api_error("override-missing-chunk", lambda: _glfx().shaderlib.override("optics/fresnell.glsl", "float x;"), "no shader chunk")
api_error("override-missing-file", lambda tmp: _glfx().shaderlib.override("optics/fresnel.glsl", tmp / "nope.glsl"), "no file")


# ============================================================================= CLI cases

def cli_error(id, argv, match, files=None, code=2):
    def run(tmp, argv=argv, files=files):
        for name, data in (files or {}).items():
            write(tmp, name, data() if callable(data) else data)
        r = cli(argv, tmp)
        if r.code == 0:
            out = next((a for a in argv if str(a).endswith((".png", ".npy", ".exr", ".hdr", ".jpg"))), None)
            if out and "--out" in argv:
                cli_image_ok(r, tmp / out)
            raise Silent(f"exit 0: {r.out.strip()[-200:]}")
        return r
    add(Case(id, "cli", run, "error", match))


def cli_ok(id, argv, out, files=None):
    def run(tmp, argv=argv, files=files):
        for name, data in (files or {}).items():
            write(tmp, name, data() if callable(data) else data)
        r = cli(argv, tmp)
        return cli_image_ok(r, tmp / out) if out else r
    add(Case(id, "cli", run, "render"))


SZ = ["--width", "16", "--height", "16"]
cli_error("cli-render-unknown-scene", ["render", "spere", "--out", "o.png", *SZ], "neither a scene file")
cli_error("cli-render-bad-out-ext", ["render", "sphere", "--out", "o.bmp", *SZ], "cannot write")
cli_error("cli-render-width-0", ["render", "sphere", "--out", "o.png", "--width", "0"], "must be > 0")
cli_error("cli-render-width-abc", ["render", "sphere", "--out", "o.png", "--width", "abc"], "whole number")
cli_error("cli-render-width-huge", ["render", "sphere", "--out", "o.png", "--width", "1000000", "--height", "8"],
          r"exceeds.*GL_MAX")
cli_error("cli-render-option-no-equals", ["render", "sphere", "--out", "o.png", *SZ, "-o", "march_steps"], "key=value")
cli_error("cli-render-option-unknown", ["render", "sphere", "--out", "o.png", *SZ, "-o", "marchsteps=4"],
          "unknown render option")
for opt in ("march_steps=inf", "march_steps=nan", "march_steps=-3", "wavelengths=1e9", "envmap_size=abc", "trace_depth=1.5",
            "refraction=double", "fresnel=", "peel_layers=inf", "envmap=", "sss_map_size=-inf", "dispersion=true"):
    cli_error(f"cli-render-option-{opt}", ["render", "sphere", "--out", "o.png", *SZ, "-o", opt],
              rf"{opt.split('=')[0]}.*(not one of|outside|integer|must be)")
for ev in ("nan", "inf", "-inf", "1e400"):
    cli_error(f"cli-render-exposure-{ev}", ["render", "sphere", "--out", "o.png", *SZ, "--exposure", ev],
              "exposure.*finite")
    cli_error(f"cli-view-exposure-{ev}", ["view", "sphere", "--out", "o.png", *SZ, "--exposure", ev], "exposure.*finite")
cli_error("cli-render-operator", ["render", "sphere", "--out", "o.png", *SZ, "--operator", "aces"], "invalid choice")
cli_error("cli-plan-unknown", ["plan", "nothing-here"], "neither a scene file")
cli_error("cli-plan-bad-option", ["plan", "sphere", "-o", "thickness=ray"], "thickness.*not one of")
cli_error("cli-view-missing-image", ["view", "missing.exr"], "no image file")
cli_error("cli-view-corrupt-hdr", ["view", "x.hdr"], r"x\.hdr.*(not a valid|cannot|could not)",
          files={"x.hdr": b"#?RADIANCE\ngarbage"})
cli_error("cli-view-corrupt-exr", ["view", "x.exr"], r"x\.exr.*(not a valid|cannot|could not)", files={"x.exr": b"nope"})
cli_error("cli-view-corrupt-png", ["view", "x.png", "--out", "v.png"], r"x\.png.*(not a valid|cannot|could not)",
          files={"x.png": b"\x89PNGnope"})
cli_error("cli-view-corrupt-npy", ["view", "x.npy"], r"x\.npy.*(not a valid|cannot|could not)", files={"x.npy": b"nope"})
cli_error("cli-view-pickled-npy", ["view", "x.npy"], r"x\.npy.*(not a valid|cannot|could not|object|pickle)",
          files={"x.npy": lambda: _npy_bytes(np.array([{"a": 1}], dtype=object))})
cli_error("cli-view-int-npy", ["view", "x.npy"], r"x\.npy.*(float|dtype)", files={"x.npy": lambda: _npy_bytes(np.ones((4, 4, 3), np.int32))})
cli_error("cli-view-1d-npy", ["view", "x.npy"], r"x\.npy.*(H, W)", files={"x.npy": lambda: _npy_bytes(np.ones(5, np.float32))})
cli_error("cli-bench-unknown-ladder", ["bench", "nonsense", "--quick", "--out", "b"], "ladder")
cli_error("cli-bench-frames-0", ["bench", "--frames", "0"], "must be > 0")
cli_error("cli-tour-unknown-lesson", ["tour", "--lesson", "99_nothing", "--out", "t", "-q"], "lesson|no figures")
cli_error("cli-unknown-command", ["paint"], "invalid choice")
cli_error("cli-render-corrupt-toml", ["render", "s.toml", "--out", "o.png", *SZ], r"s\.toml.*not valid TOML",
          files={"s.toml": "[camera\neye = 1"})
cli_error("cli-render-missing-toml", ["render", "missing.toml", "--out", "o.png", *SZ], "no scene file")
cli_error("cli-render-wide-env", ["render", "s.toml", "--out", "o.png", *SZ], r"GL_MAX_TEXTURE_SIZE",
          files={"s.toml": '[environment]\nlatlong = "wide.npy"\n[[objects]]\nmesh = "sphere"\nmaterial = "glass"\n',
                 "wide.npy": lambda: _npy_bytes(np.full((2, 16386, 3), 0.5, np.float32))})
cli_ok("cli-render-ok-png", ["render", "sphere", "--out", "o.png", *SZ], "o.png")
cli_ok("cli-render-ok-npy", ["render", "prism", "--out", "o.npy", *SZ, "-o", "dispersion=rgb"], "o.npy")
cli_ok("cli-render-ok-exposure-minus-3", ["render", "sphere", "--out", "o.png", *SZ, "--exposure", "-3"], "o.png")
cli_ok("cli-render-ok-wine-glass", ["render", "wine_glass", "--out", "o.png", *SZ], "o.png")
cli_ok("cli-view-ok-scene", ["view", "torus", "--out", "v.png", *SZ], "v.png")
cli_ok("cli-view-ok-npy-with-nan", ["view", "x.npy", "--out", "v.png"], "v.png",
       files={"x.npy": lambda: _npy_bytes(np.where(np.eye(8)[..., None] > 0, np.nan, 0.5).astype(np.float32)
                                          * np.ones(3, np.float32))})
cli_ok("cli-plan-ok", ["plan", "wine_glass"], None)


def _npy_bytes(a):
    buf = io.BytesIO()
    np.save(buf, a, allow_pickle=a.dtype == object)
    return buf.getvalue()


# ============================================================================= scene files

def sf_error(id, text, match, files=None):
    def run(tmp, text=text, files=files):
        from glfx.scenefile import load_scene
        for name, data in (files or {}).items():
            write(tmp, name, data() if callable(data) else data)
        p = write(tmp, "scene.toml", text)
        scene, opts = load_scene(p)
        return drawn(scene, **opts)
    add(Case(id, "scenefile", run, "error", match))


def sf_ok(id, text, files=None, **kw):
    def run(tmp, text=text, files=files):
        from glfx.scenefile import load_scene
        for name, data in (files or {}).items():
            write(tmp, name, data() if callable(data) else data)
        scene, opts = load_scene(write(tmp, "scene.toml", text))
        return drawn(scene, **{**opts, **kw})
    add(Case(id, "scenefile", run, "render"))


OBJ = '[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", ior = 1.5 }\n'
sf_error("sf-not-toml", "[camera\neye = [0, 0, 4]", r"scene\.toml.*not valid TOML")
sf_error("sf-unknown-top-key", "[cameras]\neye = [0, 0, 4]\n" + OBJ, r"scene\.toml: top level: unknown key")
sf_error("sf-camera-unknown-key", "[camera]\nposition = [0, 0, 4]\n" + OBJ, "camera: unknown key")
sf_error("sf-camera-eye-2", "[camera]\neye = [0, 4]\n" + OBJ, "camera.*3 numbers")
sf_error("sf-camera-eye-string", '[camera]\neye = "far"\n' + OBJ, "camera.*3 numbers")
sf_error("sf-camera-fov-0", "[camera]\nfov_y = 0\n" + OBJ, r"camera.*fov_y")
sf_error("sf-camera-fov-string", '[camera]\nfov_y = "wide"\n' + OBJ, r"camera.*fov_y")
sf_error("sf-camera-fov-nan", "[camera]\nfov_y = nan\n" + OBJ, r"camera.*fov_y")
sf_error("sf-camera-same-point", "[camera]\neye = [0, 0, 0]\n" + OBJ, "camera.*same point")
sf_error("sf-camera-not-table", "camera = 4\n" + OBJ, "camera.*must be a table")
sf_error("sf-env-two-kinds", '[environment]\nprocedural = "studio"\nlatlong = "a.hdr"\n' + OBJ, "exactly one")
sf_error("sf-env-none", "[environment]\n" + OBJ, "exactly one")
sf_error("sf-env-procedural-unknown", '[environment]\nprocedural = "mars"\n' + OBJ, "environment.procedural.*unknown")
sf_error("sf-env-missing-file", '[environment]\nlatlong = "none.hdr"\n' + OBJ, "environment.latlong.*no file")
sf_error("sf-env-corrupt-hdr", '[environment]\nlatlong = "a.hdr"\n' + OBJ, r"environment\.latlong.*a\.hdr",
         files={"a.hdr": b"#?RADIANCE\ngarbage"})
sf_error("sf-env-corrupt-npy", '[environment]\nlatlong = "a.npy"\n' + OBJ, r"environment\.latlong.*a\.npy",
         files={"a.npy": b"garbage"})
sf_error("sf-env-pickled-npy", '[environment]\nlatlong = "a.npy"\n' + OBJ, r"environment\.latlong.*a\.npy",
         files={"a.npy": lambda: _npy_bytes(np.array([{"a": 1}], dtype=object))})
sf_error("sf-env-int-npy", '[environment]\nlatlong = "a.npy"\n' + OBJ, r"environment\.latlong.*(dtype|integer)",
         files={"a.npy": lambda: _npy_bytes(np.ones((8, 16, 3), np.int32))})
sf_error("sf-env-cube-bad", '[environment]\ncube = "c.npy"\n' + OBJ, r"environment\.cube.*6 square faces",
         files={"c.npy": lambda: _npy_bytes(np.ones((5, 4, 4, 3), np.float32))})
sf_error("sf-env-number", "[environment]\nprocedural = 3\n" + OBJ, "environment.procedural.*must be a string")
sf_error("sf-objects-not-array", 'objects = "sphere"\n', "objects.*array of tables")
sf_error("sf-object-missing-material", '[[objects]]\nmesh = "sphere"\n', r"objects\[0\].*missing.*material")
sf_error("sf-object-missing-mesh", '[[objects]]\nmaterial = "glass"\n', r"objects\[0\].*missing.*mesh")
sf_error("sf-object-unknown-key", OBJ + 'colour = "red"\n', r"objects\[0\].*unknown key")
sf_error("sf-mesh-unknown", '[[objects]]\nmesh = "teapot"\nmaterial = "glass"\n', r"objects\[0\]\.mesh.*neither")
sf_error("sf-mesh-number", '[[objects]]\nmesh = 3\nmaterial = "glass"\n', r"objects\[0\]\.mesh.*built-in")
sf_error("sf-mesh-params-bad", '[[objects]]\nmesh = "sphere"\nmesh_params = { radius = -1 }\nmaterial = "glass"\n',
         r"objects\[0\]\.mesh.*radius")
sf_error("sf-mesh-params-unknown", '[[objects]]\nmesh = "sphere"\nmesh_params = { radiuss = 1 }\nmaterial = "glass"\n',
         r"objects\[0\]\.mesh.*radiuss")
sf_error("sf-mesh-corrupt-stl", '[[objects]]\nmesh = "m.stl"\nmaterial = "glass"\n', r"objects\[0\]\.mesh.*m\.stl",
         files={"m.stl": b"solid x\n facet normal nonsense\n"})
sf_error("sf-mesh-empty-obj", '[[objects]]\nmesh = "m.obj"\nmaterial = "glass"\n', r"objects\[0\]\.mesh.*m\.obj",
         files={"m.obj": b"# nothing\n"})
sf_error("sf-material-unknown-type", '[[objects]]\nmesh = "sphere"\nmaterial = "metal"\n', "unknown material 'metal'")
sf_error("sf-material-no-type", '[[objects]]\nmesh = "sphere"\nmaterial = { ior = 1.5 }\n', "must be a table with a type")
sf_error("sf-material-unknown-key", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", iorr = 1.5 }\n',
         "unknown key.*iorr")
sf_error("sf-material-ior-0", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", ior = 0 }\n', "ior.*> 0")
sf_error("sf-material-ior-huge", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", ior = 1e39 }\n',
         r"ior.*\[0\.001, 1000\]")
sf_error("sf-material-ior-inf", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", ior = inf }\n', "ior.*finite")
sf_error("sf-material-color-3", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "diffuse", color = [2, 0, 0] }\n',
         r"in \[0, 1\]")
sf_error("sf-material-absorption-bool",
         '[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", absorption_color = true }\n', "absorption_color")
sf_error("sf-translucent-g-1", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "translucent", g = 1.0 }\n'
         '[[lights]]\ndirection = [0, -1, 0]\n', r"g must")
sf_error("sf-transform-matrix-3x3", OBJ + "transform = { matrix = [[1, 0, 0], [0, 1, 0], [0, 0, 1]] }\n",
         r"transform\.matrix.*shape")
sf_error("sf-transform-projective", OBJ + "transform = { matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]] }\n",
         r"objects\[0\].*affine")
sf_error("sf-transform-both", OBJ + "transform = { matrix = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "
         "scale = 2 }\n", "either matrix or")
sf_error("sf-transform-scale-0", OBJ + "transform = { scale = 0 }\n", r"objects\[0\].*singular")
sf_error("sf-transform-scale-nan", OBJ + "transform = { scale = nan }\n", r"transform\.scale.*finite")
sf_error("sf-transform-translate-2", OBJ + "transform = { translate = [1, 2] }\n", r"transform\.translate.*shape")
sf_error("sf-transform-rotate-str", OBJ + 'transform = { rotate = "x" }\n', r"transform\.rotate")
sf_error("sf-transform-huge", OBJ + "transform = { translate = [1e30, 0, 0] }\n", r"objects\[0\].*beyond.*float32")
sf_error("sf-transform-unknown-key", OBJ + "transform = { shear = 1 }\n", "unknown key.*shear")
sf_error("sf-lights-not-array", "lights = 3\n" + OBJ, "lights.*array of tables")
sf_error("sf-light-zero", OBJ + "[[lights]]\ndirection = [0, 0, 0]\n", r"lights\[0\].*zero vector")
sf_error("sf-light-unknown-key", OBJ + "[[lights]]\nintensity = 2\n", r"lights\[0\].*unknown key")
sf_error("sf-options-unknown", OBJ + "[options]\nmarch_step = 4\n", "options.*unknown key")
sf_error("sf-options-bad-value", OBJ + '[options]\nthickness = "ray"\n', "thickness.*not one of")
sf_error("sf-options-inf", OBJ + "[options]\nmarch_steps = inf\n", "march_steps.*(integer|outside|must be)")
sf_error("sf-options-nan", OBJ + "[options]\nwavelengths = nan\n", "wavelengths.*(integer|outside|must be)")
sf_error("sf-options-bool", OBJ + "[options]\npeel_layers = true\n", "peel_layers.*must be")
sf_error("sf-options-string-number", OBJ + '[options]\nenvmap_size = "512"\n', "envmap_size.*(integer|must be)")
sf_error("sf-translucent-no-lights", '[[objects]]\nmesh = "sphere"\nmaterial = "translucent"\n', "lights")
sf_ok("sf-ok-minimal", OBJ)
sf_ok("sf-ok-hex-absorption", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "glass", absorption_color = "#88ccff" }\n')
sf_ok("sf-ok-rotate-scale", OBJ + "transform = { rotate = [10, 20, 30], scale = [1, 0.5, 1] }\n")
sf_ok("sf-ok-npy-env", '[environment]\nlatlong = "e.npy"\n' + OBJ, files={"e.npy": lambda: _npy_bytes(env_img())})
sf_ok("sf-ok-png-env", '[environment]\nlatlong = "e.png"\n' + OBJ, files={"e.png": good_png_bytes})
sf_ok("sf-ok-hdr-env", '[environment]\nlatlong = "e.hdr"\n' + OBJ, files={"e.hdr": good_hdr_bytes})
sf_ok("sf-ok-translucent", '[[objects]]\nmesh = "sphere"\nmaterial = { type = "translucent", sigma_a = [0.1, 0.2, 0.3] }\n'
      "[[lights]]\ndirection = [0, -1, -1]\n")
sf_ok("sf-ok-options", OBJ + '[options]\nfresnel = "schlick"\nwavelengths = 8\n')
for name in ("sphere", "wine_glass", "prism", "mirror_diffuse", "torus"):
    sf_ok(f"sf-ok-example-{name}", (Path(__file__).resolve().parent.parent / "examples" / "scenes" / f"{name}.toml").read_text())


# ============================================================================= running

def run_all(verbose=False, only=None):
    """Classify every case; returns ``{class: [(id, detail), ...]}``."""
    out: dict = {"clear": [], "correct": [], "unclear": [], "silent": []}
    with tempfile.TemporaryDirectory() as d:
        for i, c in enumerate(CASES):
            if only and not re.search(only, c.id):
                continue
            tmp = Path(d) / f"c{i}"
            tmp.mkdir()
            cls, detail = classify(c, tmp)
            out.setdefault(cls, []).append((c.id, detail))
            if verbose:
                print(f"{cls:<8} {c.area:<9} {c.id}: {detail[:160]}", flush=True)
    return out


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--verbose", "-v", action="store_true")
    ap.add_argument("--only", help="regex on case ids")
    a = ap.parse_args(argv)
    res = run_all(a.verbose, a.only)
    n = sum(len(v) for v in res.values())
    areas = {}
    for c in CASES:
        areas[c.area] = areas.get(c.area, 0) + 1
    print(f"{n} cases ({', '.join(f'{k} {v}' for k, v in areas.items())}): "
          + ", ".join(f"{k} {len(v)}" for k, v in res.items()))
    for k in ("unclear", "silent"):
        for cid, detail in res[k]:
            print(f"  {k}: {cid}: {detail[:200]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
