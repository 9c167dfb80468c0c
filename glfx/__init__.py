"""glfx: teach real-time transmittance effects, one slide at a time.

The public names of CONVENTIONS.md live here; everything heavy is imported lazily. This is the
package's entry: Python runs it before any module of glfx, so it is where the student edition is
applied (``GLFX_STUDENT_DIR``, at the bottom), and no module of the library imports the grader to
do it. ``glfx slides`` (:mod:`glfx.slides`) maps every slide to its code.
"""
from __future__ import annotations

import importlib
import os

from .version import __version__  # noqa: F401  (re-exported)

_LAZY = {
    "render": ("glfx.renderer", "render"),
    "plan": ("glfx.planner", "plan"),
    "Scene": ("glfx.scene", "Scene"),
    "Camera": ("glfx.scene", "Camera"),
    "Environment": ("glfx.scene", "Environment"),
    "Object": ("glfx.scene", "Object"),
    "Light": ("glfx.scene", "Light"),
    "Glass": ("glfx.materials", "Glass"),
    "Mirror": ("glfx.materials", "Mirror"),
    "Diffuse": ("glfx.materials", "Diffuse"),
    "Translucent": ("glfx.materials", "Translucent"),
    "Water": ("glfx.caustics", "Water"),
    "ShaderError": ("glfx.errors", "ShaderError"),
    "GlfxError": ("glfx.errors", "GlfxError"),
    "ContextError": ("glfx.errors", "ContextError"),
}
_SUBMODULES = {"optics", "glsl", "metrics", "meshes", "shaderlib", "context", "envmap", "planner",
               "renderer", "scene", "materials", "glasses", "reference", "bench", "imageio",
               "scenes", "scenefile", "tour", "thickness", "multiple_refraction", "caustics", "sss",
               "refraction", "fresnel", "dispersion", "absorption", "colour", "twin_specs", "slides", "live"}

__all__ = sorted(_LAZY) + sorted(_SUBMODULES)


def __getattr__(name):
    if name in _LAZY:
        mod, attr = _LAZY[name]
        value = getattr(importlib.import_module(mod), attr)
    elif name in _SUBMODULES:
        value = importlib.import_module(f"glfx.{name}")
    else:
        raise AttributeError(f"module 'glfx' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return __all__


# The student edition: GLFX_STUDENT_DIR names a folder of assignment files whose chunks replace
# glfx's in every program this process compiles, so the lessons and the glfx command render with
# them (glfx.grading.edition; a problem is a warning, never an import error). Applied here, at the
# package's entry, before any of its modules runs.
if os.environ.get("GLFX_STUDENT_DIR"):
    from .grading import edition as _edition
    _edition.apply_from_env()
