"""glfx: teach real-time transmittance effects, one slide at a time.

The public names of CONVENTIONS.md live here; everything heavy is imported lazily.
"""
from __future__ import annotations

import importlib

__version__ = "0.1.0"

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
    "Translucent": ("glfx.translucent", "Translucent"),
    "ShaderError": ("glfx.errors", "ShaderError"),
    "GlfxError": ("glfx.errors", "GlfxError"),
    "ContextError": ("glfx.errors", "ContextError"),
}
_SUBMODULES = {"optics", "glsl", "metrics", "meshes", "shaderlib", "context", "envmaps", "planner",
               "renderer", "scene", "materials", "glasses", "reference", "bench", "imageio",
               "scenes", "scenefile", "tour", "thickness", "refraction", "caustics", "sss", "translucent", "live"}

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
