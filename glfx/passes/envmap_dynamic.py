"""Dynamic cube maps: the slide's "generated in real time" (Greene 1986's cube, rendered per frame).

A distant environment cannot show the other objects of a scene in a glass or a mirror. A
dynamic cube map renders the background and the other objects (with their own materials)
into the six faces of a cube from the object's centre, with 90-degree cameras whose up vectors
follow PHYSICS.md section 9, and that object's surface program reads it instead of the scene's
map (``ENVMAP_TYPE_CUBE``, resource ``env_dynamic[i]``).

Option ``dynamic_cube``: ``"on"`` gives every glass or mirror object one, drawing every other
object; ``"auto"`` (default) pays only for what can be seen (:mod:`glfx.visibility`, a
conservative test from the objects' boxes): an object gets a cube only when another object may be
seen from it and the camera may see it, and its cube draws only the objects that may be seen from
it (one hidden behind an opaque box is left out; under ``refraction="layered"`` a glass object's cube
leaves out the other glass, which its march sees in the layers of all glass, so a scene of glass
alone needs no cube there); ``"off"`` never. The plan's notes say what was
left out and why (``glfx plan``). What ``"auto"`` drops as hidden changes no pixel that ``"on"``
would draw, except that an object with nothing to see reads the environment itself rather than a
cube of it (the same light, without the cube's texel filtering). Leaving the layered glass out
of the cube is not exact but closer to the traced reference: on ``sphere_capsule`` (320x240,
``envmap="procedural"``, 4 layers, 4 px steps) SSIM against traced depth 16 rose from 0.961 to
0.989 and the frame cost fell by 40 % (the march's escaping rays no longer meet a single-interface
copy of the other object in the cube). Face size: ``cube_size``.

Approximations: the cube is seen from the centre, so reflections of nearby objects have
parallax error (they are exact only for points at the centre). Option ``cube_parallax``
(``"boxes"``, default) corrects it for the opaque solid boxes drawn into the cube (a table, a
pool floor): each lookup starts where the ray leaves the glass (the entry point for the single
interface, which knows no exit: right for an opaque thing inside the glass such as the pool's
floor in its water, approximate elsewhere; the exit an image-space mode found, the march's last
interface for layered, the surface point for reflections) and reads the cube in the direction from its centre to where the
ray meets the nearest box (``envmap/cube_local.glsl``; Bjorke 2004, GPU Gems ch. 19; Lagarde &
Zanuttini 2012), or along the ray where it meets none; the mip level follows the uncorrected
direction. Exact for a box seen alone (an index-1 ball on a table shows the table as drawn
directly, to the cube's resolution: tests/test_scenes_dynamic_cube.py); other shapes are not
proxies, and a ray that misses every box still sees them from the centre. ``"off"``: the plain
lookup, as the slide's. A mirror reads from its surface point the same way. The other objects are drawn as
the planner plans them for a cube face (:func:`glfx.planner.plan_object` with ``cube=True``):
each effect declares how it looks there (:meth:`glfx.planner.Effect.in_cube`): the screen-space
resources of the main camera do not exist in a cube face, so image-space and traced refraction
become a single interface, Green's light-space maps become wrap lighting, and no nested dynamic
maps are made; view-independent resources (a mesh's local thickness, a floor's caustic map) are
planned before the cube and used as they are. An absorbing glass object keeps its absorption:
its view-ray thickness is measured in each face, from the cube's centre (:func:`face_passes`),
so a red glass seen through a clear one stays red (issue 13: without it, green and blue over
the objects of ``sphere_capsule`` were 1.1-1.5 times the traced reference's).
"""
from __future__ import annotations

import numpy as np

from .. import envmap, visibility
from ..materials import Glass, Mirror
from ..planner import Effect, Option, Pass, plan_object, register_effect
from ..renderer import executor
from ..scene import Camera
from .envmap import background_pass
from .envmap_bake import copy_to_cube_face

DYNAMIC_CUBE = Option("dynamic_cube", "auto", ("auto", "on", "off"),
                      doc="render a cube map from each glass or mirror object's centre "
                          "('auto': only where another object can be seen from it and the camera can see it)")


CUBE_PARALLAX = Option("cube_parallax", "boxes", ("boxes", "off"),
                       doc="read a dynamic cube map parallax-corrected against the opaque boxes drawn into it "
                           "(a table, a pool floor: where the ray meets them, not as if they were far away); "
                           "'off': from the cube's centre, as the slide's")


def proxy_boxes(scene, index, opts) -> list:
    """The opaque solid boxes (:func:`glfx.visibility.solid_box`) drawn into object ``index``'s
    dynamic cube map, as ``(world -> box 4x4, lo, hi)``: the proxies of its parallax correction
    (none under ``cube_parallax="off"``)."""
    if opts["cube_parallax"] == "off":
        return []
    out = []
    for j in cube_decision(scene, index, opts)[1]:
        b = visibility.solid_box(scene.objects[j])
        if b is not None:
            out.append(b)
    return out


def _candidate(scene, index, opts) -> bool:
    if not isinstance(scene.objects[index].material, (Glass, Mirror)):
        return False
    if isinstance(scene.objects[index].material, Glass) and opts["refraction"] == "traced":
        return False            # the tracer sees the other objects themselves
    return opts["dynamic_cube"] != "off"


def cube_decision(scene, index, opts):
    """``(cube, drawn, why)`` for object ``index`` under ``opts["dynamic_cube"]``: whether it gets
    a dynamic cube map, the objects drawn into it, and why anything is left out (None when
    nothing is; else a sentence for the plan). ``"on"``: a cube drawing every other object."""
    if not _candidate(scene, index, opts):
        return False, [], None
    others = [j for j in range(len(scene.objects)) if j != index]
    if opts["dynamic_cube"] == "on":
        return True, others, None
    me = visibility.label(scene, index)
    if not others:
        return False, [], f"{me} gets no dynamic cube map: it is alone in the scene (the environment is all it shows)"
    if not visibility.camera_sees(scene, index):
        k = visibility.hidden_by(scene, "camera", index)
        return False, [], (f"{me} gets no dynamic cube map: the camera cannot see it ({visibility.label(scene, k)}, "
                           "an opaque box, hides it)")
    seen = visibility.seen_from(scene, index)
    why = [f"{visibility.label(scene, j)} is hidden from it by {visibility.label(scene, seen[j])}"
           for j in others if seen[j] is not None]
    drawn = [j for j in others if seen[j] is None]
    if isinstance(scene.objects[index].material, Glass) and opts["refraction"] == "layered":
        layered = [j for j in drawn if isinstance(scene.objects[j].material, Glass)
                   and visibility.camera_sees(scene, j)]     # the glass captured into the layers
        drawn = [j for j in drawn if j not in layered]
        if layered:     # the march crosses their own layers: a cube would show them a second time
            why.append(", ".join(visibility.label(scene, j) for j in layered)
                       + " is seen through the glass layers (refraction='layered'), not the cube")
    hidden = "; ".join(why)
    if not drawn:
        return False, [], f"{me} gets no dynamic cube map: no other object needs one ({hidden})"
    if hidden:
        return True, drawn, f"{me}'s dynamic cube map leaves out what it need not draw: {hidden}"
    return True, drawn, None


def wants_dynamic_cube(scene, index, opts) -> bool:
    """True when object ``index`` gets a dynamic cube map under ``opts["dynamic_cube"]``
    (:func:`cube_decision`)."""
    return cube_decision(scene, index, opts)[0]


@register_effect
class DynamicCubeEffect(Effect):
    """A glass or mirror object reads a cube map rendered from its centre each frame."""
    name = "dynamic_cube"
    order = 50
    options = (DYNAMIC_CUBE, CUBE_PARALLAX)

    def applies(self, scene, index, obj, opts):
        return wants_dynamic_cube(scene, index, opts)

    def in_cube(self, scene, index, obj, opts):
        return False            # no nested dynamic maps

    def plan_notes(self, scene, opts):
        """What ``dynamic_cube="auto"`` left out and why (:func:`cube_decision`; nothing for a
        scene of one object, which never has a cube under "auto": defaults are not noted), and the
        cost that grows faster than the scene: ``k`` cube maps, each drawing the objects it can
        see into six faces, are ``6 k (n - 1)`` object draws a frame where every object sees every
        other, quadratic in the number of objects (measured: ``glfx bench --scaling objects``)."""
        n = len(scene.objects)
        decisions = [cube_decision(scene, i, opts) for i in range(n)]
        notes = [d[2] for d in decisions if d[2]] if n >= 2 and opts["dynamic_cube"] == "auto" else []
        cubes = [d for d in decisions if d[0]]
        if len(cubes) >= 2:
            drawn = sum(len(d[1]) for d in cubes)
            notes.append(f"cost: {len(cubes)} dynamic cube maps x 6 faces, drawing {drawn} objects in all "
                         f"(at most {n - 1} each) = {6 * drawn} object draws a frame, quadratic in the number of "
                         "objects (glfx bench --scaling objects measures it); dynamic_cube='off' or "
                         "refraction='traced' avoids it")
        return notes

    def defines(self, scene, index, obj, opts):
        d = {f"ENVMAP_TYPE_{k}": False for k in ("LATLONG", "SPHERE", "PROCEDURAL")}
        d.update(ENVMAP_TYPE_CUBE=True, ENV_PROCEDURAL=None, ENV_LOCAL_BOXES=len(proxy_boxes(scene, index, opts)) or None)
        return d

    def params(self, scene, index, obj, opts):
        p = {"env_resource": f"env_dynamic[{index}]"}
        boxes = proxy_boxes(scene, index, opts)
        if boxes:       # the lookups of a cube map from the object's centre, corrected against these
            p.update(u_env_centre=tuple(float(x) for x in scene.objects[index].centre()),
                     u_env_box_rows=np.concatenate([b[0][:3] for b in boxes]),
                     u_env_box_lo=np.array([b[1] for b in boxes]), u_env_box_hi=np.array([b[2] for b in boxes]))
        return p

    def object_passes(self, scene, index, obj, opts):
        drawn, size = cube_decision(scene, index, opts)[1], opts["cube_size"]
        boxes = proxy_boxes(scene, index, opts)
        n, left = len(drawn), len(scene.objects) - 1 - len(drawn)
        before, faces = [], [background_pass(scene, opts)]
        for j in drawn:
            pre, surface = plan_object(scene, j, opts, cube=True)
            before += pre
            faces += face_passes(scene, index, j, opts, surface)
        made = {r for q in faces for r in q.writes} - {"color"}
        reads = sorted(({r for q in faces for r in q.reads} - made) | {"env"})
        return before + [Pass(f"dynamic_cube[{index}]", "dynamic_cube",
                              f"render the background and {n} other object(s) into a {size}x{size} cube map from "
                              f"object {index}'s centre, for its reflection and refraction"
                              + (f", read parallax-corrected against the {len(boxes)} opaque box(es) in it"
                                 if boxes else "")
                              + (f" ({left} left out: the notes say why)" if left else ""),
                              object=index, params={"size": size, "faces": faces}, reads=tuple(reads),
                              writes=(f"env_dynamic[{index}]",))]


def face_passes(scene, index, j, opts, surface) -> list:
    """The passes that draw object ``j`` into object ``index``'s cube faces: its surface pass, and
    for absorbing glass first its view-ray thickness pass as seen from the cube's centre (the
    same pass the main view plans for ``refraction="single"``, run in each face).

    Parameters
    ----------
    scene : Scene
    index, j : int
        The object the cube belongs to, and the object drawn into it.
    opts : dict
        Normalised options.
    surface : Pass
        ``j``'s surface pass planned with ``cube=True``.
    """
    from dataclasses import replace

    from .thickness import thickness_pass
    obj = scene.objects[j]
    if not (isinstance(obj.material, Glass) and obj.material.absorbs and surface.defines.get("REFRACTION_SINGLE")):
        return [surface]
    centre = tuple(float(x) for x in scene.objects[index].centre())
    seen = replace(scene, camera=face_camera(centre, 0))  # t_ref and camera-inside depend on the eye only
    t = thickness_pass(seen, j, opts["thickness"], opts["peel_layers"], warn=False)
    t = replace(t, name=f"{t.name}@cube[{index}]", reason=t.reason + f", in object {index}'s cube faces")
    mode = next(k for k in t.defines if k.startswith("THICKNESS_"))
    textures = {**surface.params.get("textures", {}), "u_thickness": f"thickness[{j}]"}
    s = replace(surface, defines={**surface.defines, mode: True}, params={**surface.params, "textures": textures},
                reads=tuple(sorted(set(surface.reads) | set(t.writes))))
    return [t, s]


def face_camera(eye, face) -> Camera:
    """The 90-degree camera at ``eye`` that sees cube face ``face`` (GL order, PHYSICS.md section 9)."""
    major, up = np.asarray(envmap.CUBE_FACES[face][0], float), envmap.CUBE_UP[face]
    return Camera(eye=tuple(eye), target=tuple(np.asarray(eye) + major), up=up, fov_y=90.0)


@executor("dynamic_cube")
def run_dynamic_cube(frame, p):
    """Run the planned face passes (background, then the other objects) for each of the six
    faces and copy them into the cube."""
    ctx, i, size = frame.ctx, p.object, p.params["size"]
    cube = frame.cache.get(("dynamic-cube", frame.scene.objects[i].uid, size),
                           lambda: ctx.texture_cube((size, size), 4, dtype="f4"))
    centre = frame.scene.objects[i].centre()
    for face in range(6):
        sub = frame.subframe(face_camera(centre, face), size, size, prefix="dynamic_cube")
        for q in p.params["faces"]:
            sub.execute(q)
        copy_to_cube_face(ctx, sub.res["color"]["tex"], cube, face)
    cube.build_mipmaps()
    cube.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    frame.res[f"env_dynamic[{i}]"] = {"tex": cube, "view": None, "kind": "cube"}
