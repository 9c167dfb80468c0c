"""``refraction="layered"``: every interface found in image space, through the glass's peeled layers.

Umenhoffer, Patow & Szirmay-Kalos 2007, "Robust Multiple Specular Reflections and Refractions"
(GPU Gems 3, ch. 17) store the scene as layers seen from a reference point and march rays through
them in image space. Here the reference point is the camera: every glass fragment is captured in
one geometry pass into per-pixel linked lists (Yang et al. 2010), and a compute pass sorts each
pixel's ``layered_layers`` = K nearest into layers holding the outward normal, the object and the
signed eye distance of the k-th nearest glass surface (``-r`` front face, ``+r`` back face): the
layers depth peeling (Everitt 2001) would give, for one geometry pass instead of K (on llvmpipe
each dependent peel costs about a frame). The surface pass then follows, per pixel, the refracted ray through every interface
it meets: the march (``shaders/multiple_refraction/layered.glsl``) steps at most
``layered_pixels`` pixels on screen and at most the gap to the next layer in depth, bisects where
the inside/outside state changes, and splits the ray by exact Fresnel there (the stronger branch
followed, the weaker to the environment; TIR chains followed as reflections), absorbing along
each inside segment, up to ``layered_depth`` interfaces. Unlike the heightfield modes it sees
strands behind strands, glass behind glass (several objects) and light-pipe paths.

The march's normals are bilinear over the neighbouring texels of the same surface (without that,
nearest-texel normals cost SSIM 0.95 -> 0.98 on the knot). Resource ``glass-layers``: one RGBA32F
texture array of K + ceil(K / 4) + ceil((K + 1) / 4) layers: layer k (k < K) = (outward normal,
object row), layers K.. = the signed distances, four per texel (0 where there is no surface), then
the medium rank after the first m layers (m = 0..K, -1 for air), four per texel.

Nested media (issue 13): the march travels in a medium, not "inside or outside". The resolve pass
walks each pixel's layers from the eye (a front face enters its object, a back face leaves it; an
object whose first surface is a back face holds the eye) and keeps the highest rank held, with
the tracer's ranks (:func:`glfx.passes.multiple_refraction_traced.medium_ranks`: nesting depth,
then index; Schmidt & Budge 2002); the march stops where the medium changes and refracts with
n_before / n_after, so a bubble in a paperweight is a glass-air interface and the glass wall
inside the wine that overlaps it is none. Measured at 96x72 against traced depth 16
(tests/test_layered.py): paperweight SSIM 0.857 -> 0.875, glass of wine 0.861 -> 0.917 (its red
comes through), an index-matched ball in water RMSE 0.33 -> 1.9e-6 of the mean (it vanishes).
Limits: only glass is peeled (opaque objects are not seen by the
refracted ray); a pixel crossed by more than K glass surfaces loses the farther ones; a ray that
leaves the screen while inside glass goes on to the environment and is flagged (coverage 0).

Measured against ``refraction="traced", trace_depth=16`` (320x240, ``envmap="procedural"``,
llvmpipe on 2 shared cores at load average 7-8, medians of 3, one run; CPU = process time):

==============  ==============  ==============  ==============  ===========================
scene           single          Davis & Wyman   layered         layered cost
==============  ==============  ==============  ==============  ===========================
knot            0.748           0.953           0.982           2339 ms wall (single 292)
knot_absorbing  0.770           0.955           0.982           2568 ms wall (single 296)
sphere_capsule  0.886           0.947           0.966           2274 ms wall (single 1218)
==============  ==============  ==============  ==============  ===========================

Since then (issue 13) a glass object's dynamic cube no longer draws the other glass under
``refraction="layered"`` (the march sees it in the layers; :mod:`glfx.passes.envmap_dynamic`), so
a scene of glass alone needs no cube: ``glfx bench refraction --scene sphere_capsule --width 320
--height 240 --frames 5 --interleave`` (every rung timed once per round, load average 3.9-5.5):
layered 4 layers, 4 px steps, 4 interfaces SSIM 0.989 in 192 ms wall, 0.093 of the traced mode's
2067 ms (``trace_depth="auto"`` = 16 here; four runs then: 0.065-0.101);
the default 8 layers, 2 px 0.989 in 294 ms; single interface 0.888 in 218 ms (its two cubes).

Issue 13/15 (2026-12-24), keeping the image (every rung's SSIM equal to 4 digits; culling changes
the odd pixel where two fragments tie in depth): the surface pass shades each pixel's nearest
fragment only (back faces culled for a closed mesh seen from outside, else a depth pre-pass), the
march looks the weaker branch's environment up once per interface (it was once in each side of a
branch that neighbouring pixels take differently, and llvmpipe runs both), the crossing reuses the
brackets it read, the resolve writes only the layers a pixel has (the media only for nested
scenes); beside it :meth:`glfx.Object.bounds` and :func:`glfx.shaderlib.compute` remember their
results (which speeds the other modes up too). ``glfx bench refraction --scene sphere_capsule
--width 320 --height 240 --frames 5 --interleave`` (load 0.4-1.0, benchmarks/bench_sphere_capsule.md):
2 layers / 8 px / 2 interfaces SSIM 0.965 in 42.8 ms = 0.053 of traced's 807.9 ms, 4 / 8 / 4 0.989
in 56.2 ms = 0.070. The tree before against after, interleaved in one run (load 1.0-1.5, each
ratio to its own tree's single or traced frame): sphere_capsule 2 / 8 / 2 0.081 -> 0.065, 4 / 8 / 4
0.099 -> 0.078; knot 4 / 8 / 4 (SSIM 0.9815) 6.2 -> 4.7 single-interface frames, the default
8 / 2 / 8 8.3 -> 7.1; knot_absorbing 4 / 8 / 4 (0.983) 3.0 -> 2.9 (its single frame sped up as much).

Before that, on the knot that is 8.0x the single interface's wall time and 9.1x its CPU time (876 / 96 ms),
1.2x Davis & Wyman's, and a tenth of traced depth 4 (0.995, 22.7 s): the goal of five single
frames is not met on llvmpipe. ``layered_depth=4, layered_pixels=4`` keeps 0.981 at 700 ms CPU.
"""
from __future__ import annotations

import numpy as np

from ..materials import Glass
from ..planner import Effect, Option, Pass, register_effect
from ..renderer import executor
from .surface import nearest_only, object_uniforms

LAYERED_LAYERS = Option("layered_layers", 8, low=1, high=16, kind=int,
                        doc="glass layers kept per pixel by refraction='layered' (one capture pass for all)")
LAYERED_DEPTH = Option("layered_depth", 8, low=1, high=32, kind=int,
                       doc="interfaces followed by refraction='layered'")
LAYERED_PIXELS = Option("layered_pixels", 2.0, low=0.25, high=16.0, kind=float,
                        doc="longest screen-space step of refraction='layered', pixels")
STEPS = 128
"""Linear march steps per segment (a segment needs about its screen length / layered_pixels)."""
REFINE = 6
"""Bisections after the linear march."""
def packed_layers(k: int) -> int:
    """Texture-array layers holding the K signed distances, four per texel."""
    return (int(k) + 3) // 4


def glass_objects(scene) -> list:
    """Indices of the scene's glass objects the camera may see (the ones peeled): glass that an
    opaque box hides from the camera is not captured, since the march, which does not see opaque
    objects, would find it through the box (a glass object that sees it gets it in its cube map)."""
    from .. import visibility
    return [i for i, o in enumerate(scene.objects) if isinstance(o.material, Glass)
            and visibility.camera_sees(scene, i)]


def glass_bound(scene) -> tuple:
    """(centre x, y, z, radius) of a sphere around every glass object's bounding box, world units."""
    corners = []
    for i in glass_objects(scene):           # the corners of each mesh's box (trimesh caches it), moved
        o = scene.objects[i]
        lo, hi = np.asarray(o.mesh.bounds, np.float64)
        box = np.array([[(lo, hi)[(k >> a) & 1][a] for a in range(3)] for k in range(8)])
        corners.append(box @ o.transform[:3, :3].T + o.transform[:3, 3])
    v = np.concatenate(corners)
    c = (v.min(0) + v.max(0)) / 2
    r = float(np.linalg.norm(v - c, axis=1).max())
    return (*map(float, c), r * (1.0 + 1e-4) + 1e-6)


def nested(scene) -> bool:
    """Whether some glass object is inside another (``Object.inside``) or two glass objects' boxes
    overlap (touching or undeclared media): then the march reads the media the resolve pass
    stored (``LAYERED_NESTED``); else no point is in two glass objects, the distances alone tell
    glass from air, and each march step fetches one texel less."""
    glass = glass_objects(scene)
    if any(scene.container(i) is not None for i in glass):
        return True
    boxes = [scene.objects[i].bounds() for i in glass]
    return any(np.all(boxes[a][0] <= boxes[b][1]) and np.all(boxes[b][0] <= boxes[a][1])
               for a in range(len(boxes)) for b in range(a))


def object_table(scene) -> np.ndarray:
    """(2N, 4) float32: per object k (ior at the d line, its medium rank or -1, the index of the
    medium around it, the rank of the object it is inside or -1), (sigma, the row of the object
    of rank k or -1); zeros and -1 for objects that are not glass (they are never peeled). Ranks:
    :func:`glfx.passes.multiple_refraction_traced.medium_ranks` (nesting depth, then index), as
    the tracer's, so both keep the same medium where objects overlap."""
    from .multiple_refraction_traced import medium_ranks
    ranks = medium_ranks(scene)
    rows = np.zeros((max(1, len(scene.objects)), 2, 4), np.float32)
    rows[:, 0, 1] = rows[:, 0, 3] = rows[:, 1, 3] = -1.0
    for k, o in enumerate(scene.objects):
        if isinstance(o.material, Glass):
            c = scene.container(k)
            rows[k, 0, :] = (o.material.ior_d, ranks[k], scene.outside_ior(k), ranks.get(c, -1) if c is not None else -1)
            rows[k, 1, :3] = o.material.sigma()
    for k, r in ranks.items():
        rows[r, 1, 3] = k
    return rows.reshape(-1, 4)


@register_effect
class LayeredEffect(Effect):
    """Refraction through the glass's depth-peeled layers (Umenhoffer, Patow & Szirmay-Kalos 2007)."""
    name = "layered"
    order = 41
    options = (LAYERED_LAYERS, LAYERED_DEPTH, LAYERED_PIXELS)

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Glass) and opts["refraction"] == "layered"

    def defines(self, scene, index, obj, opts):
        return {"LAYERED_LAYERS": opts["layered_layers"], "LAYERED_DEPTH": opts["layered_depth"],
                "LAYERED_STEPS": STEPS, "LAYERED_REFINE": REFINE,
                "LAYERED_ROWS": 2 * max(1, len(scene.objects)),
                "LAYERED_NESTED": nested(scene) or None}

    def params(self, scene, index, obj, opts):
        return {"textures": {"u_layers": "glass-layers"}, "u_layered_bound": glass_bound(scene),
                "u_layered_pixels": float(opts["layered_pixels"]), "u_layered_self": index,
                "u_layered_objects": object_table(scene), **nearest_only(scene, index)}

    def object_passes(self, scene, index, obj, opts):
        k = opts["layered_layers"]
        glass = glass_objects(scene)
        others = len(scene.objects) - len(glass)
        unseen = f"; the {others} non-glass object(s) are not layered, so refracted rays pass them" if others else ""
        return [Pass("glass-layers", "glass-layers",
                     f"capture the {len(glass)} glass object(s) in one geometry pass and sort each pixel's {k} "
                     f"nearest surfaces into layers (normal, object, signed eye distance) for the layered "
                     f"march{unseen}",
                     params={"layers": k, "objects": tuple(glass), "table": object_table(scene),
                             "nested": nested(scene)},
                     writes=("glass-layers",))]


NODE_BYTES = 32
"""One linked-list node: (normal, signed t), (next, object row, 0, 0)."""
POOL_PER_PIXEL = 8
"""Linked-list nodes reserved per pixel (fragments beyond the pool are dropped and reported)."""


def _buffers(frame, k):
    c, w, h = frame.ctx, frame.width, frame.height
    capacity = POOL_PER_PIXEL * w * h
    frame.check_storage(f"refraction='layered''s fragment list ({capacity} nodes at {w}x{h})",
                        capacity * NODE_BYTES, "render smaller images")

    def build():
        return {"heads": c.buffer(reserve=4 * w * h), "nodes": c.buffer(reserve=capacity * NODE_BYTES),
                "count": c.buffer(reserve=4), "capacity": capacity,
                "layers": c.texture_array((w, h, k + packed_layers(k) + packed_layers(k + 1)), 4, dtype="f4")}
    return frame.cache.get(("glass-layers", frame.prefix, w, h, k), build)


@executor("glass-layers")
def run_glass_layers(frame, p):
    """One geometry pass of every glass object into per-pixel fragment lists, then a compute pass
    that sorts each pixel's K nearest into the texture array (resource ``glass-layers``)."""
    from .. import context, shaderlib
    ctx, w, h, k = frame.ctx, frame.width, frame.height, p.params["layers"]
    b = _buffers(frame, k)
    b["heads"].clear(chunk=b"\xff\xff\xff\xff")
    b["count"].clear()
    for i, name in enumerate(("heads", "nodes", "count")):
        b[name].bind_to_storage_buffer(i)
    target = frame.target("glass-layers-raster", components=1, dtype="f1", depth=False)
    target["fbo"].use()
    ctx.viewport = (0, 0, w, h)
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
    prog = frame.program("programs/surface.vert", "programs/layered_capture.frag", defines={"SHADING_FRAGMENT": True})
    scene = frame.scene
    try:
        for i in p.params["objects"]:
            mirrored = bool(np.linalg.det(scene.objects[i].transform[:3, :3]) < 0)
            ctx.front_face = "cw" if mirrored else "ccw"
            frame.set_uniforms(prog, **object_uniforms(frame, i), u_object_row=float(i), u_capacity=b["capacity"])
            frame.mesh(i).vao(ctx, prog).render(ctx.TRIANGLES)
    finally:
        ctx.front_face = "ccw"
    context.shader_barrier(ctx)
    table = p.params["table"]
    resolve = shaderlib.compute(ctx, "programs/layered_resolve.comp",
                                defines={"LAYERED_LAYERS": k, "LAYERED_ROWS": len(table),
                                         "LAYERED_NESTED": p.params["nested"] or None})
    resolve["u_size"].value = (w, h)
    if "u_layered_objects" in resolve:         # only the media (LAYERED_NESTED) read it
        resolve["u_layered_objects"].write(np.ascontiguousarray(table, np.float32).tobytes())
    b["layers"].bind_to_image(0, read=False, write=True)
    resolve.run((w + 7) // 8, (h + 7) // 8)
    context.shader_barrier(ctx)
    frame.res["glass-layers"] = b["layers"]
