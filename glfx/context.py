"""Headless OpenGL through EGL: one lazily created default context, explicit ones on request.

glfx makes its own context current (``with ctx:``) around every piece of GL work, so it can
share a process with other GL users such as pyrender or a second moderngl context.
"""
from __future__ import annotations

import contextlib
import os
import threading

from .errors import ContextError

REQUIRED_GL = 430  # storage buffers and atomics (k-buffer), compute shaders
INSTALL_HINT = (
    "glfx renders headlessly through EGL with Mesa. On Debian/Ubuntu install it with:\n"
    "    sudo apt-get install -y libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri\n"
    "then check with `glfx doctor`."
)

_default = None
_lock = threading.Lock()


def create(require: int = REQUIRED_GL):
    """Create a new standalone headless context (EGL backend).

    Parameters
    ----------
    require : int, default 430
        Minimum OpenGL version as ``major*100 + minor*10``.

    Returns
    -------
    moderngl.Context

    Raises
    ------
    ContextError
        When EGL or Mesa is missing or the driver offers too old an OpenGL; the message says
        what to install.
    """
    try:
        import moderngl
    except ImportError as e:  # pragma: no cover - moderngl is a hard dependency
        raise ContextError(f"moderngl is not installed ({e}); pip install moderngl") from e
    try:
        ctx = moderngl.create_context(standalone=True, backend="egl", require=require)
    except Exception as e:  # glcontext raises bare Exceptions with terse texts
        raise ContextError(f"could not create a headless OpenGL {require // 100}.{require % 100 // 10} "
                           f"context through EGL: {e}\n{INSTALL_HINT}") from e
    with use(ctx):
        _ = ctx.info  # moderngl caches it on first read: read it while this context is current
    return ctx


def default():
    """The process's default context, created on first use."""
    global _default
    with _lock:
        if _default is None:
            _default = create()
        return _default


def get(ctx=None):
    """``ctx`` if given, else the default context."""
    return ctx if ctx is not None else default()


_depth = threading.local()


@contextlib.contextmanager
def use(ctx=None):
    """Make ``ctx`` (or the default context) current for the block; re-entrant.

    moderngl's own ``with ctx:`` is not: leaving an inner block releases the context for the
    outer one too, so glfx only enters on the outermost level per context and thread.
    """
    ctx = get(ctx)
    depths = _depth.__dict__.setdefault("d", {})
    n = depths.get(id(ctx), 0)
    depths[id(ctx)] = n + 1
    try:
        if n == 0:
            with ctx:
                yield ctx
        else:
            yield ctx
    finally:
        depths[id(ctx)] = n


current = use


def info(ctx=None) -> dict:
    """Renderer, version and vendor strings of ``ctx``."""
    ctx = get(ctx)
    with use(ctx):  # GL strings read from a context that is not current are empty
        i = ctx.info
    out = {"renderer": i.get("GL_RENDERER"), "version": i.get("GL_VERSION"),
           "vendor": i.get("GL_VENDOR"), "glsl": _glsl_version(ctx.version_code),
           "version_code": ctx.version_code, "max_texture_size": i.get("GL_MAX_TEXTURE_SIZE"),
           "max_viewport": i.get("GL_MAX_VIEWPORT_DIMS")}
    out["egl_vendor"] = _egl_vendor()
    return out


def _glsl_version(code: int) -> str:
    """The GLSL version a core context of GL ``code`` supports (GL 3.3 and later: same number)."""
    return f"{code // 100}.{code % 100 // 10}0" if code >= 330 else {320: "1.50", 310: "1.40", 300: "1.30"}.get(code, "?")


def _egl_vendor():
    """EGL vendor and version strings through ctypes, e.g. ``"Mesa Project (EGL 1.5)"``.

    Tries the default display, then Mesa's surfaceless platform (what a headless machine has);
    ``None`` when libEGL cannot be queried.
    """
    import ctypes
    try:
        egl = ctypes.CDLL("libEGL.so.1")
    except OSError:
        return None
    egl.eglGetDisplay.restype = ctypes.c_void_p
    egl.eglGetDisplay.argtypes = [ctypes.c_void_p]
    egl.eglInitialize.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    egl.eglQueryString.restype = ctypes.c_char_p
    egl.eglQueryString.argtypes = [ctypes.c_void_p, ctypes.c_int]
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    displays = [egl.eglGetDisplay(None)]
    addr = egl.eglGetProcAddress(b"eglGetPlatformDisplayEXT")
    if addr:
        get_platform = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)(addr)
        displays.append(get_platform(0x31DD, None, None))  # EGL_PLATFORM_SURFACELESS_MESA
    for dpy in displays:
        if dpy and egl.eglInitialize(dpy, None, None):
            vendor, version = egl.eglQueryString(dpy, 0x3053), egl.eglQueryString(dpy, 0x3054)  # VENDOR, VERSION
            if vendor:
                return vendor.decode() + (f" (EGL {version.decode()})" if version else "")
    return None


def capabilities(ctx=None) -> list[tuple[str, bool, str]]:
    """Check each capability the lessons need. Returns ``(name, ok, detail)`` rows."""
    ctx = get(ctx)
    rows = []
    with use(ctx):
        rows.append(("OpenGL >= 4.3", ctx.version_code >= 430, str(ctx.version_code)))
        rows.append(_try("float render targets (RGBA32F)", lambda: _float_target(ctx)))
        rows.append(_try("cube maps (RGB32F, seamless)", lambda: ctx.texture_cube((4, 4), 3, dtype="f4").release()))
        rows.append(_try("geometry shaders", lambda: _geometry(ctx)))
        rows.append(_try("compute shaders", lambda: _compute(ctx)))
        rows.append(_try("timer queries", lambda: _timer(ctx)))
        rows.append(_try("depth textures", lambda: ctx.depth_texture((4, 4)).release()))
    return rows


def _try(name, fn):
    try:
        fn()
        return (name, True, "ok")
    except Exception as e:  # noqa: BLE001 - the doctor reports whatever failed
        return (name, False, str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__)


def _float_target(ctx):
    import numpy as np
    tex = ctx.texture((4, 4), 4, dtype="f4")
    fbo = ctx.framebuffer([tex])
    fbo.use()
    fbo.clear(1.5, -2.0, 1e6, 1.0)
    data = np.frombuffer(fbo.read(components=4, dtype="f4"), "f4")
    fbo.release()
    tex.release()
    if not np.allclose(data[:4], [1.5, -2.0, 1e6, 1.0]):
        raise RuntimeError(f"float target read back {data[:4]}")


def _geometry(ctx):
    prog = ctx.program(
        vertex_shader="#version 330\nvoid main(){gl_Position=vec4(0);}",
        geometry_shader="#version 330\nlayout(points) in; layout(points, max_vertices=1) out;"
                        "void main(){gl_Position=gl_in[0].gl_Position; EmitVertex();}",
        fragment_shader="#version 330\nout vec4 c; void main(){c=vec4(1);}")
    prog.release()


def _compute(ctx):
    import numpy as np
    cs = ctx.compute_shader("#version 430\nlayout(local_size_x=4) in;"
                            "layout(std430, binding=0) buffer B { float v[]; };"
                            "void main(){ v[gl_GlobalInvocationID.x] = float(gl_GlobalInvocationID.x) * 2.0; }")
    buf = ctx.buffer(reserve=16)
    buf.bind_to_storage_buffer(0)
    cs.run(1)
    got = np.frombuffer(buf.read(), "f4")
    cs.release()
    buf.release()
    if not np.array_equal(got, [0, 2, 4, 6]):
        raise RuntimeError(f"compute shader wrote {got}")


def _timer(ctx):
    q = ctx.query(time=True)
    with q:
        ctx.finish()
    _ = q.elapsed


def require_gl() -> bool:
    """True when tests must fail (not skip) without a context: ``GLFX_REQUIRE_GL=1``."""
    return os.environ.get("GLFX_REQUIRE_GL", "") not in ("", "0", "false", "no")
