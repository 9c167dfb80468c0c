"""What llvmpipe forgives and a GPU may not (GLSL 4.30 spec): checked from the sources, and where
a value is involved, against the float64 twins.

- ``smoothstep(e0, e1, x)`` is undefined for e0 >= e1 (section 8.3): no chunk uses reversed edges;
- ``atan(y, x)`` is undefined at (0, 0) (section 8.1): the procedural environments guard the
  poles, and agree with their twins straight up and down;
- shader writes to storage buffers and images are incoherent (section 7.12): every compute
  dispatch whose output the CPU reads is followed by a memory barrier;
- a runaway per-pixel loop trips a GPU watchdog: the dipole's sum over the light map is bounded.

The refraction tracer and image-space chunks (refraction/traced.glsl, bvh.glsl, ray_triangle.glsl,
heightfield.glsl) are being rewritten and are not audited here yet.
"""
import re
from pathlib import Path

import numpy as np
import pytest

import glfx
from glfx import envmap as envmaps, glsl, shaderlib

ROOT = Path(__file__).resolve().parent.parent
LATER = {"refraction/traced.glsl", "refraction/bvh.glsl", "refraction/ray_triangle.glsl", "refraction/heightfield.glsl"}
CHUNKS = [n for n in shaderlib.chunk_names() if n not in LATER]


def _code(name):
    text = (shaderlib.SHADER_ROOT / name).read_text()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def _calls(text, fn):
    """Argument lists (top-level comma split) of every call of ``fn`` in ``text``."""
    for m in re.finditer(rf"\b{fn}\s*\(", text):
        depth, args, cur = 1, [], ""
        for ch in text[m.end():]:
            if ch == "(":
                depth += 1
            elif ch == ")":
                depth -= 1
                if depth == 0:
                    args.append(cur.strip())
                    break
            if ch == "," and depth == 1:
                args.append(cur.strip())
                cur = ""
            else:
                cur += ch
        yield args


def _number(s):
    try:
        return float(s.rstrip("f"))
    except ValueError:
        return None


def test_no_smoothstep_with_reversed_edges():
    bad = []
    for name in CHUNKS:
        for args in _calls(_code(name), "smoothstep"):
            if len(args) != 3:
                continue
            e0, e1 = args[0], args[1]
            a, b = _number(e0), _number(e1)
            reversed_literals = a is not None and b is not None and a >= b
            falling = re.fullmatch(rf"{re.escape(e0)}\s*-\s*[\d.]+", e1) is not None   # smoothstep(h, h - w, x)
            if reversed_literals or falling:
                bad.append(f"{name}: smoothstep({', '.join(args)})")
    assert not bad, bad


def test_two_argument_atan_is_guarded_at_the_origin():
    """Every atan(y, x) either sits under a guard (?:) or has an argument that is the length of a
    unit vector's other components (then (0, 0) needs the zero vector)."""
    bad = []
    for name in CHUNKS:
        for line in _code(name).splitlines():
            for args in _calls(line, "atan"):
                if len(args) == 2 and "?" not in line and not any(re.fullmatch(r"length\(.*\)|r", a) for a in args):
                    bad.append(f"{name}: {line.strip()}")
    assert not bad, bad


@pytest.mark.parametrize("name", ["env_studio", "env_sky"])
def test_procedural_environments_at_the_poles_match_their_twins(gl, name):
    d = np.array([[0, 1, 0], [0, -1, 0], [0, 1, -0.0], [1e-30, -1, 0], [0.0, 0.0, -1.0], [0.3, 0.0, 0.954]], np.float64)
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    got = glsl.evaluate(name, d=d.astype(np.float32))
    want = getattr(envmaps, name)(d.astype(np.float32).astype(np.float64))
    assert np.isfinite(got).all()
    np.testing.assert_allclose(got, want, rtol=2e-5, atol=2e-5)


def test_every_compute_output_read_on_the_cpu_follows_a_barrier():
    """``.run(`` of a compute shader, then ``.read()`` of what it wrote: a barrier in between."""
    missing = []
    for path in sorted((ROOT / "glfx").rglob("*.py")):
        text = path.read_text()
        for m in re.finditer(r"\b(\w+)\.run\(", text):
            if not re.search(rf"\b{m.group(1)}\s*=\s*(shaderlib\.compute|ctx\.compute_shader)", text):
                continue                                  # not a compute shader
            after = text[m.end():]
            read = re.search(r"\.read\(", after)
            if read is None:
                continue
            between = after[:read.start()]
            if not re.search(r"read_barrier\(|memory_barrier\(", between):
                line = text[:m.start()].count("\n") + 1
                missing.append(f"{path.relative_to(ROOT)}:{line}")
    assert not missing, missing


def test_the_dipole_sum_is_bounded(gl):
    scene = glfx.Scene(lights=[glfx.Light()], objects=[glfx.Object(glfx.meshes.sphere(1.0, 2), glfx.Translucent())])
    with pytest.raises(ValueError, match=r"sss_map_size=256.*watchdog.*<= 128"):
        glfx.plan(scene, sss="dipole", sss_map_size=256)
    assert "#elif SSS_MAP_SIZE > 128" in (shaderlib.SHADER_ROOT / "sss/dipole_lighting.glsl").read_text()
    glfx.plan(scene, sss="depth-map", sss_map_size=1024)    # the depth map reads one texel per pixel
