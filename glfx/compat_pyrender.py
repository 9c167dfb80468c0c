"""pyrender 0.1.45 in a numpy 2 process, headless, beside glfx: the one place for the workarounds.

glfx applies them itself, whichever is imported first: :func:`install_hook` (run when
:mod:`glfx.context` is imported) patches pyrender as it is imported, and every new glfx context
patches a pyrender imported earlier (:func:`apply_if_imported`). Nothing is asked of the user.

- pyrender picks its GL platform from ``PYOPENGL_PLATFORM`` when it is first imported, and
  PyOpenGL binds to it on import: without a display (headless) ``egl`` is set before either is
  imported (a user's own choice is kept).
- pyrender 0.1.45 uses ``np.infty``, removed in numpy 2.0: the alias is restored.
- pyrender 0.1.45 pins PyOpenGL 3.1.0 (the ``test`` extra installs it).
- Both pyrender and glfx make their own EGL context current; glfx's ``context.use()`` makes
  glfx's current around every piece of its GL work and the caller's current again afterwards,
  and pyrender's renderer makes its own current at each ``render()``, so the two alternate.
- pyrender's ``OffscreenRenderer.delete()`` calls ``eglTerminate`` on the EGL display, which
  is the same display glfx's context lives on (both use EGL device 0): that would destroy
  glfx's context. The patched ``delete_context`` destroys only pyrender's own context. (Should
  something else terminate the display, glfx notices and makes a new default context.)
"""
from __future__ import annotations

import importlib.abc
import importlib.machinery
import os
import sys

_PATCHED = "_glfx_patched"


def _prepare_import():
    """Before pyrender is imported: numpy 2's missing alias, and EGL when there is no display."""
    import numpy as np
    if not hasattr(np, "infty"):
        np.infty = np.inf
    if "OpenGL" not in sys.modules and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")


def patch(egl_module) -> None:
    """Patch pyrender's EGL platform module so that deleting a renderer keeps the display."""
    cls = getattr(egl_module, "EGLPlatform", None)
    if cls is not None and not getattr(cls, _PATCHED, False):
        cls.delete_context = _delete_context_only
        setattr(cls, _PATCHED, True)


def apply_if_imported() -> bool:
    """Patch pyrender if it was imported before glfx; returns whether its EGL platform is patched."""
    mod = sys.modules.get("pyrender.platforms.egl")
    if mod is not None:
        patch(mod)
        return True
    install_hook()
    return False


class _Loader(importlib.abc.Loader):
    """Wraps pyrender's own loader: prepares the import, then patches the loaded module."""

    def __init__(self, inner, after):
        self.inner, self.after = inner, after

    def __getattr__(self, name):          # get_source, is_package, ... as pyrender's own loader
        return getattr(self.inner, name)

    def create_module(self, spec):
        return self.inner.create_module(spec)

    def exec_module(self, module):
        if module.__name__ == "pyrender":
            _prepare_import()
        self.inner.exec_module(module)
        if self.after:
            self.after(module)


class _Finder(importlib.abc.MetaPathFinder):
    """Finds ``pyrender`` and ``pyrender.platforms.egl`` like the path finder does, then wraps
    their loaders (everything else is left to the other finders)."""

    NAMES = {"pyrender": None, "pyrender.platforms.egl": patch}

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in self.NAMES:
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        spec.loader = _Loader(spec.loader, self.NAMES[fullname])
        return spec


_finder = _Finder()


def install_hook() -> None:
    """Patch pyrender whenever it is imported later in this process (idempotent)."""
    if _finder not in sys.meta_path:
        sys.meta_path.insert(0, _finder)


def import_pyrender():
    """Import and return ``pyrender`` configured for headless EGL rendering.

    Raises
    ------
    ImportError
        If pyrender is not installed (``pip install "glfx[test]"``), or OpenGL was already
        imported with another platform.
    """
    platform = os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    if platform != "egl":
        raise ImportError(f"PYOPENGL_PLATFORM is {platform!r}; pyrender must use 'egl' headlessly beside glfx")
    _prepare_import()
    try:
        import pyrender
        from pyrender.platforms import egl
    except ImportError as e:
        raise ImportError(f"pyrender is needed for the cross-checks: pip install 'glfx[test]' ({e})") from e
    patch(egl)
    return pyrender


def _delete_context_only(self):
    """pyrender's EGLPlatform.delete_context without ``eglTerminate`` (see the module notes)."""
    from OpenGL.EGL import EGL_NO_CONTEXT, EGL_NO_SURFACE, eglDestroyContext, eglMakeCurrent
    if self._egl_display is not None and self._egl_context is not None:
        eglMakeCurrent(self._egl_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT)
        eglDestroyContext(self._egl_display, self._egl_context)
        self._egl_context = None
    self._egl_display = None


def camera_pose(camera) -> "np.ndarray":
    """pyrender camera-to-world pose of a :class:`glfx.Camera` (both look down -Z of view space)."""
    import numpy as np
    return np.linalg.inv(camera.view_matrix())


def render_depth_normals(mesh, camera, width, height, transform=None, znear=0.05, zfar=100.0):
    """Render ``mesh`` with pyrender's OffscreenRenderer: linear depth and world normals.

    Normals are passed to pyrender as per-vertex float colours ``(n + 1) / 2`` of ``mesh``'s own
    vertex normals turned into world space, and drawn unlit (``RenderFlags.FLAT``), so they come
    back quantised to 8 bits and averaged over pyrender's 4 MSAA samples. Its depth is one of
    those samples (a depth blit cannot average), up to about 0.4 px from the pixel centre.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Drawn with its ``vertex_normals``.
    camera : glfx.Camera
    width, height : int
        Pixels, > 0.
    transform : (4, 4) array, optional
        Object to world.
    znear, zfar : float
        pyrender's clip planes, world units.

    Returns
    -------
    (depth, normal)
        ``depth`` (H, W) float32 linear eye depth, 0 where empty; ``normal`` (H, W, 3) float32.
    """
    import numpy as np
    pr = import_pyrender()
    t = np.eye(4) if transform is None else np.asarray(transform, np.float64)
    n = np.asarray(mesh.vertex_normals, np.float64) @ np.linalg.inv(t[:3, :3])  # rows: (N^-T n)^T
    n = (n / np.linalg.norm(n, axis=1, keepdims=True)).astype(np.float32)
    colors = np.hstack([(n + 1) / 2, np.ones((len(n), 1), np.float32)])
    prim = pr.Primitive(positions=np.asarray(mesh.vertices, np.float32), normals=n,
                        indices=np.asarray(mesh.faces, np.uint32), color_0=colors,
                        material=pr.MetallicRoughnessMaterial(baseColorFactor=[1.0, 1.0, 1.0, 1.0]))
    scene = pr.Scene(bg_color=[0.0, 0.0, 0.0, 0.0], ambient_light=[1.0, 1.0, 1.0])
    scene.add(pr.Mesh([prim]), pose=t)
    cam = pr.PerspectiveCamera(yfov=np.radians(camera.fov_y), aspectRatio=width / height, znear=znear, zfar=zfar)
    scene.add(cam, pose=camera_pose(camera))
    r = pr.OffscreenRenderer(width, height)
    try:
        color, depth = r.render(scene, flags=pr.RenderFlags.FLAT)
    finally:
        r.delete()
    normal = color[..., :3].astype(np.float32) / 255.0 * 2 - 1
    return depth.astype(np.float32), normal
