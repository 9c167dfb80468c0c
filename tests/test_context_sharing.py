"""glfx beside other GL users, threads and forked processes.

- the EGL context current before a glfx call is current after it (another moderngl context,
  pyrender's, raw PyOpenGL's);
- pyrender's ``OffscreenRenderer.delete()`` (which terminates the shared EGL display unless
  patched) leaves glfx rendering the same, finite image, with nothing asked of the user, and
  pyrender still renders after glfx; a display terminated under glfx is noticed and the default
  context re-created;
- renders from several threads on the default context are bit-identical to serial ones;
- a process forked after OpenGL started gets a ContextError at once (never a hang), and one
  forked before works.
"""
import ctypes
import os
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import glfx
from glfx import context, scenes
from glfx.errors import ContextError

EGL = ctypes.CDLL("libEGL.so.1")
EGL.eglGetCurrentContext.restype = ctypes.c_void_p


def current_egl_context():
    return EGL.eglGetCurrentContext()


def run_child(code, timeout=120, env=None):
    """Run ``code`` in a fresh interpreter (so imports happen in the order the test says)."""
    e = {**os.environ, **(env or {})}
    e.pop("PYOPENGL_PLATFORM", None)
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout, env=e)


# ----------------------------------------------------------------------------- the caller's context

def test_the_callers_moderngl_context_stays_current(gl):
    scene = scenes.builtin("sphere")
    other = context.create()
    other.mglo.__enter__()                 # the caller's own context is current, outside glfx
    try:
        mine = current_egl_context()
        assert mine
        img = glfx.render(scene, 24, 24)
        assert current_egl_context() == mine
        # and its GL calls still reach it, without entering it again
        fbo = other.simple_framebuffer((4, 4))
        fbo.use()
        fbo.clear(0.0, 1.0, 0.0, 1.0)
        assert fbo.read()[:3] == b"\x00\xff\x00"
        fbo.release()
    finally:
        other.mglo.__exit__(None, None, None)
    context.close(other)
    assert np.isfinite(img).all() and img.any()


def test_no_context_current_stays_so(gl):
    glfx.render(scenes.builtin("sphere"), 16, 16)
    assert not current_egl_context()


def test_nested_use_of_two_contexts_restores_each(gl):
    other = context.create()
    with context.use(gl):
        a = current_egl_context()
        with context.use(other):
            b = current_egl_context()
            with context.use(gl):
                assert current_egl_context() == a
            assert current_egl_context() == b
        assert current_egl_context() == a
    assert a != b
    context.close(other)


# ----------------------------------------------------------------------------- pyrender

PYRENDER_SCENE = """
    import numpy as np, trimesh
    def pyrender_image(pyrender):
        s = pyrender.Scene(ambient_light=[1.0, 1.0, 1.0])
        s.add(pyrender.Mesh.from_trimesh(trimesh.creation.icosphere()))
        s.add(pyrender.PerspectiveCamera(yfov=1.0), pose=np.array(
            [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 3], [0, 0, 0, 1.0]]))
        r = pyrender.OffscreenRenderer(32, 32)
        color, depth = r.render(s)
        return r, color
"""


@pytest.mark.parametrize("order", ["glfx-first", "pyrender-first"])
def test_pyrender_delete_leaves_glfx_working_without_any_setup(gl, order):
    code = PYRENDER_SCENE + f"""
    import os
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    if {order!r} == "pyrender-first":
        np.infty = np.inf                       # what pyrender 0.1.45 needs under numpy 2
        import pyrender
    import glfx
    scene = glfx.scenes.builtin("sphere")
    before = glfx.render(scene, 32, 32)
    import pyrender
    r, color = pyrender_image(pyrender)
    assert color[16, 16].any(), "pyrender drew nothing"
    r.delete()                                  # unpatched, this terminates the shared EGL display
    after = glfx.render(scene, 32, 32)
    assert np.isfinite(after).all() and after.any()
    assert np.array_equal(after, before), np.abs(after - before).max()
    r2, color2 = pyrender_image(pyrender)       # and pyrender still works after glfx
    assert np.array_equal(color2, color)
    # raw PyOpenGL on pyrender's current context works after a glfx call
    from OpenGL import GL
    glfx.render(scene, 16, 16)
    assert GL.glGetString(GL.GL_VERSION)
    r2.delete()
    print("ok")
    """
    r = run_child(code)
    assert r.returncode == 0 and "ok" in r.stdout, r.stdout + r.stderr


def test_a_terminated_display_is_noticed_and_the_default_context_re_made(gl):
    code = """
    import ctypes, warnings, numpy as np, glfx
    from glfx import context
    from glfx.errors import ContextError
    scene = glfx.scenes.builtin("sphere")
    before = glfx.render(scene, 32, 32)
    explicit = context.create()
    glfx.render(scene, 16, 16, ctx=explicit)
    # what an unpatched library does: terminate the EGL display glfx's contexts live on
    egl = ctypes.CDLL("libEGL.so.1")
    egl.eglGetCurrentDisplay.restype = ctypes.c_void_p
    with context.use():
        dpy = egl.eglGetCurrentDisplay()
    egl.eglTerminate.argtypes = [ctypes.c_void_p]
    egl.eglTerminate(ctypes.c_void_p(dpy))
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        after = glfx.render(scene, 32, 32)
    assert any("was lost" in str(x.message) for x in w), [str(x.message) for x in w]
    assert np.array_equal(after, before)
    try:
        glfx.render(scene, 16, 16, ctx=explicit)
    except ContextError as e:
        assert "terminated" in str(e), e
        print("ok")
    """
    r = run_child(code)
    assert r.returncode == 0 and "ok" in r.stdout, r.stdout + r.stderr


# ----------------------------------------------------------------------------- threads

def _jobs():
    sphere = scenes.builtin("sphere")
    return [(sphere, {}), (scenes.builtin("prism"), {"dispersion": "spectral", "wavelengths": 8}),
            (scenes.builtin("torus"), {"refraction": "two-interface"}), (sphere, {"fresnel": "schlick"}),
            (scenes.builtin("mirror_diffuse"), {})]


def test_threads_render_bit_identical_frames(gl):
    jobs = _jobs()
    serial = [glfx.render(s, 40, 32, **o) for s, o in jobs]
    results, errors = {}, []

    def worker(t):
        try:
            for rep in range(3):
                for j, (s, o) in enumerate(jobs):
                    results[(t, rep, j)] = glfx.render(s, 40, 32, **o)
        except Exception as e:  # noqa: BLE001 - collected and reported below
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(t,)) for t in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(300)
    assert not errors, errors
    assert len(results) == 4 * 3 * len(jobs)
    for (t, rep, j), img in results.items():
        assert np.array_equal(img, serial[j]), f"thread {t}, repeat {rep}, job {j} differs from the serial frame"


def test_glsl_evaluate_from_threads(gl):
    cos = np.linspace(0, 1, 4096)
    want = glfx.glsl.evaluate("fresnel_exact", cos_i=cos, n1=1.0, n2=1.5)
    got, errors = [None] * 4, []

    def worker(i):
        try:
            got[i] = glfx.glsl.evaluate("fresnel_exact", cos_i=cos, n1=1.0, n2=1.5)
        except Exception as e:  # noqa: BLE001
            errors.append(e)
    ts = [threading.Thread(target=worker, args=(i,)) for i in range(4)]
    [t.start() for t in ts]
    [t.join(120) for t in ts]
    assert not errors, errors
    for g in got:
        np.testing.assert_array_equal(g, want)


# ----------------------------------------------------------------------------- fork

def _render_in_child():
    import glfx
    return glfx.render(glfx.scenes.builtin("sphere"), 16, 16).mean()


def test_a_forked_pool_gets_a_clear_error_at_once(gl):
    import multiprocessing as mp
    glfx.render(scenes.builtin("sphere"), 16, 16)
    t0 = time.perf_counter()
    with mp.get_context("fork").Pool(1) as pool:
        res = pool.apply_async(_render_in_child)
        with pytest.raises(ContextError, match=r"forked.*spawn"):
            res.get(timeout=60)             # a hang would time out here
    assert time.perf_counter() - t0 < 30


def test_os_fork_child_raises_at_once_and_exits(gl):
    code = """
    import os, sys, time, glfx
    from glfx.errors import ContextError
    scene = glfx.scenes.builtin("sphere")
    glfx.render(scene, 16, 16)
    pid = os.fork()
    if pid == 0:
        t0 = time.perf_counter()
        try:
            glfx.render(scene, 16, 16)
            os._exit(3)
        except ContextError as e:
            os._exit(0 if "forked" in str(e) and time.perf_counter() - t0 < 5 else 4)
    t0 = time.time()
    while time.time() - t0 < 60:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            print("child", os.waitstatus_to_exitcode(status))
            break
        time.sleep(0.05)
    else:
        os.kill(pid, 9)
        print("child hung")
    print("parent still renders", glfx.render(scene, 16, 16).any())
    """
    r = run_child(code)
    assert "child 0" in r.stdout and "parent still renders True" in r.stdout, r.stdout + r.stderr


def test_a_pool_forked_before_any_gl_work_renders():
    code = """
    import multiprocessing as mp, numpy as np
    import glfx                      # imported, but no context yet
    def job(i):
        return glfx.render(glfx.scenes.builtin("sphere"), 16, 16)
    if __name__ == "__main__":
        with mp.get_context("fork").Pool(2) as pool:
            a, b = pool.map(job, [0, 1], chunksize=1)
        here = job(0)
        assert np.array_equal(a, here) and np.array_equal(b, here)
        print("ok")
    """
    r = run_child(code, timeout=180)
    assert r.returncode == 0 and "ok" in r.stdout, r.stdout + r.stderr


# ----------------------------------------------------------------------------- versions

def test_a_gl_3_3_driver_is_named_with_what_glfx_needs(tmp_path):
    r = subprocess.run([sys.executable, "-c", "import sys; from glfx.cli import main; sys.exit(main())", "doctor"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120,
                       env={**os.environ, "GALLIUM_DRIVER": "softpipe"})
    assert r.returncode == 1, r.stdout + r.stderr
    assert "offers OpenGL 3.3; glfx needs 4.3" in r.stderr
    assert "softpipe" in r.stderr and "apt-get" not in r.stderr and "Traceback" not in r.stderr
