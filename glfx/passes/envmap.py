"""Environment passes: make the map the options ask for, and draw the background.

``envmap`` pass: upload the scene's map, or convert it on the GPU (any source kind to a
lat-long, cube or sphere map), cached by (environment, target kind, size, view for sphere maps).
``background`` pass: the environment seen through every pixel.
"""
from __future__ import annotations

import numpy as np

from .envmap_bake import bake, glsl_defines, upload
from ..planner import Effect, Option, Pass, register_effect
from ..renderer import executor

ENVMAP = Option("envmap", "latlong", ("latlong", "cube", "sphere", "procedural"),
                doc="how the environment is looked up; 'procedural' evaluates a procedural environment exactly")
ENVMAP_SIZE = Option("envmap_size", 512, low=4, high=8192, kind=int,
                     doc="lat-long height / sphere size when a map is baked")
CUBE_SIZE = Option("cube_size", 256, low=2, high=4096, kind=int, doc="cube face size in texels")


def env_target(scene, opts):
    """``(kind, size)`` of the map that shaders will read, from the scene and options."""
    src = scene.environment.kind
    want = opts["envmap"]
    if want == "procedural":
        if src != "procedural":
            raise ValueError("envmap='procedural' evaluates a procedural environment exactly; this scene's "
                             f"environment is a {src} map (use envmap='latlong', 'cube' or 'sphere')")
        return "procedural", 0
    if want == "cube":
        return "cube", opts["cube_size"]
    return want, opts["envmap_size"]


def background_pass(scene, opts) -> Pass:
    """The pass that draws the environment behind everything (into ``color``)."""
    kind, _ = env_target(scene, opts)
    return Pass("background", "background", "draw the environment behind everything",
                defines=glsl_defines(kind, scene.environment.name), reads=("env",), writes=("color",))


@register_effect
class EnvironmentEffect(Effect):
    """Every render reads an environment; its lookup kind is a define of every program."""
    name = "environment"
    order = 0
    options = (ENVMAP, ENVMAP_SIZE, CUBE_SIZE)

    def applies_to_scene(self, scene, opts):
        return True

    def scene_passes(self, scene, opts):
        env = scene.environment
        kind, size = env_target(scene, opts)
        passes = []
        if kind != "procedural":
            same = env.kind == kind
            how = (f"upload the {env.kind} map at its own resolution (sizes apply to conversions)" if same else
                   f"convert the {env.kind} environment to a {kind} map on the GPU"
                   + (f" ({size}x{size} per face)" if kind == "cube" else
                      f" ({2 * size}x{size})" if kind == "latlong" else f" ({size}x{size}, for this view)"))
            passes.append(Pass("envmap", "envmap", how, params={"source": env.kind, "target": kind, "size": size},
                               writes=("env",), defines=glsl_defines(env.kind, env.name)))
        return passes + [background_pass(scene, opts)]

    def applies(self, scene, index, obj, opts):
        return True

    def defines(self, scene, index, obj, opts):
        kind, _ = env_target(scene, opts)
        return glsl_defines(kind, scene.environment.name)


# ----------------------------------------------------------------------------- executors

def source_texture(frame, env):
    """The scene's own map on the GPU (cached by environment identity)."""
    return frame.cache.get(("env-src", env.uid), lambda: upload(frame.ctx, env))


def bind_env(frame, prog, unit=0, resource="env"):
    """Bind the environment map ``frame.res[resource]`` to ``u_env`` (and ``u_env_view``)."""
    r = frame.res.get(resource)
    if r is None:
        return
    if "u_env" in prog:
        r["tex"].use(unit)
        prog["u_env"].value = unit
    if "u_env_view" in prog and r.get("view") is not None:
        frame.set_uniforms(prog, u_env_view=r["view"])


def fullscreen(frame, prog):
    from ..renderer import check_samplers
    vao = frame.cache.get(("fullscreen-vao", id(prog)), lambda: frame.ctx.vertex_array(prog, []))
    check_samplers(prog)
    vao.render(frame.ctx.TRIANGLES, vertices=3)


def _view_key(view):
    return () if view is None else (tuple(np.round(view, 9).ravel()),)


@executor("envmap")
def run_envmap(frame, p):
    """Upload the scene's map, or bake the map the options ask for (cached by environment,
    target kind, size, and the view for sphere maps). An uploaded sphere map is read in the
    current camera's view space."""
    env = frame.scene.environment
    target, size = p.params["target"], p.params["size"]
    view = frame.view if target == "sphere" else None
    if env.kind == target:
        frame.res["env"] = {"tex": source_texture(frame, env), "view": view, "kind": target}
        return
    source = None if env.kind == "procedural" else source_texture(frame, env)
    source_view = frame.view if env.kind == "sphere" else None
    key = ("env-baked", env.uid, target, size) + _view_key(view) + _view_key(source_view)
    tex = frame.cache.get(key, lambda: bake(frame.ctx, env, target, size, view=view, source_tex=source,
                                                    source_view=source_view))
    frame.res["env"] = {"tex": tex, "view": view, "kind": target}


@executor("background")
def run_background(frame, p):
    ctx = frame.ctx
    color = frame.target("color")
    frame.res["color"] = color
    color["fbo"].use()
    ctx.viewport = (0, 0, frame.width, frame.height)
    color["fbo"].clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
    prog = frame.program("programs/fullscreen.vert", "programs/background.frag", defines=p.defines)
    bind_env(frame, prog)
    frame.set_uniforms(prog)
    fullscreen(frame, prog)
