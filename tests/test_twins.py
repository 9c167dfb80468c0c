"""The cross-language test: every GLSL function against its float64 numpy twin.

It walks :func:`glfx.twin_specs.registry` (one spec module per twin module), runs
``glfx.glsl.evaluate(name, **inputs)`` and the twin ``module.name(**inputs)`` over the same
seeded random inputs and the same named hard cases, and requires

- a finite GLSL result wherever the twin is finite, and
- ``|glsl - twin| <= atol + rtol * |twin|`` there.

It also checks the registry itself: each entry's chunk really defines the function with the
twin's argument names in the twin's order, and every function in ``shaders/optics/*.glsl``
has a twin (or is a listed dispatcher, whose every define must route to its target).
"""
import importlib
import inspect
import warnings

import numpy as np
import pytest

from glfx import glsl, shaderlib, twin_specs

N_RANDOM = 4096
SEED = 20240613


def _entries():
    return [pytest.param(mod, name, spec, id=f"{mod.__name__.split('.')[-1]}.{name}")
            for name, (mod, spec) in sorted(twin_specs.registry().items(), key=lambda kv: (kv[1][0].__name__, kv[0]))]


ENTRIES = _entries()


def _twin(mod, name):
    fn = getattr(mod, name, None)
    assert callable(fn), f"{mod.__name__}.TWIN_SPECS lists {name!r} but {mod.__name__} has no function {name}"
    return fn


def _compare(mod, name, spec, inputs, labels=None):
    with warnings.catch_warnings():      # twins warn where they clamp by design (e.g. black absorption)
        warnings.simplefilter("ignore", UserWarning)
        textures = spec["textures"]() if "textures" in spec else {}
        twin = np.asarray(_twin(mod, name)(**inputs, **textures), np.float64)
    gpu = np.asarray(glsl.evaluate(name, defines=spec.get("defines"), textures=textures, **inputs), np.float64)
    assert gpu.shape == twin.shape, f"{name}: GLSL shape {gpu.shape} != twin shape {twin.shape}"
    atol, rtol = spec["atol"], spec.get("rtol", 0.0)
    rows = gpu.reshape(len(gpu), -1) if gpu.ndim else gpu.reshape(1, 1)
    trow = twin.reshape(rows.shape)
    finite = np.isfinite(trow)
    bad_nan = finite & ~np.isfinite(rows)
    err = np.where(finite, np.abs(np.where(np.isfinite(rows), rows, 0.0) - trow), 0.0)
    bad = bad_nan | (err > atol + rtol * np.abs(np.where(finite, trow, 0.0)))
    bad_rows = np.flatnonzero(bad.any(axis=1))
    if len(bad_rows):
        lines = []
        for r in bad_rows[:8]:
            label = labels[r] if labels is not None and r < len(labels) else f"row {r}"
            args = ", ".join(f"{k}={np.asarray(v)[r].tolist() if np.ndim(v) else v}" for k, v in inputs.items())
            lines.append(f"  {label}: {args}\n    glsl={rows[r].tolist()} twin={trow[r].tolist()}")
        pytest.fail(f"{name}: {len(bad_rows)} of {len(rows)} rows differ from the twin "
                    f"(atol={atol}, rtol={rtol}); max error {err.max():.3g}\n" + "\n".join(lines))
    return float(err.max()) if err.size else 0.0


def test_every_spec_module_has_a_registry_for_a_twin_module():
    for stem in twin_specs.MODULES:
        mod = twin_specs.load(stem)
        assert isinstance(mod.TWIN_SPECS, dict) and mod.TWIN_SPECS, f"{mod.__name__} has no TWIN_SPECS dict"
        assert mod.TWINS in glsl.TWIN_MODULES, f"{mod.__name__} tests {mod.TWINS}, which is not in TWIN_MODULES"


def test_twin_modules_hold_only_twins():
    for modname in glsl.TWIN_MODULES:
        assert not hasattr(importlib.import_module(modname), "TWIN_SPECS"), \
            f"{modname} carries its test table: it belongs in glfx.twin_specs"


@pytest.mark.parametrize("mod,name,spec", ENTRIES)
def test_spec_is_complete(mod, name, spec):
    for key in ("sample", "hard", "atol", "chunk"):
        assert key in spec, f"the spec of {mod.__name__}.{name} lacks {key!r}"
    assert spec["atol"] >= 0, f"{name}: atol must be >= 0"
    labels = spec.get("hard_labels")
    hard = spec["hard"]()
    n_hard = {len(np.asarray(v)) for v in hard.values()}
    assert len(n_hard) == 1, f"{name}: hard-case arrays differ in length {n_hard}"
    if labels is not None:
        assert len(labels) == n_hard.pop(), f"{name}: hard_labels and hard cases differ in number"


@pytest.mark.parametrize("mod,name,spec", ENTRIES)
def test_chunk_defines_function_with_twin_arguments(mod, name, spec):
    sig = glsl.signature(name)
    if spec["chunk"] is None:
        assert name in glsl.BUILTINS, f"{name}: chunk None is only for GLSL built-ins"
    else:
        funcs = shaderlib.functions()
        assert name in funcs, f"{name}: no chunk defines it (registry says {spec['chunk']})"
        assert funcs[name].chunk == spec["chunk"], \
            f"{name} is defined in {funcs[name].chunk}, but TWIN_SPECS says {spec['chunk']}"
        _, text = shaderlib.source(spec["chunk"])
        assert text.lstrip().startswith("//"), f"{spec['chunk']} must open with a citation comment"
    params = [p.name for p in inspect.signature(_twin(mod, name)).parameters.values()
              if p.default is inspect.Parameter.empty]
    assert params == [p for _, p in sig.params], \
        f"{name}: twin arguments {params} differ from GLSL arguments {[p for _, p in sig.params]}"


@pytest.mark.parametrize("mod,name,spec", ENTRIES)
def test_random_inputs_match_twin(gl, mod, name, spec):
    inputs = spec["sample"](np.random.default_rng(SEED), N_RANDOM)
    assert all(len(np.asarray(v)) == N_RANDOM for v in inputs.values())
    _compare(mod, name, spec, inputs)


@pytest.mark.parametrize("mod,name,spec", ENTRIES)
def test_hard_cases_match_twin(gl, mod, name, spec):
    _compare(mod, name, spec, spec["hard"](), spec.get("hard_labels"))


def test_every_optics_chunk_function_has_a_twin():
    registered = set(twin_specs.registry())
    optics = {n: f.chunk for n, f in shaderlib.functions().items() if f.chunk.startswith("optics/")}
    assert optics, "no functions found under shaders/optics/"
    missing = sorted(f"{n} ({c})" for n, c in optics.items() if n not in registered and n not in glsl.DISPATCHERS)
    assert not missing, "GLSL functions without a float64 twin in TWIN_SPECS: " + ", ".join(missing)


def test_every_chunk_function_has_a_twin_or_an_image_level_check():
    registered = set(glsl.DISPATCHERS) | set(twin_specs.registry())
    funcs = shaderlib.functions()
    missing = sorted(f"{n} ({f.chunk})" for n, f in funcs.items()
                     if n not in registered and n not in glsl.CHECKED_BY_IMAGE)
    assert not missing, ("GLSL functions with neither a float64 twin in TWIN_SPECS nor an entry in "
                         "glfx.glsl.CHECKED_BY_IMAGE: " + ", ".join(missing))
    stale = sorted(set(glsl.CHECKED_BY_IMAGE) - set(funcs))
    assert not stale, "CHECKED_BY_IMAGE names functions no chunk defines: " + ", ".join(stale)


@pytest.mark.parametrize("dispatcher", sorted(glsl.DISPATCHERS))
def test_dispatchers_route_to_their_target(gl, dispatcher):
    specs = twin_specs.registry()
    for define, target in glsl.DISPATCHERS[dispatcher].items():
        mod, spec = specs[target]
        inputs = spec["sample"](np.random.default_rng(SEED), 512)
        via = glsl.evaluate(dispatcher, defines={define: True}, **inputs)
        direct = glsl.evaluate(target, **inputs)
        np.testing.assert_array_equal(via, direct, err_msg=f"{dispatcher} with {define} is not {target}")
