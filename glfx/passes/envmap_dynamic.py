"""Dynamic cube maps: the slide's "generated in real time" (Greene 1986's cube, rendered per frame).

A distant environment cannot show the other objects of a scene in a glass or a mirror. A
dynamic cube map renders the background and the other objects (with their own materials)
into the six faces of a cube from the object's centre, with 90-degree cameras whose up vectors
follow PHYSICS.md section 9, and that object's surface program reads it instead of the scene's
map (``ENVMAP_TYPE_CUBE``, resource ``env_dynamic[i]``).

Option ``dynamic_cube``: ``"on"`` gives every glass or mirror object one; ``"auto"`` (default)
only when the scene has other objects for it to see; ``"off"`` never. Face size: ``cube_size``.

Approximations: the cube is seen from the centre, so reflections of nearby objects have
parallax error (they are exact only for points at the centre); other objects are drawn with
the scene's own map and a single interface, without the screen-space resources of the main
camera (thickness for absorption, image-space refraction) and without nested dynamic maps.
"""
from __future__ import annotations

import numpy as np

from .. import envmap
from .envmap_bake import copy_to_cube_face
from ..materials import Glass, Mirror
from ..planner import Effect, Pass, register_effect
from ..renderer import EXECUTORS, Frame, executor
from ..scene import Camera, Scene

#: Defines of another object's surface pass that read main-camera resources; dropped (with
#: the object's own lookup kind) when that object is drawn into a dynamic cube map.
_VIEW_DEPENDENT = ("ENVMAP_TYPE_", "ENV_PROCEDURAL", "THICKNESS_", "REFRACTION_")


def wants_dynamic_cube(scene, index, opts) -> bool:
    """True when object ``index`` gets a dynamic cube map under ``opts["dynamic_cube"]``."""
    if not isinstance(scene.objects[index].material, (Glass, Mirror)):
        return False
    if isinstance(scene.objects[index].material, Glass) and opts["refraction"] == "traced":
        return False            # the tracer sees the other objects themselves
    mode = opts["dynamic_cube"]
    return mode == "on" or (mode == "auto" and len(scene.objects) > 1)


@register_effect
class DynamicCubeEffect(Effect):
    """A glass or mirror object reads a cube map rendered from its centre each frame."""
    name = "dynamic_cube"
    order = 50

    def applies(self, scene, index, obj, opts):
        return wants_dynamic_cube(scene, index, opts)

    def defines(self, scene, index, obj, opts):
        d = {f"ENVMAP_TYPE_{k}": False for k in ("LATLONG", "SPHERE", "PROCEDURAL")}
        d.update(ENVMAP_TYPE_CUBE=True, ENV_PROCEDURAL=None)
        return d

    def params(self, scene, index, obj, opts):
        return {"env_resource": f"env_dynamic[{index}]"}

    def object_passes(self, scene, index, obj, opts):
        n, size = len(scene.objects) - 1, opts["cube_size"]
        return [Pass(f"dynamic_cube[{index}]", "dynamic_cube",
                     f"render the background and {n} other object(s) into a {size}x{size} cube map from "
                     f"object {index}'s centre, for its reflection and refraction",
                     object=index, params={"size": size}, reads=("env",), writes=(f"env_dynamic[{index}]",))]


class FaceFrame(Frame):
    """A frame that renders one cube face: a 90-degree camera at ``eye`` looking along the
    face's major axis, with its own render targets and the parent's environment map."""

    def __init__(self, parent, eye, face, size):
        major, up = np.asarray(envmap.CUBE_FACES[face][0], float), envmap.CUBE_UP[face]
        cam = Camera(eye=tuple(eye), target=tuple(eye + major), up=up, fov_y=90.0)
        scene = Scene(camera=cam, environment=parent.scene.environment, objects=parent.scene.objects)
        super().__init__(parent.renderer, scene, parent.plan, size, size)
        self.res = {"env": parent.res["env"]} if "env" in parent.res else {}

    def target(self, name, *args, **kwargs):
        return super().target(f"dynamic_cube/{name}", *args, **kwargs)


def _as_seen_from_outside(p):
    """A copy of another object's surface pass that needs no main-camera resources."""
    from dataclasses import replace
    defines = {k: v for k, v in p.defines.items() if not k.startswith(_VIEW_DEPENDENT)}
    if defines.get("MATERIAL_GLASS"):
        defines["REFRACTION_SINGLE"] = True
    if defines.pop("SSS_DEPTH_MAP", None) or defines.pop("SSS_DIPOLE", None):
        defines["SSS_WRAP"] = True      # the light-space maps are textures of the main frame
    params = {k: v for k, v in p.params.items() if k not in ("textures", "env_resource")}
    return replace(p, defines=defines, params=params)


@executor("dynamic_cube")
def run_dynamic_cube(frame, p):
    """Render the six faces (background, then the other objects) and copy them into the cube."""
    ctx, i, size = frame.ctx, p.object, p.params["size"]
    background = frame.plan.find("background")
    if not background:
        raise RuntimeError("a dynamic cube map needs the plan's background pass")
    bg = background[0]
    env_defines = bg.defines
    others = [_as_seen_from_outside(q) for q in frame.plan.find("surface") if q.object != i]
    for q in others:
        q.defines.update(env_defines)
    cube = frame.cache.get(("dynamic-cube", frame.scene.objects[i].uid, size),
                           lambda: ctx.texture_cube((size, size), 4, dtype="f4"))
    centre = frame.scene.objects[i].centre()
    for face in range(6):
        sub = FaceFrame(frame, centre, face, size)
        EXECUTORS["background"](sub, bg)
        for q in others:
            EXECUTORS["surface"](sub, q)
        copy_to_cube_face(ctx, sub.res["color"]["tex"], cube, face)
    cube.build_mipmaps()
    cube.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    frame.res[f"env_dynamic[{i}]"] = {"tex": cube, "view": None, "kind": "cube"}
