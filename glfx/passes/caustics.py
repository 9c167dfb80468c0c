"""Caustics on the one road: the effect, its options and the GPU passes (slides "Caustics" and
"Water Caustics"; PHYSICS.md section 7).

A scene asks for caustics with a :class:`glfx.caustics.Water` object, a receiver ``inside`` it (an
opaque ``Diffuse`` floor) and a light. :class:`CausticsEffect` plans, for each receiver, the
caustic irradiance E(x, z) on the square patch under its top face (resource ``caustics[i]``,
RGBA32F: RGB irradiance in the light's units, alpha the sheets that cover a texel centre), by the
method ``caustics`` picks:

=========== =========================== =====================================================
``caustics`` passes                      what runs
=========== =========================== =====================================================
gsc         ``caustics-sun[i]``,         GSC's sun texture, then a floor grid of
            ``caustics[i]``              ``caustics_grid`` cells looking it up (aesthetic)
mesh        ``caustics[i]``              the forward wave mesh, A0/A1 from a geometry shader or
                                         from derivatives (``caustics_area``)
photons     ``caustics[i]``              the float64 photon histogram
                                         (:func:`glfx.reference.caustics.photon_histogram`),
                                         uploaded: the reference
=========== =========================== =====================================================

The receiver's surface program gets ``USE_CAUSTICS`` and reads the map
(``shaders/caustics/caustic_light.glsl``): a floor is lit by albedo / pi x E. The map is
world-space, so a dynamic cube map sees it too. Its size is ``caustics_map_size`` texels per side
(0: the frame's own size, for reading the map itself, as :class:`glfx.caustics.WaterCaustics` does).
"""
from __future__ import annotations

import math

import numpy as np

from ..caustics import AREAS, METHODS, Pool, Water, check_light, gsc_sun
from ..materials import Diffuse
from ..planner import Effect, ObjectPart, Option, Pass, register_effect
from ..renderer import executor, set_uniform

CAUSTICS = Option("caustics", "mesh", METHODS, doc="how the caustic irradiance under water is computed")
CAUSTICS_GRID = Option("caustics_grid", 128, low=2, high=2048, kind=int,
                       doc="cells per patch side of the wave mesh (mesh) or the floor grid (gsc)")
CAUSTICS_AREA = Option("caustics_area", "geometry", AREAS,
                       doc="caustics='mesh': A0/A1 from a geometry shader's triangle areas, or from derivatives")
CAUSTICS_PHOTONS = Option("caustics_photons", 0, low=0, high=8192, kind=int,
                          doc="caustics='photons': photons per patch side (0: 8 per map texel side)")
CAUSTICS_SEED = Option("caustics_seed", 0, low=0, high=2 ** 31 - 1, kind=int, doc="caustics='photons': the jitter's seed")
CAUSTICS_MAP_SIZE = Option("caustics_map_size", 256, low=0, high=4096, kind=int,
                           doc="texels per side of the caustic map (0: the frame's size, to read the map itself)")
SUN_TEXELS = 256
"""Texels of GSC's sun texture, covering angles 0 to 1.25 x the halo radius."""


def receiver_pool(scene, index) -> Pool:
    """The caustics problem of receiver ``index``: its container's water surface and light, and
    the square patch under the top of its bounds (the water level is the top of the water's)."""
    obj = scene.objects[index]
    water_obj = scene.objects[scene.container(index)]
    w = water_obj.material
    lo, hi = obj.bounds()
    level = float(water_obj.bounds()[1][1])
    side = float(max(hi[0] - lo[0], hi[2] - lo[2]))
    cx, cz = (lo[0] + hi[0]) / 2, (lo[2] + hi[2]) / 2
    depth = level - float(hi[1])
    if depth <= w.surface.max_height():
        raise ValueError(f"object {index} is {depth:.4g} below the water's surface, less than its waves' largest "
                         f"height {w.surface.max_height():.4g}: the troughs would reach through it")
    light = scene.lights[0]
    check_light(light.direction, f"caustics on object {index}: the light")
    return Pool(w.surface, depth, (float(cx - side / 2), float(cz - side / 2), side), light.direction, light.color,
                float(w.ior_d), tuple(float(x) for x in w.water_sigma), w.time, w.sun_radius, w.halo_radius,
                w.max_ratio)


@register_effect
class CausticsEffect(Effect):
    """Light refracted by a water surface onto an opaque object inside the water."""
    name = "caustics"
    order = 35
    options = (CAUSTICS, CAUSTICS_GRID, CAUSTICS_AREA, CAUSTICS_PHOTONS, CAUSTICS_SEED, CAUSTICS_MAP_SIZE)

    def applies(self, scene, index, obj, opts):
        c = scene.container(index)
        return (c is not None and isinstance(scene.objects[c].material, Water) and isinstance(obj.material, Diffuse)
                and bool(scene.lights))

    def in_cube(self, scene, index, obj, opts):
        return True             # the map is in world space: a cube face sees it as the camera does

    def plan_object(self, scene, index, obj, opts):
        pool = receiver_pool(scene, index)
        method, n, area = opts["caustics"], opts["caustics_grid"], opts["caustics_area"]
        size = opts["caustics_map_size"]
        name = f"caustics[{index}]"
        params = {"pool": pool, "size": (size, size) if size else None, "grid": n, "area": area,
                  "photons": opts["caustics_photons"], "seed": opts["caustics_seed"]}
        defines = {"WATER_WAVE_COUNT": len(pool.surface)}
        texels = f"{size}x{size}" if size else "frame-sized"
        if method == "gsc":
            sun = f"caustics-sun[{index}]"
            passes = [Pass(sun, "caustics-sun", f"bake the sun texture: disc {pool.sun_radius} deg, halo "
                           f"{pool.halo_radius} deg ({SUN_TEXELS} texels of gsc_sun)", object=index,
                           params={"pool": pool}, writes=(sun,)),
                      Pass(name, "caustics-gsc", f"floor grid {n}x{n} under object {index}'s water: vertical ray up "
                           "to the wave, refract in reverse (eta = n), angle to the vertical -> sun texture; no "
                           f"focusing, not energy conserving ({texels} map)", object=index, defines=defines,
                           params={**params, "program": ("programs/caustics_gsc.vert", "programs/caustics_gsc.frag")},
                           reads=(sun,), writes=(name,))]
        elif method == "mesh":
            cells = pool.source_region(n)[3]
            how = ("fragment shader: A0/A1 = |det[dFdx(x0), dFdy(x0)]| / pixel area" if area == "derivatives"
                   else "geometry shader: A0/A1 = source / landing triangle area, each pixel of its bounding "
                   "box adding the exact area of the triangle inside it (box-filtered, worth exactly its flux)")
            geom = ("programs/caustics_mesh.geom",) if area == "geometry" else ()
            passes = [Pass(name, "caustics-mesh",
                           f"wave grid of {cells}x{cells} cells and a pixel's margin ({n} per patch side, widened by "
                           f"the light's reach {pool.reach():.3g}): refract the light at each vertex, hit "
                           f"object {index}'s top, additive ONE+ONE into RGBA32F ({texels}); {how}, clamped at "
                           f"{pool.max_ratio:.3g}", object=index,
                           defines={**defines, f"CAUSTIC_AREA_{area.upper()}": True},
                           params={**params, "program": ("programs/caustics_mesh.vert",
                                                         "programs/caustics_mesh.frag") + geom}, writes=(name,))]
        else:
            passes = [Pass(name, "caustics-photons", "float64: M^2 jittered photons through the analytic surface, "
                           f"refracted, attenuated and binned on object {index}'s top, normalised by ray density "
                           f"(E = photon flux / bin area), uploaded ({texels}): the reference", object=index,
                           params=params, writes=(name,))]
        x0, z0, side = pool.patch
        return ObjectPart({"USE_CAUSTICS": True},
                          {"textures": {"u_caustics": name}, "u_caustic_patch": (x0, z0, side)}, passes)


# ----------------------------------------------------------------------------- executors

def _map_target(frame, p):
    w, h = p.params["size"] or (frame.width, frame.height)
    t = frame.target(p.writes[0], components=4, dtype="f4", depth=False, size=(w, h), mipmaps=True)
    return t, w, h


def _filter_map(ctx, tex):
    """A receiver samples the map between texels (bilinear) and, where it is seen from afar (a
    floor toward the horizon), from its mipmaps (trilinear): a pixel then averages the caustic
    it covers instead of sparkling. Each level is the box mean of the one below, so the flux a
    level holds is the same. Not anisotropic: llvmpipe's anisotropic filter also changes
    magnified lookups (a floor seen from close by read 13 % off the bilinear map at the 99th
    percentile, tests/test_caustics.py::test_pool_floor_render_is_lit_by_its_caustic_map)."""
    tex.build_mipmaps()
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)


class _Grid:
    """A (cells + 1)^2 vertex grid over [0, 1]^2 (attribute ``in_uv``), two triangles per cell,
    with one vertex array per program that draws it (one cache entry, released together)."""

    def __init__(self, ctx, cells):
        u = np.arange(cells + 1, dtype=np.float64) / cells
        uu, vv = np.meshgrid(u, u)
        n = cells + 1
        k = np.arange(cells * n).reshape(cells, n)[:, :cells].ravel()
        tris = np.stack([k, k + 1, k + n, k + 1, k + n + 1, k + n], axis=1).astype(np.int32)
        self.ctx = ctx
        self.vbo = ctx.buffer(np.stack([uu, vv], -1).astype("f4").tobytes())
        self.ibo = ctx.buffer(tris.tobytes())
        self.vaos: dict = {}

    def vao(self, prog):
        if id(prog) not in self.vaos:
            self.vaos[id(prog)] = self.ctx.vertex_array(prog, [(self.vbo, "2f", "in_uv")], index_buffer=self.ibo)
        return self.vaos[id(prog)]

    def release(self):
        for v in self.vaos.values():
            v.release()
        self.vbo.release()
        self.ibo.release()


def _sun_max_angle(pool):
    return 1.25 * math.radians(pool.halo_radius)


def _sun_texture(ctx, pool):
    a = np.linspace(0.0, _sun_max_angle(pool), SUN_TEXELS)
    texels = gsc_sun(a, math.radians(pool.sun_radius), math.radians(pool.halo_radius)).astype(np.float32)
    tex = ctx.texture((SUN_TEXELS, 1), 1, texels.tobytes(), dtype="f4")
    tex.filter = (ctx.LINEAR, ctx.LINEAR)
    tex.repeat_x = tex.repeat_y = False
    return tex


@executor("caustics-sun")
def run_caustics_sun(frame, p):
    """GSC's sun texture (disc + halo of :func:`glfx.caustics.gsc_sun`), cached by its radii."""
    pool = p.params["pool"]
    frame.res[p.writes[0]] = frame.cache.get(("caustics-sun", pool.sun_radius, pool.halo_radius),
                                             lambda: _sun_texture(frame.ctx, pool))


def _draw_map(frame, p, uniforms, region_cells, blend):
    ctx = frame.ctx
    t, w, h = _map_target(frame, p)
    prog = frame.program(*p.params["program"], defines={**p.defines, **p.params["pool"].surface.defines()})
    vao = frame.cache.get(("caustics-grid", region_cells), lambda: _Grid(ctx, region_cells)).vao(prog)
    t["fbo"].use()
    ctx.viewport = (0, 0, w, h)
    t["fbo"].clear(0.0, 0.0, 0.0, 0.0)
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)   # folded triangles face away: keep them
    if blend:
        ctx.enable(ctx.BLEND)
        ctx.blend_func = ctx.ONE, ctx.ONE
    for k, v in uniforms.items():
        if k in prog:
            set_uniform(prog, k, v)
    try:
        vao.render()
    finally:
        ctx.disable(ctx.BLEND)
        ctx.blend_func = ctx.DEFAULT_BLENDING
    _filter_map(ctx, t["tex"])
    frame.res[p.writes[0]] = t


def _common(pool):
    return {"u_time": pool.time, "u_n_water": pool.ior, "u_light_color": np.asarray(pool.light_color)}


@executor("caustics-gsc")
def run_caustics_gsc(frame, p):
    """Guardado & Sanchez-Crespo: the floor grid looks the sun texture up (``caustics="gsc"``)."""
    pool = p.params["pool"]
    x0, z0, L = pool.patch
    frame.res[p.reads[0]].use(0)
    _draw_map(frame, p, {**_common(pool), "u_source": (x0, z0, L, L), "u_sun": 0,
                         "u_sun_max_angle": _sun_max_angle(pool), "u_sun_texels": float(SUN_TEXELS),
                         "u_light_dir": np.asarray(pool.light_dir), "u_depth": float(pool.depth)},
              p.params["grid"], blend=False)


@executor("caustics-mesh")
def run_caustics_mesh(frame, p):
    """The forward wave mesh, splatted additively onto the floor (``caustics="mesh"``)."""
    pool = p.params["pool"]
    x0, z0, L = pool.patch
    w, h = p.params["size"] or (frame.width, frame.height)
    region = pool.mesh_region(p.params["grid"], w, h)
    _draw_map(frame, p, {**_common(pool), "u_source": (region[0], region[1], region[2], region[2]),
                         "u_patch": (x0, z0, L), "u_light_dir": np.asarray(pool.light_dir),
                         "u_floor_y": -pool.depth, "u_sigma": np.asarray(pool.sigma),
                         "u_pixel_area": L * L / (w * h), "u_pixel_ndc": (2.0 / w, 2.0 / h),
                         "u_max_ratio": pool.max_ratio}, region[3], blend=True)


@executor("caustics-photons")
def run_caustics_photons(frame, p):
    """The float64 photon histogram, computed on the CPU and uploaded (``caustics="photons"``)."""
    from ..reference.caustics import photon_histogram
    t, w, h = _map_target(frame, p)
    e = photon_histogram(p.params["pool"], w, h, p.params["photons"], p.params["seed"])
    img = np.zeros((h, w, 4), np.float32)
    img[..., :3] = e
    t["tex"].write(np.ascontiguousarray(img[::-1]).tobytes())
    _filter_map(frame.ctx, t["tex"])
    frame.res[p.writes[0]] = t
