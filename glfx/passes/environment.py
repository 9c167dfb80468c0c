"""Environment passes: make the map the options ask for, and draw the background.

``envmap`` pass: upload the scene's map, or convert it on the GPU (any source kind to a
lat-long, cube or sphere map), cached by (environment, target kind, size, view for sphere maps).
``background`` pass: the environment seen through every pixel.
"""
from __future__ import annotations

import numpy as np

from .. import envmaps
from ..planner import Effect, Pass, register_effect
from ..renderer import executor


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


@register_effect
class EnvironmentEffect(Effect):
    """Every render reads an environment; its lookup kind is a define of every program."""
    name = "environment"
    order = 0

    def applies_to_scene(self, scene, opts):
        return True

    def scene_passes(self, scene, opts):
        env = scene.environment
        kind, size = env_target(scene, opts)
        passes = []
        if kind != "procedural":
            same = env.kind == kind and (kind != "latlong" or True)
            how = (f"upload the {env.kind} map" if same else
                   f"convert the {env.kind} environment to a {kind} map on the GPU"
                   + (f" ({size}x{size} per face)" if kind == "cube" else
                      f" ({2 * size}x{size})" if kind == "latlong" else f" ({size}x{size}, for this view)"))
            passes.append(Pass("envmap", "envmap", how, params={"source": env.kind, "target": kind, "size": size},
                               writes=("env",), defines=envmaps.glsl_defines(env.kind, env.name)))
        passes.append(Pass("background", "background", "draw the environment behind everything",
                           defines=envmaps.glsl_defines(kind, env.name), reads=("env",), writes=("color",)))
        return passes

    def applies(self, scene, index, obj, opts):
        return True

    def defines(self, scene, index, obj, opts):
        kind, _ = env_target(scene, opts)
        return envmaps.glsl_defines(kind, scene.environment.name)


# ----------------------------------------------------------------------------- executors

def source_texture(frame, env):
    """The scene's own map on the GPU (cached by environment identity)."""
    ctx = frame.ctx
    up = {"latlong": envmaps.upload_latlong, "cube": envmaps.upload_cube, "sphere": envmaps.upload_sphere}[env.kind]
    return frame.cache.get(("env-src", env.uid), lambda: up(ctx, env.data))


def bind_env(frame, prog, unit=0, resource="env"):
    """Bind the environment the planner prepared to ``u_env`` (and ``u_env_view``)."""
    r = frame.res.get(resource)
    if r is None:
        return
    if "u_env" in prog:
        r["tex"].use(unit)
        prog["u_env"].value = unit
    if "u_env_view" in prog and r.get("view") is not None:
        frame.set_uniforms(prog, u_env_view=r["view"])


def fullscreen(frame, prog):
    vao = frame.cache.get(("fullscreen-vao", id(prog)), lambda: frame.ctx.vertex_array(prog, []))
    vao.render(frame.ctx.TRIANGLES, vertices=3)


def _bake(frame, p, source):
    """Render the source environment into the target map described by ``p.params``."""
    ctx = frame.ctx
    target, size = p.params["target"], p.params["size"]
    src_defines = p.defines
    tmp = {"env": {"tex": source}} if source is not None else {}
    view = frame.view if target == "sphere" else None
    saved = frame.res.get("env")
    frame.res.update(tmp)
    try:
        if target == "latlong":
            tex = ctx.texture((2 * size, size), 4, dtype="f4")
            prog = frame.program("programs/fullscreen.vert", "programs/bake_latlong.frag", defines=src_defines)
            _draw_into(frame, prog, tex, (2 * size, size))
            tex.repeat_x, tex.repeat_y = True, False
        elif target == "sphere":
            tex = ctx.texture((size, size), 4, dtype="f4")
            prog = frame.program("programs/fullscreen.vert", "programs/bake_sphere.frag", defines=src_defines)
            _draw_into(frame, prog, tex, (size, size), u_target_view=frame.view)
            tex.repeat_x = tex.repeat_y = False
        elif target == "cube":
            tex = ctx.texture_cube((size, size), 4, dtype="f4")
            prog = frame.program("programs/fullscreen.vert", "programs/bake_cube.frag", defines=src_defines)
            face_tex = ctx.texture((size, size), 4, dtype="f4")
            for face, (ma, s, t) in enumerate(envmaps.CUBE_FACES):
                _draw_into(frame, prog, face_tex, (size, size), u_face_major=ma, u_face_s=s, u_face_t=t)
                copy_to_cube_face(ctx, face_tex, tex, face)
            face_tex.release()
        else:
            raise ValueError(f"unknown environment target {target!r}")
    finally:
        if saved is None:
            frame.res.pop("env", None)
        else:
            frame.res["env"] = saved
    tex.build_mipmaps()
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    return {"tex": tex, "view": view, "kind": target}


def copy_to_cube_face(ctx, src, cube, face):
    """GPU copy of the 2D RGBA32F texture ``src`` into face ``face`` (GL order) of ``cube``."""
    from .. import shaderlib
    cs = shaderlib.compute(ctx, "programs/copy_to_cube.comp")
    src.bind_to_image(0, read=True, write=False)
    cube.bind_to_image(1, read=False, write=True)
    cs["u_face"].value = face
    w, h = src.size
    cs.run((w + 7) // 8, (h + 7) // 8, 1)
    ctx.memory_barrier()


def _draw_into(frame, prog, tex, size, **uniforms):
    fbo = frame.ctx.framebuffer([tex])
    _draw_fbo(frame, prog, fbo, size, **uniforms)
    fbo.release()


def _draw_fbo(frame, prog, fbo, size, **uniforms):
    fbo.use()
    frame.ctx.viewport = (0, 0) + tuple(size)
    frame.ctx.disable(frame.ctx.DEPTH_TEST | frame.ctx.CULL_FACE | frame.ctx.BLEND)
    bind_env(frame, prog)
    frame.set_uniforms(prog, u_target_size=(float(size[0]), float(size[1])), **uniforms)
    fullscreen(frame, prog)


@executor("envmap")
def run_envmap(frame, p):
    env = frame.scene.environment
    target, size = p.params["target"], p.params["size"]
    if env.kind == target and env.kind != "sphere":
        frame.res["env"] = {"tex": source_texture(frame, env), "view": None, "kind": target}
        return
    source = None if env.kind == "procedural" else source_texture(frame, env)
    key = ("env-baked", env.uid, target, size) + ((tuple(np.round(frame.view, 9).ravel()),) if target == "sphere" else ())
    if env.kind == "sphere" and target == "sphere":
        frame.res["env"] = {"tex": source_texture(frame, env), "view": frame.view, "kind": "sphere"}
        return
    frame.res["env"] = frame.cache.get(key, lambda: _bake(frame, p, source))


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
