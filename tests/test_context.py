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
