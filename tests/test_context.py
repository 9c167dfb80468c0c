"""The headless context: lazily created once, re-entrant ``use()``, coexistence with another
context, the capability checks, and a clear install hint when EGL is missing."""
import os
import subprocess
import sys

import numpy as np
import pytest

import glfx
from glfx import context
from glfx.errors import ContextError


def test_default_is_created_once(gl):
    assert context.default() is gl is context.get()
    assert gl.version_code >= context.REQUIRED_GL


def test_use_is_re_entrant(gl):
    with context.use(gl):
        with context.use(gl):
            pass
        # leaving the inner block must not release the context for the outer one
        buf = gl.buffer(np.arange(4, dtype="f4").tobytes())
        np.testing.assert_array_equal(np.frombuffer(buf.read(), "f4"), np.arange(4))
        buf.release()


def test_a_second_context_and_glfx_alternate(gl):
    scene = glfx.scenes.builtin("sphere")
    before = glfx.render(scene, 24, 24)
    other = context.create()
    with context.use(other):
        fbo = other.simple_framebuffer((8, 8))
        fbo.use()
        fbo.clear(1.0, 0.0, 0.0, 1.0)
        assert fbo.read()[:3] == b"\xff\x00\x00"
    np.testing.assert_array_equal(glfx.render(scene, 24, 24), before)
    with context.use(other):
        fbo.release()
    other.release()


def test_info_names_renderer_version_and_egl(gl):
    i = context.info(gl)
    assert i["renderer"] and i["version"] and i["glsl"].startswith(f"{gl.version_code // 100}.")
    assert i["max_texture_size"] >= 2048
    assert i["egl_vendor"], "EGL vendor could not be queried"


def test_every_capability_the_lessons_need_is_present(gl):
    rows = context.capabilities(gl)
    names = " ".join(r[0] for r in rows)
    for need in ("float render targets", "cube maps", "geometry shaders", "compute shaders", "timer queries"):
        assert need in names
    missing = [r for r in rows if not r[1]]
    assert not missing, missing


@pytest.mark.parametrize("value,want", [("1", True), ("yes", True), ("0", False), ("", False), ("false", False)])
def test_require_gl_reads_the_environment(monkeypatch, value, want):
    monkeypatch.setenv("GLFX_REQUIRE_GL", value)
    assert context.require_gl() is want


def test_too_new_a_gl_version_names_the_version_offered(gl):
    with pytest.raises(ContextError, match=r"offers OpenGL 4\.\d; glfx needs 9\.9") as e:
        context.create(require=990)
    assert "apt-get" not in str(e.value)         # the driver is there: installing EGL would not help


@pytest.mark.parametrize("argv", [["doctor"], ["render", "sphere", "--out", "x.png"]])
def test_missing_egl_gives_the_install_hint_not_a_traceback(tmp_path, argv):
    env = {**os.environ, "GLCONTEXT_LINUX_LIBEGL": str(tmp_path / "no-such-libEGL.so")}
    r = subprocess.run([sys.executable, "-c", "import sys; from glfx.cli import main; sys.exit(main())", *argv],
                       cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "apt-get install -y libegl1" in r.stderr
    assert "Traceback" not in r.stderr


# ----------------------------------------------------------------------------- lifetimes

def _rss_mib():
    return int(open("/proc/self/statm").read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def test_a_slider_over_an_option_keeps_programs_and_memory_bounded(gl, monkeypatch):
    """Every distinct wavelengths (or march_steps, trace_depth, ...) compiles a program: the
    cache keeps the PROGRAM_CACHE_LIMIT most recent, so memory stops growing."""
    from glfx import shaderlib
    monkeypatch.setattr(shaderlib, "PROGRAM_CACHE_LIMIT", 6)
    scene = glfx.scenes.builtin("prism")
    first = glfx.render(scene, 16, 16, dispersion="spectral", wavelengths=2)
    evicted, rss = shaderlib.stats["evicted"], {}
    for n in range(3, 43):
        img = glfx.render(scene, 16, 16, dispersion="spectral", wavelengths=n)
        assert np.isfinite(img).all() and img.any()
        assert shaderlib.cached_programs(gl) <= 6
        if n in (14, 42):
            rss[n] = _rss_mib()
    assert shaderlib.stats["evicted"] - evicted >= 30
    # unbounded, 28 more programs would hold about 30 MiB here (4.8 MB each on a bigger shader)
    assert rss[42] - rss[14] < 12, rss
    # an evicted program is compiled again and gives the same frame
    np.testing.assert_array_equal(glfx.render(scene, 16, 16, dispersion="spectral", wavelengths=2), first)


def test_close_frees_what_glfx_keeps_for_a_context(gl):
    from glfx import renderer, shaderlib
    ctx = context.create()
    scene = glfx.scenes.builtin("sphere")
    img = glfx.render(scene, 16, 16, ctx=ctx)
    r = renderer.default_renderer(ctx)
    assert shaderlib.cached_programs(ctx) > 0 and r.cache.items
    context.close(ctx)
    assert id(ctx) not in shaderlib._cache and not r.cache.items and r.closed
    assert not any(k[0] == id(ctx) for k in shaderlib._requests)
    with pytest.raises(ContextError, match="closed"):
        glfx.render(scene, 16, 16, ctx=ctx)
    context.close(ctx)                                  # twice is harmless
    np.testing.assert_array_equal(glfx.render(scene, 16, 16), img)   # the default is untouched


def test_closing_the_default_context_makes_a_new_one(gl, monkeypatch):
    from glfx import renderer
    scene = glfx.scenes.builtin("sphere")
    img = glfx.render(scene, 16, 16)
    monkeypatch.setattr(context, "_default", context.create())   # the session's own default stays open
    own = renderer.Renderer()
    own.render(scene, 16, 16)
    with renderer.Renderer(context.create()) as mine:   # a renderer is a context manager
        mine.render(scene, 16, 16)
        assert mine.cache.items
    assert mine.closed and not mine.cache.items
    context.close(mine.ctx)
    context.close()
    assert own.closed
    new = context.default()
    assert new is not gl
    np.testing.assert_array_equal(glfx.render(scene, 16, 16), img)
    assert context.default() is new
    context.close()


def test_a_context_released_behind_glfx_is_a_clear_error(gl):
    from glfx import shaderlib
    ctx = context.create()
    glfx.render(glfx.scenes.builtin("sphere"), 16, 16, ctx=ctx)
    ctx.release()                                       # not through glfx.context.close
    with pytest.raises(ContextError, match="released"):
        glfx.render(glfx.scenes.builtin("sphere"), 16, 16, ctx=ctx)
    assert id(ctx) not in shaderlib._cache               # and glfx let go of its programs


@pytest.mark.parametrize("option,values,extra", [
    ("march_steps", (3, 5, 7, 9), {"refraction": "wyman"}),
    ("trace_depth", (2, 3, 4, 5), {"refraction": "traced"}),
    ("peel_layers", (2, 3, 5, 6), {"thickness": "peel"}),
    ("sss_map_size", (9, 10, 11, 12), {"sss": "depth-map"}),
])
def test_sliders_over_each_compiled_option_stay_bounded(gl, monkeypatch, option, values, extra):
    from glfx import shaderlib
    monkeypatch.setattr(shaderlib, "PROGRAM_CACHE_LIMIT", 3)
    scene = glfx.scenes.builtin("torus")
    if option == "sss_map_size":
        scene = glfx.Scene(lights=[glfx.Light()], objects=[glfx.Object(glfx.meshes.sphere(1.0, 2), glfx.Translucent())])
    sizes = []
    for v in values:
        assert np.isfinite(glfx.render(scene, 16, 16, envmap="procedural" if option == "sss_map_size" else "latlong",
                                       **{option: v}, **extra)).all()
        sizes.append(shaderlib.cached_programs(gl))
    assert sizes[-1] <= sizes[1], sizes        # bounded: no program per value kept for ever
