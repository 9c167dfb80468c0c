"""Test files of an assignment (TOML): what each test runs and how it is scored.

A test file has an optional ``[grading]`` table (the public file only), an optional
``[defaults]`` table and a list of ``[[test]]`` tables::

    [grading]
    memory_mb = 768         # the grading machine's memory: the whole process tree stays below it
    forbid = ["refract"]    # identifiers a submission may not use (refused with a message)

    [defaults]
    timeout_s = 10          # wall-clock limit of each test's child process, seconds
    visibility = "visible"  # Gradescope: visible | hidden | after_due_date | after_published

    [[test]]
    name = "fresnel_schlick, air to glass"
    kind = "function"                    # a GLSL function over arrays (glfx.glsl.evaluate)
    function = "fresnel_schlick"
    points = 2
    samples = 256                        # rows of random inputs
    seed = 11
    inputs.cos_i = { uniform = [0.0, 1.0] }
    inputs.n1 = 1.0
    inputs.n2 = 1.5
    bands = [[4e-5, 1.0], [1e-3, 0.5], [1e-2, 0.2]]   # [max error, fraction of the points]
    input_tolerance = 1e-3               # see below (default 2^-22)

    [[test]]
    name = "glass sphere, Schlick"
    kind = "scene"                       # a render through glfx's programs, scored by SSIM
    scene = "glass_sphere"               # a builder in glfx.grading.scenes
    params = { ior = 1.5 }
    options = { fresnel = "schlick", envmap = "procedural" }
    size = [64, 64]
    points = 3
    ssim_bands = [[0.995, 1.0], [0.97, 0.5], [0.9, 0.2]]  # [lowest SSIM, fraction]
    functions = ["fresnel_schlick"]      # the assigned functions it exercises (default: all)

A function test's score is the mean over its rows of each row's band (partial credit per
row); a scene test's, the band its SSIM reaches. A row's error counts beyond how far the exact
answer moves when an input moves by the fraction ``input_tolerance`` of itself: 2^-22 (two
float32 steps) by default; a test whose correct formulations go through
``acos``, ``asin`` or ``atan`` uses 1e-3, since GLSL leaves the precision of the drivers'
inverse trigonometry open (llvmpipe's ``asin`` is off by up to 3.9e-4 rad). A test of a function still as the scaffold
left it scores 0. Each test child's memory is sized from ``[grading] memory_mb`` (a test's own
``memory_mb`` can only lower it).

Input descriptors (``inputs.NAME``): a number, or a list as long as the parameter's vector, is
the same on every row; ``{values = [...]}`` / ``{rows = [[...], ...]}`` give one scalar / vector
per row; ``{uniform = [lo, hi]}`` (lo and hi may be vectors) and ``{choice = [...]}`` draw
``samples`` rows; ``{direction = "sphere"}`` draws unit vectors and
``{direction = "cone", around = "N" or [x, y, z], cos = [lo, hi]}`` unit vectors whose cosine
with ``around`` (another input or a fixed vector) is uniform in ``[lo, hi]``. Every input is
rounded to float32, so the GPU sees exactly what the float64 twin saw.
"""
from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

VISIBILITIES = ("visible", "hidden", "after_due_date", "after_published")
KINDS = ("function", "scene")
DEFAULTS = {"timeout_s": 10.0, "memory_mb": 0, "visibility": "visible"}
PLATFORM_MEMORY_MB = 768          # Gradescope's default memory for an autograder
INPUT_TOLERANCE = 2.0 ** -22      # a function test's default input_tolerance: two float32 steps at 1
_VEC = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4}


class SpecError(ValueError):
    """A test file is malformed; the message names the file, the test and the field."""


@dataclass
class Case:
    """One test, as read from a test file (see the module docstring for the fields)."""
    name: str
    kind: str
    points: float
    visibility: str
    timeout_s: float
    memory_mb: int
    hidden: bool
    id: str
    function: str = ""
    inputs: dict = field(default_factory=dict)
    samples: int = 0
    seed: int = 0
    bands: list = field(default_factory=list)
    wrap: list = field(default_factory=list)
    input_tolerance: float = INPUT_TOLERANCE
    scene: str = ""
    params: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)
    size: tuple = (64, 64)
    ssim_bands: list = field(default_factory=list)
    exposure: float = 0.0
    functions: tuple = ()

    def band_fraction(self, value: float) -> float:
        """Fraction of the points earned by an error (function) or an SSIM (scene)."""
        if not np.isfinite(value):
            return 0.0
        if self.kind == "function":
            return next((f for tol, f in self.bands if value <= tol), 0.0)
        return next((f for lo, f in self.ssim_bands if value >= lo), 0.0)

    def row_fractions(self, errors) -> np.ndarray:
        """Per-row fractions of a function test: each row's error against the bands (NaN: 0)."""
        err = np.asarray(errors, np.float64)
        out = np.zeros(err.shape)
        for tol, f in reversed(self.bands):
            out = np.where(err <= tol, f, out)
        return np.where(np.isfinite(err), out, 0.0)

    @property
    def full_tolerance(self) -> float:
        return self.bands[0][0] if self.kind == "function" else self.ssim_bands[0][0]


def _slug(s: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", s.lower()).strip("_")[:48] or "test"


def _bands(where, raw, key, ascending):
    if not isinstance(raw, list) or not raw or not all(isinstance(b, list) and len(b) == 2 for b in raw):
        raise SpecError(f"{where}: {key} must be a non-empty list of [threshold, fraction] pairs")
    bands = [(float(a), float(b)) for a, b in raw]
    th = [a for a, _ in bands]
    fr = [b for _, b in bands]
    if th != sorted(th, reverse=not ascending) or len(set(th)) != len(th):
        order = "increasing" if ascending else "decreasing"
        raise SpecError(f"{where}: {key} thresholds must be strictly {order}; got {th}")
    if fr != sorted(fr, reverse=True) or not all(0.0 <= f <= 1.0 for f in fr) or fr[0] != 1.0:
        raise SpecError(f"{where}: {key} fractions must fall from 1.0 within [0, 1]; got {fr}")
    return bands


def _common(where, t, defaults, hidden, index):
    name = t.get("name")
    if not isinstance(name, str) or not name.strip():
        raise SpecError(f"{where}: every [[test]] needs a name")
    kind = t.get("kind")
    if kind not in KINDS:
        raise SpecError(f"{where} ({name}): kind must be one of {KINDS}; got {kind!r}")
    vis = t.get("visibility", defaults["visibility"])
    if vis not in VISIBILITIES:
        raise SpecError(f"{where} ({name}): visibility must be one of {VISIBILITIES}; got {vis!r}")
    points = float(t.get("points", 1.0))
    timeout = float(t.get("timeout_s", defaults["timeout_s"]))
    memory = int(t.get("memory_mb", defaults["memory_mb"]))
    if points < 0 or not (0 < timeout <= 600) or not (memory == 0 or 64 <= memory <= 16384):
        raise SpecError(f"{where} ({name}): points >= 0, 0 < timeout_s <= 600, memory_mb 0 (sized from [grading] "
                        "memory_mb) or 64 to 16384")
    tid = f"{'h' if hidden else 'p'}{index:02d}_{_slug(name)}"
    return dict(name=name, kind=kind, points=points, visibility=vis, timeout_s=timeout,
                memory_mb=memory, hidden=hidden, id=tid)


_FUNCTION_KEYS = {"function", "inputs", "samples", "seed", "bands", "wrap", "input_tolerance"}
_SCENE_KEYS = {"scene", "params", "options", "size", "ssim_bands", "exposure", "functions"}
_COMMON_KEYS = {"name", "kind", "points", "visibility", "timeout_s", "memory_mb"}


def _function_test(where, t, base):
    extra = set(t) - _FUNCTION_KEYS - _COMMON_KEYS
    if extra:
        raise SpecError(f"{where} ({base['name']}): unknown field(s) {sorted(extra)} for a function test")
    if not isinstance(t.get("function"), str) or not isinstance(t.get("inputs"), dict):
        raise SpecError(f"{where} ({base['name']}): a function test needs function = \"...\" and inputs")
    wrap = [float(x) for x in t.get("wrap", [])]
    rho = float(t.get("input_tolerance", INPUT_TOLERANCE))
    if not 0.0 <= rho <= 1e-2:
        raise SpecError(f"{where} ({base['name']}): input_tolerance must be between 0 and 1e-2; got {rho}")
    if not 0 <= int(t.get("samples", 0)) <= 1_000_000:
        raise SpecError(f"{where} ({base['name']}): samples must be between 1 and 1000000")
    return Case(**base, function=t["function"], inputs=dict(t["inputs"]), samples=int(t.get("samples", 0)),
                    seed=int(t.get("seed", 0)),
                    bands=_bands(f"{where} ({base['name']})", t.get("bands"), "bands", True),
                    wrap=wrap, input_tolerance=rho)


def _scene_test(where, t, base):
    extra = set(t) - _SCENE_KEYS - _COMMON_KEYS
    if extra:
        raise SpecError(f"{where} ({base['name']}): unknown field(s) {sorted(extra)} for a scene test")
    if not isinstance(t.get("scene"), str):
        raise SpecError(f"{where} ({base['name']}): a scene test needs scene = \"...\"")
    funcs = t.get("functions", [])
    if not isinstance(funcs, list) or not all(isinstance(f, str) for f in funcs):
        raise SpecError(f"{where} ({base['name']}): functions must be a list of assigned function names")
    size = t.get("size", [64, 64])
    if (not isinstance(size, list) or len(size) != 2 or not all(isinstance(s, int) and 8 <= s <= 1024 for s in size)):
        raise SpecError(f"{where} ({base['name']}): size must be [width, height], each 8 to 1024 pixels")
    return Case(**base, scene=t["scene"], params=dict(t.get("params", {})), options=dict(t.get("options", {})),
                    size=(size[0], size[1]),
                    ssim_bands=_bands(f"{where} ({base['name']})", t.get("ssim_bands"), "ssim_bands", False),
                    exposure=float(t.get("exposure", 0.0)), functions=tuple(funcs))


def load(path, *, hidden: bool = False) -> list:
    """Read and check a test file. Returns a list of :class:`Case`."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SpecError(f"{path}: cannot read the test file: {e}") from None
    if hidden and "grading" in data:
        raise SpecError(f"{path}: [grading] belongs in the public test file (students must know its rules)")
    extra = set(data) - {"grading", "defaults", "test"}
    if extra:
        raise SpecError(f"{path}: unknown table(s) {sorted(extra)}; a test file has [grading], [defaults] and [[test]]")
    _settings(path, data.get("grading", {}))
    defaults = {**DEFAULTS, **data.get("defaults", {})}
    tests = data.get("test", [])
    if not isinstance(tests, list) or not tests:
        raise SpecError(f"{path}: no [[test]] tables")
    out = []
    for i, t in enumerate(tests, 1):
        base = _common(str(path), t, defaults, hidden, i)
        make = _function_test if base["kind"] == "function" else _scene_test
        out.append(make(str(path), t, base))
    ids = [t.id for t in out]
    if len(set(ids)) != len(ids):
        raise SpecError(f"{path}: two tests have the same name")
    return out


@dataclass(frozen=True)
class Settings:
    """The ``[grading]`` table of a public test file.

    Attributes
    ----------
    memory_mb : int
        Memory of the grading machine, MiB (Gradescope's default is 768): the grading process,
        its fork server and the one test child running at a time stay below it together.
    forbid : tuple of str
        Identifiers (GLSL built-ins) a submission may not use.
    """
    memory_mb: int = PLATFORM_MEMORY_MB
    forbid: tuple = ()


def _settings(path, table) -> Settings:
    if not isinstance(table, dict):
        raise SpecError(f"{path}: [grading] must be a table")
    extra = set(table) - {"memory_mb", "forbid"}
    if extra:
        raise SpecError(f"{path}: unknown field(s) {sorted(extra)} in [grading] (memory_mb, forbid)")
    mem = table.get("memory_mb", PLATFORM_MEMORY_MB)
    if not isinstance(mem, int) or not 384 <= mem <= 65536:
        raise SpecError(f"{path}: [grading] memory_mb must be a whole number of MiB from 384 to 65536; got {mem!r}")
    forbid = table.get("forbid", [])
    if not isinstance(forbid, list) or not all(isinstance(f, str) and re.fullmatch(r"[A-Za-z_]\w*", f)
                                               for f in forbid):
        raise SpecError(f"{path}: [grading] forbid must be a list of GLSL identifiers, such as [\"refract\"]")
    return Settings(mem, tuple(forbid))


def load_settings(path) -> Settings:
    """The ``[grading]`` table of a test file (defaults when it has none)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SpecError(f"{path}: cannot read the test file: {e}") from None
    return _settings(path, data.get("grading", {}))


# ----------------------------------------------------------------------------- inputs

def _rows(where, desc, k):
    """Explicit per-row values of a descriptor, or None."""
    if "values" in desc:
        a = np.asarray(desc["values"], np.float64)
        if a.ndim != 1 or k != 1:
            raise SpecError(f"{where}: values = [...] is for scalar inputs; use rows = [[...]] for vectors")
        return a
    if "rows" in desc:
        a = np.asarray(desc["rows"], np.float64)
        if a.ndim != 2 or a.shape[1] != k:
            raise SpecError(f"{where}: rows must be a list of {k}-component lists")
        return a
    return None


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _cone(rng, n, axis, lo, hi):
    """Unit vectors whose cosine with ``axis`` (n, 3) is uniform in [lo, hi]."""
    c = rng.uniform(lo, hi, n)
    a = np.where(np.abs(axis[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = _unit(np.cross(axis, a))
    t2 = np.cross(axis, t1)
    phi = rng.uniform(0, 2 * np.pi, n)
    s = np.sqrt(np.maximum(0.0, 1 - c * c))
    return _unit(c[:, None] * axis + s[:, None] * (np.cos(phi)[:, None] * t1 + np.sin(phi)[:, None] * t2))


def _draw(where, desc, k, n, rng, made):
    if "uniform" in desc:
        lo, hi = (np.broadcast_to(np.asarray(x, np.float64), (k,)) for x in desc["uniform"])
        a = rng.uniform(lo, hi, (n, k))
        return a[:, 0] if k == 1 else a
    if "choice" in desc:
        opts = np.asarray(desc["choice"], np.float64)
        return opts[rng.integers(0, len(opts), n)]
    if desc.get("direction") == "sphere" and k == 3:
        return _unit(rng.normal(size=(n, 3)))
    if desc.get("direction") == "cone" and k == 3:
        around = desc.get("around")
        axis = made[around] if isinstance(around, str) else np.asarray(around, np.float64)
        axis = _unit(np.broadcast_to(axis, (n, 3)).astype(np.float64))
        lo, hi = desc.get("cos", [0.0, 1.0])
        return _cone(rng, n, axis, float(lo), float(hi))
    raise SpecError(f"{where}: unknown input descriptor {desc!r}")


def _order(inputs):
    """Inputs that others refer to (``around = "N"``) come first."""
    ref = {d.get("around") for d in inputs.values() if isinstance(d, dict) and isinstance(d.get("around"), str)}
    return sorted(inputs, key=lambda p: (p not in ref, p))


def make_inputs(test: Case, params) -> dict:
    """float64 input arrays (on the float32 grid) for a function test.

    Parameters
    ----------
    test : Case
    params : sequence of (type, name)
        The reference function's GLSL parameters.
    """
    types = dict((p, t) for t, p in params)
    where = f"test {test.name!r}"
    unknown = set(test.inputs) - set(types)
    missing = set(types) - set(test.inputs)
    if unknown or missing:
        raise SpecError(f"{where}: inputs must be exactly {sorted(types)} (missing {sorted(missing)}, "
                        f"unknown {sorted(unknown)})")
    explicit = {p: _rows(where, d, _VEC[types[p]]) for p, d in test.inputs.items() if isinstance(d, dict)}
    lengths = {len(a) for a in explicit.values() if a is not None}
    n = test.samples or (lengths.pop() if len(lengths) == 1 else 0)
    if n <= 0 or (lengths and lengths != {n}):
        raise SpecError(f"{where}: give samples = N, and make every values/rows list N long")
    rng = np.random.default_rng(test.seed)
    made = {}
    for p in _order(test.inputs):
        d, k = test.inputs[p], _VEC[types[p]]
        if not isinstance(d, dict):
            a = np.asarray(d, np.float64)
            if a.shape not in ((), (k,)) or (k > 1 and a.shape != (k,)):
                raise SpecError(f"{where}: input {p} is {'an' if str(types[p])[:1] in 'aeiou' else 'a'} {types[p]}; got {d!r}")
            made[p] = np.broadcast_to(a, (n,) if k == 1 else (n, k)).copy()
        elif explicit.get(p) is not None:
            made[p] = explicit[p]
        else:
            made[p] = _draw(f"{where}, input {p}", d, k, n, rng, made)
    return {p: np.asarray(a, np.float64).astype(np.float32).astype(np.float64) for p, a in made.items()}
