"""Headless OpenGL through EGL: one lazily created default context, explicit ones on request.

glfx shares a process with other GL users (pyrender, raw PyOpenGL, a second moderngl context, a
notebook's live view on another thread). Around every piece of its GL work :func:`use`

- makes glfx's context current and afterwards makes current again whatever EGL context was
  current before (the caller's context keeps working after any glfx call);
- holds the context's lock, so glfx can be called from several threads: GL work on one context
  runs one thread at a time (an EGL context can be current in one thread only), and each frame
  is bit-identical to the same frame rendered serially;
- refuses at once, with a :class:`ContextError`, in a process forked from one that had already
  started OpenGL (``os.fork``, ``multiprocessing``'s ``fork`` start method): the driver's worker
  threads do not survive a fork, so any GL call there would hang forever;
- notices a context whose EGL display was terminated under it (pyrender's
  ``OffscreenRenderer.delete()`` does that unless :mod:`glfx.compat_pyrender` patched it, which
  glfx does automatically when pyrender is imported): the default context is then re-created
  with a warning, an explicit one raises a :class:`ContextError` saying so.

:func:`close` releases a context and every GL object glfx keeps for it. :func:`limits` holds
the driver limits a scene or an option can exceed; :func:`check_limit` raises a
:class:`LimitError` naming the limit.
"""
from __future__ import annotations

import contextlib
import ctypes
import os
import threading
import warnings
import weakref

from .errors import ContextError, LimitError

REQUIRED_GL = 430  # storage buffers and atomics (k-buffer), compute shaders
INSTALL_HINT = (
    "glfx renders headlessly through EGL with Mesa. On Debian/Ubuntu install it with:\n"
    "    sudo apt-get install -y libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri\n"
    "then check with `glfx doctor`."
)
NEEDS = "compute shaders, shader storage buffers and atomics (k-buffer thickness, the traced reference)"

_default = None
_lock = threading.Lock()          # guards _default
_states: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
_states_lock = threading.Lock()
_close_hooks: list = []           # fn(ctx, release: bool): drop (and release) what is kept for ctx
_gl_pid = None                    # the process that started OpenGL through glfx
_forked = False                   # this process is a fork child (set by os.register_at_fork)
_fork_checked = False


# ----------------------------------------------------------------------------- EGL current state

class _Egl:
    """The few EGL entry points glfx needs to save and restore the current context (ctypes)."""
    DRAW, READ = 0x3059, 0x305A

    def __init__(self):
        lib = ctypes.CDLL("libEGL.so.1")
        vp = ctypes.c_void_p
        for name, args in (("eglGetCurrentContext", []), ("eglGetCurrentDisplay", []),
                           ("eglGetCurrentSurface", [ctypes.c_int])):
            fn = getattr(lib, name)
            fn.restype, fn.argtypes = vp, args
        lib.eglMakeCurrent.restype = ctypes.c_uint
        lib.eglMakeCurrent.argtypes = [vp, vp, vp, vp]
        self.lib = lib

    def current(self):
        """``(display, draw, read, context)`` current in this thread (``None``s when none)."""
        g = self.lib
        return (g.eglGetCurrentDisplay(), g.eglGetCurrentSurface(self.DRAW), g.eglGetCurrentSurface(self.READ),
                g.eglGetCurrentContext())

    def context(self):
        return self.lib.eglGetCurrentContext()

    def make_current(self, saved):
        dpy, draw, read, ctx = saved
        if ctx:
            self.lib.eglMakeCurrent(dpy, draw, read, ctx)


_egl_lib = None


def _egl():
    """The ctypes EGL, or ``None`` where libEGL cannot be loaded (then nothing is saved)."""
    global _egl_lib
    if _egl_lib is None:
        try:
            _egl_lib = _Egl()
        except (OSError, AttributeError):
            _egl_lib = False
    return _egl_lib or None


class _State:
    """What glfx knows about one context: its lock, owner process and EGL handle."""

    def __init__(self, handle, pid, owned):
        self.lock = threading.RLock()
        self.handle = handle      # EGLContext, or None for a context glfx cannot see through EGL
        self.pid = pid
        self.owned = owned        # created by glfx.context.create
        self.lost = None          # why the context can no longer be used
        self.generation = 0       # outermost use() blocks entered so far


def _state(ctx) -> _State:
    st = _states.get(ctx)
    if st is None:
        with _states_lock:
            st = _states.get(ctx)
            if st is None:
                st = _states[ctx] = _State(_probe_handle(ctx), os.getpid(), owned=False)
    return st


def _probe_handle(ctx):
    """The EGL handle of a context glfx did not create (made current once to read it)."""
    egl = _egl()
    if egl is None:
        return None
    saved = egl.current()
    ctx.mglo.__enter__()
    try:
        return egl.context()
    finally:
        ctx.mglo.__exit__(None, None, None)
        egl.make_current(saved)


# ----------------------------------------------------------------------------- fork

def _after_fork_in_child():
    global _forked, _fork_checked, _default, _lock, _states_lock
    _forked, _fork_checked = True, False
    _default = None           # a context made by the parent cannot be used here (see _check_fork)
    _lock, _states_lock = threading.Lock(), threading.Lock()   # another thread may have held them


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_after_fork_in_child)

_DRIVER_MARKS = ("_dri.so", "libgallium", "libnvidia-eglcore", "libnvidia-glcore", "libEGL_nvidia",
                 "amdgpu_dri", "libvulkan_lvp")


def _driver_loaded() -> bool:
    """Whether an OpenGL driver is mapped into this process (read from /proc/self/maps)."""
    try:
        with open("/proc/self/maps") as f:
            maps = f.read()
    except OSError:
        return False
    return any(m in maps for m in _DRIVER_MARKS)


def _fork_error(parent) -> ContextError:
    return ContextError(
        f"glfx cannot use OpenGL in this process: it was forked (os.fork, or multiprocessing's 'fork' "
        f"start method) from process {parent} after that process had started OpenGL, and the GPU driver's "
        "worker threads do not survive a fork, so any GL call here would hang forever. Start worker "
        "processes with multiprocessing.get_context('spawn') or 'forkserver', or render in the parent.")


def _check_fork(st=None):
    """Raise at once in a fork child that inherited a started driver (or the context ``st``)."""
    global _fork_checked
    pid = os.getpid()
    if st is not None and st.pid != pid:
        raise _fork_error(st.pid)
    if _forked and not _fork_checked:
        inherited = (_gl_pid is not None and _gl_pid != pid) or _driver_loaded()
        if inherited:
            raise _fork_error(_gl_pid if _gl_pid not in (None, pid) else os.getppid())
        _fork_checked = True


# ----------------------------------------------------------------------------- creation

def create(require: int = REQUIRED_GL):
    """Create a new standalone headless context (EGL backend).

    Parameters
    ----------
    require : int, default 430
        Minimum OpenGL version as ``major*100 + minor*10``.

    Returns
    -------
    moderngl.Context
        Release it with :func:`close` (which also frees what glfx keeps for it).

    Raises
    ------
    ContextError
        When EGL or Mesa is missing (the message says what to install), when the driver offers
        too old an OpenGL (the message names the version it offers), or in a process forked
        after OpenGL had started.
    """
    global _gl_pid
    try:
        import moderngl
    except ImportError as e:  # pragma: no cover - moderngl is a hard dependency
        raise ContextError(f"moderngl is not installed ({e}); pip install moderngl") from e
    _check_fork()
    from . import compat_pyrender
    compat_pyrender.apply_if_imported()
    egl = _egl()
    saved = egl.current() if egl else None
    try:
        ctx = moderngl.create_context(standalone=True, backend="egl", require=require)
    except Exception as e:  # glcontext raises bare Exceptions with terse texts
        raise _creation_error(moderngl, require, e) from e
    finally:
        _gl_pid = os.getpid() if _gl_pid is None else _gl_pid
    try:
        handle = egl.context() if egl else None   # glcontext leaves the new context current
        _ = ctx.info  # moderngl caches it on first read: read it while this context is current
        _ = ctx.extensions
    finally:
        ctx.mglo.__exit__(None, None, None)
        if egl:
            egl.make_current(saved)
    with _states_lock:
        _states[ctx] = _State(handle, os.getpid(), owned=True)
    return ctx


def _creation_error(moderngl, require, e) -> ContextError:
    """Say whether EGL is missing or the driver's OpenGL is too old (and which it offers)."""
    want = f"{require // 100}.{require % 100 // 10}"
    offered = None
    if "eglCreateContext" in str(e):
        for code in (460, 450, 440, 430, 420, 410, 400, 330):
            if code >= require:
                continue
            try:
                probe = moderngl.create_context(standalone=True, backend="egl", require=code)
            except Exception:  # noqa: BLE001 - not this version either
                continue
            try:
                offered = (probe.version_code, probe.info.get("GL_RENDERER", "?"))
            finally:
                probe.mglo.__exit__(None, None, None)
                probe.release()
            break
    if offered:
        code, renderer = offered
        return ContextError(
            f"this driver ({renderer}) offers OpenGL {code // 100}.{code % 100 // 10}; glfx needs {want} "
            f"({NEEDS}). With Mesa, unset GALLIUM_DRIVER (llvmpipe offers 4.5) or use a GPU driver; "
            "`glfx doctor` shows what was found.")
    if os.environ.get("GALLIUM_DRIVER") == "zink" and "eglInitialize" in str(e):
        return ContextError(f"could not create a headless OpenGL {want} context through EGL with GALLIUM_DRIVER=zink: "
                            f"{e}. zink needs a Vulkan driver (apt-get install mesa-vulkan-drivers), and takes a CPU "
                            "device (lavapipe) only with LIBGL_ALWAYS_SOFTWARE=1 set too.")
    return ContextError(f"could not create a headless OpenGL {want} context through EGL: {e}\n{INSTALL_HINT}")


def default():
    """The process's default context, created on first use (and again if its display was lost)."""
    global _default
    with _lock:
        if _default is not None:
            st = _state(_default)
            _check_fork(st)
            if st.lost is None and not _alive(_default, st):
                st.lost = ("its EGL display was terminated by another library (pyrender's "
                           "OffscreenRenderer.delete() does that unless glfx.compat_pyrender patched it)")
            if st.lost is not None:
                warnings.warn(f"glfx's default OpenGL context was lost ({st.lost}); glfx made a new one, "
                              "so GPU caches start empty", RuntimeWarning, stacklevel=3)
                _forget(_default, release=False)
                _default = None
        if _default is None:
            _default = create()
        return _default


def get(ctx=None):
    """``ctx`` if given, else the default context."""
    return ctx if ctx is not None else default()


def _alive(ctx, st) -> bool:
    """Whether ``ctx`` can still be made current (its display may have been terminated)."""
    import moderngl
    if isinstance(ctx.mglo, moderngl.InvalidObject):
        return False
    egl = _egl()
    if egl is None or st.handle is None:
        return True
    if not st.lock.acquire(blocking=False):
        return True           # another thread is using it right now (and waiting here could deadlock)
    try:
        saved = egl.current()
        if saved[3] == st.handle:
            return True
        ctx.mglo.__enter__()
        try:
            return egl.context() == st.handle
        finally:
            ctx.mglo.__exit__(None, None, None)
            egl.make_current(saved)
    finally:
        st.lock.release()


# ----------------------------------------------------------------------------- use

_depth = threading.local()


@contextlib.contextmanager
def use(ctx=None):
    """Make ``ctx`` (or the default context) current for the block; re-entrant, thread-safe.

    On leaving the outermost block the EGL context that was current before (another library's,
    or none) is current again. The context's lock is held for the block, so other threads using
    the same context wait; glfx work on one context is serialised.

    moderngl's own ``with ctx:`` is not re-entrant: leaving an inner block releases the context
    for the outer one too, so glfx only enters on the outermost level per context and thread.

    Raises
    ------
    ContextError
        In a fork child of a process that had started OpenGL, or when the context was released
        or its EGL display terminated.
    """
    ctx = get(ctx)
    st = _state(ctx)
    depths = _depth.__dict__.setdefault("d", {})
    key = id(ctx)
    n = depths.get(key, 0)
    egl = _egl() if st.handle is not None else None
    if n and (egl is None or egl.context() == st.handle):
        depths[key] = n + 1
        try:
            yield ctx
        finally:
            depths[key] = n
        return
    _check_fork(st)
    _check_usable(ctx, st)
    st.lock.acquire()
    saved = egl.current() if egl else None
    try:
        ctx.mglo.__enter__()
        if egl is not None and egl.context() != st.handle:
            st.lost = st.lost or "its EGL display was terminated by another library (pyrender's " \
                                 "OffscreenRenderer.delete() does that unless glfx.compat_pyrender patched it)"
            raise _lost_error(ctx, st)
    except BaseException:
        egl and egl.make_current(saved)
        st.lock.release()
        raise
    depths[key] = n + 1
    if n == 0:
        st.generation += 1
    try:
        yield ctx
    finally:
        depths[key] = n
        try:
            ctx.mglo.__exit__(None, None, None)
            if egl is not None:
                egl.make_current(saved)
        finally:
            st.lock.release()


current = use


def generation(ctx=None) -> int:
    """How many outermost :func:`use` blocks ``ctx`` has entered: GL objects last used in the
    current block (``generation(ctx)``) may still be in use and are never evicted."""
    return _state(get(ctx)).generation


def _check_usable(ctx, st):
    import moderngl
    if isinstance(ctx.mglo, moderngl.InvalidObject):
        st.lost = st.lost or "it was released"
        _forget(ctx, release=False)
        raise _lost_error(ctx, st)
    if st.lost is not None:
        raise _lost_error(ctx, st)


def _lost_error(ctx, st) -> ContextError:
    fix = ("glfx.render() without ctx= makes a new default context" if ctx is _default or st.owned
           else "create a new one")
    return ContextError(f"this OpenGL context cannot be used any more: {st.lost}. Use glfx.context.create() "
                        f"for a new context ({fix}).")


# ----------------------------------------------------------------------------- lifetime

def on_close(fn):
    """Register ``fn(ctx, release)``: drop what a module keeps for ``ctx`` (and, when ``release``
    is true, release its GL objects; ``ctx`` is current then). Returns ``fn``."""
    if fn not in _close_hooks:
        _close_hooks.append(fn)
    return fn


def _forget(ctx, release: bool):
    for fn in list(_close_hooks):
        try:
            fn(ctx, release)
        except Exception:  # noqa: BLE001 - one module's cleanup must not stop the others'
            if release:
                raise


def close(ctx=None) -> None:
    """Release ``ctx`` (default: the default context) and every GL object glfx keeps for it
    (compiled programs, meshes, maps, render targets, the default renderer).

    A later :func:`default` makes a new default context. Closing a closed context does nothing.
    """
    global _default
    import moderngl
    with _lock:
        if ctx is None:
            ctx = _default
            if ctx is None:
                return
        if ctx is _default:
            _default = None
    st = _state(ctx)
    if isinstance(ctx.mglo, moderngl.InvalidObject) or st.lost is not None or st.pid != os.getpid():
        _forget(ctx, release=False)   # nothing can be released through a lost context
        st.lost = st.lost or "it was closed"
        return
    with use(ctx):
        _forget(ctx, release=True)
    with st.lock:
        ctx.release()
        st.lost = "it was closed"


# ----------------------------------------------------------------------------- information and limits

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


#: The driver limits a scene or an option can exceed, with the minimum GL 4.3 guarantees.
LIMITS = {
    "GL_MAX_TEXTURE_SIZE": 16384,                  # GL 4.3 minimum
    "GL_MAX_CUBE_MAP_TEXTURE_SIZE": 16384,
    "GL_MAX_VIEWPORT_DIMS": (16384, 16384),
    "GL_MAX_FRAMEBUFFER_WIDTH": 16384,
    "GL_MAX_FRAMEBUFFER_HEIGHT": 16384,
    "GL_MAX_RENDERBUFFER_SIZE": 16384,
    "GL_MAX_SHADER_STORAGE_BLOCK_SIZE": 1 << 24,   # 16 MiB
    "GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS": 0,
    "GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS": 8,
    "GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS": 8,
    "GL_MAX_TEXTURE_IMAGE_UNITS": 16,
    "GL_MAX_VERTEX_TEXTURE_IMAGE_UNITS": 16,
    "GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS": 96,
    "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS": 1024,
    "GL_MAX_VERTEX_UNIFORM_COMPONENTS": 1024,
    "GL_MAX_COMPUTE_WORK_GROUP_COUNT": (65535, 65535, 65535),
}
_limits: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def limits(ctx=None) -> dict:
    """The driver limits of :data:`LIMITS` for ``ctx``, read once (a dict tests may patch).

    A limit the driver does not report is taken at the GL 4.3 minimum.
    """
    ctx = get(ctx)
    d = _limits.get(ctx)
    if d is None:
        with use(ctx):
            i = ctx.info
        d = {k: i.get(k) if i.get(k) is not None else v for k, v in LIMITS.items()}
        _limits[ctx] = d
    return d


def check_limit(ctx, name: str, needed, what: str, hint: str = "") -> None:
    """Raise :class:`LimitError` when ``needed`` exceeds the driver limit ``name``.

    Parameters
    ----------
    ctx : moderngl.Context or None
    name : str
        A key of :data:`LIMITS`, e.g. ``"GL_MAX_SHADER_STORAGE_BLOCK_SIZE"``.
    needed : int
        What the scene or option asks for, in the limit's unit.
    what : str
        What asks for it, e.g. ``"the k-buffer of 1024x1024 pixels x 32 layers"``.
    hint : str, optional
        What to change.
    """
    limit = limits(ctx)[name]
    limit = min(limit) if isinstance(limit, (tuple, list)) else limit
    if needed > limit:
        unit = " bytes" if name.endswith("BLOCK_SIZE") else ""
        raise LimitError(f"{what} needs {_fmt(needed, unit)}, more than this driver's {name} = {_fmt(limit, unit)}"
                         + (f"; {hint}" if hint else ""), limit=name, needed=needed, available=limit)


def _fmt(v, unit):
    if unit and v >= 1 << 20:
        return f"{v / (1 << 20):.4g} MiB"
    return f"{v}{unit}"


def _glsl_version(code: int) -> str:
    """The GLSL version a core context of GL ``code`` supports (GL 3.3 and later: same number)."""
    return f"{code // 100}.{code % 100 // 10}0" if code >= 330 else {320: "1.50", 310: "1.40", 300: "1.30"}.get(code, "?")


def _egl_vendor():
    """EGL vendor and version strings through ctypes, e.g. ``"Mesa Project (EGL 1.5)"``.

    Tries the default display, then Mesa's surfaceless platform (what a headless machine has);
    ``None`` when libEGL cannot be queried.
    """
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
    read_barrier(ctx)
    got = np.frombuffer(buf.read(), "f4")
    cs.release()
    buf.release()
    if not np.array_equal(got, [0, 2, 4, 6]):
        raise RuntimeError(f"compute shader wrote {got}")


GL_SHADER_STORAGE_BARRIER_BIT = 0x2000
GL_BUFFER_UPDATE_BARRIER_BIT = 0x200
GL_TEXTURE_FETCH_BARRIER_BIT = 0x8
GL_TEXTURE_UPDATE_BARRIER_BIT = 0x100
GL_SHADER_IMAGE_ACCESS_BARRIER_BIT = 0x20
GL_FRAMEBUFFER_BARRIER_BIT = 0x400


def read_barrier(ctx) -> None:
    """``glMemoryBarrier`` before reading shader-written storage buffers or images on the CPU
    (GL 4.3 section 7.12: incoherent writes are visible to buffer reads only after
    GL_BUFFER_UPDATE_BARRIER_BIT, to texture reads after GL_TEXTURE_UPDATE_BARRIER_BIT)."""
    ctx.memory_barrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT)


def shader_barrier(ctx) -> None:
    """``glMemoryBarrier`` between a pass whose shaders write storage buffers or images and a pass
    whose shaders read them (as storage, images or textures)."""
    ctx.memory_barrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT
                       | GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT)


def _timer(ctx):
    q = ctx.query(time=True)
    with q:
        ctx.finish()
    _ = q.elapsed


def require_gl() -> bool:
    """True when tests must fail (not skip) without a context: ``GLFX_REQUIRE_GL=1``."""
    return os.environ.get("GLFX_REQUIRE_GL", "") not in ("", "0", "false", "no")


def _install_compat():
    from . import compat_pyrender
    compat_pyrender.apply_if_imported()


_install_compat()


def gpu_alloc(what, nbytes, make, hint=""):
    """``make()``, turning the driver's refusal (out of memory, an incomplete framebuffer) into a
    LimitError that says what could not be allocated and how big it was."""
    import moderngl
    from .errors import LimitError
    try:
        return make()
    except moderngl.Error as e:
        size = f"{nbytes / 2**30:.3g} GiB" if nbytes >= 2**30 else f"{nbytes / 2**20:.3g} MiB"
        raise LimitError(f"{what} needs {size} of GPU memory and this driver could not allocate it "
                         f"({str(e).strip()[:120]})" + (f"; {hint}" if hint else ""),
                         limit="GPU memory", needed=nbytes) from None
