"""Subsurface scattering of ``Translucent`` objects: the ``sss`` ladder's defines, uniforms and passes.

Slides "Sub-surface Scattering", "Real-time BSSRDF Approximation", "Approximated Sub Surface
Scattering in GLSL" (PHYSICS.md section 8). The surface program gets ``MATERIAL_TRANSLUCENT``,
``NUM_LIGHTS`` and one ``SSS_*`` mode (shaders/surface/translucent.glsl):

=============  ==================================  =============================================
``sss=``       passes before the surface           reads
=============  ==================================  =============================================
``wrap``       none                                the lights
``frostbite``  ``local-thickness[i]`` (once/mesh)  a per-vertex attribute ``in_local_thickness``
``depth-map``  ``light-depth[i]``                  an atlas of one light-space map per light
``dipole``     ``irradiance-map[i]``               the same atlas, every texel of it per pixel
=============  ==================================  =============================================

A light-space map (RGBA32F, ``sss_map_size`` texels per side and light, side by side) is the
object alone seen by each directional light through an orthographic projection that encloses its
bounding sphere: xyz the first surface's world position, w its Fresnel transmittance (-1 where
empty). The depth map's light pass grows the vertices by one texel along the normal (Green's
trick); the irradiance map's does not. The local thickness is traced once per mesh on the GPU
(programs/local_thickness.comp, against the mesh's own BVH from glfx/passes/multiple_refraction_traced.py); its
float64 twin is :func:`glfx.reference.sss.local_thickness_raycast` (trimesh, about 1 ms per ray,
too slow to cast 64 rays from each of thousands of vertices).
"""
from __future__ import annotations

import hashlib

import numpy as np

from .. import optics
from ..materials import Translucent
from ..planner import Effect, Option, Pass, register_effect
from ..renderer import executor
from ..reference.sss import cosine_directions
from .surface import bind_textures, object_uniforms

SSS = Option("sss", "depth-map", ("wrap", "frostbite", "depth-map", "dipole", "traced"),
             doc="how light scattered below a Translucent surface is approximated")
SSS_ATTENUATION = Option("sss_attenuation", "extinction", ("extinction", "dipole", "slab", "walk"),
                         doc="sss='depth-map': Green's exp(-sigma_t s), the dipole's reflectance beyond s, the "
                             "diffuse transmittance of a slab s thick (diffusion theory), or that slab's transmitted "
                             "radiance by thickness and exit cosine, tabulated by the float64 random walk")
SSS_PATH = Option("sss_path", "light-map", ("light-map", "traced", "normal", "shorter"),
                  doc="sss='depth-map': the path inside from Green's light-space depth map, by one ray through the "
                      "scene's BVH toward the light (no air gaps between parts), the body's thickness along the "
                      "inward normal (one ray: the slab a thin part is), or the shorter of the traced path and "
                      "that thickness (two rays)")
SSS_WRAP = Option("sss_wrap", "normalised", ("normalised", "slide"),
                  doc="sss='wrap': Hill's energy-conserving (N.L + w)/(1 + w)^2, or the slide's (N.L + w)/(1 + w)")
SSS_MAP_SIZE = Option("sss_map_size", 32, low=8, high=1024, kind=int,
                      doc="texels per side of the light-space map of sss='depth-map' and 'dipole'")
SSS_SAMPLES = Option("sss_samples", 16, low=1, high=4096, kind=int,
                     doc="sss='traced': random-walk paths per pixel in one frame")
SSS_SEED = Option("sss_seed", 0, low=0, high=2 ** 19 - 1, kind=int,
                  doc="sss='traced': seed of the frame's paths (hash of pixel, path and seed); frames with "
                      "different seeds average to a progressive image")
SSS_MODES = SSS.choices
MAP_MODES = {"depth-map": "light-depth", "dipole": "irradiance-map"}
LOCAL_THICKNESS_RAYS = 64
"""Cosine-weighted rays per vertex of the Frostbite precompute."""
NEAR_TEXELS = 3.0
"""Radius of the dipole's closed-form disc around the shaded point, in light-map texels."""
GROW_TEXELS = 0.5
"""Green's growth of the depth map's vertices along their normals, in light-map texels."""
_EXTENT_MARGIN = 1.02
TRACED_MAX_EVENTS = 1024
"""Most collisions of one ``sss="traced"`` path (the walk's loop bound; Russian roulette ends most before)."""
SLAB_TABLE_ROWS = 32
"""Thicknesses of ``sss_attenuation="walk"``'s table (row i at ``s_max (i / 31)^2``: fine where thin parts are)."""
SLAB_TABLE_BANDS = 6
"""Exit-cosine bands of the table, of equal Lambertian flux (edges ``sqrt(j / 6)``)."""
SLAB_TABLE_PATHS = 3000
"""Walk photons per channel and thickness (about 6 % noise on a band of a mid row, 2-3 % on its mean)."""
SLAB_TABLE_OPTICAL_DEPTH = 4.0
"""The table ends at ``4 / sigma_tr`` per channel (T has fallen ~50-fold from its peak), at most
``12 / sigma_t'`` (12 transport mean free paths: diffusion's asymptotic decay holds there, and the walk's cost
grows with the depth); beyond it the last row decays as ``e^(-sigma_tr (s - s_max))``."""
SLAB_TABLE_MAX_TRANSPORT_PATHS = 12.0
DIPOLE_MAX_MAP = 128
"""Largest ``sss_map_size`` of ``sss="dipole"``: it sums every texel of the map per pixel and light
(128^2 = 16384 profile evaluations); 1024^2 would run for seconds a frame on a GPU and trip its
watchdog (a driver reset), so larger maps are refused rather than run."""


# ----------------------------------------------------------------------------- light frames (CPU)

def light_frame(obj, light, grow=0.0) -> dict:
    """The orthographic light space of ``light`` around ``obj``'s bounding sphere.

    Parameters
    ----------
    obj : glfx.Object
    light : glfx.Light
    grow : float, default 0.0
        World units the light pass moves vertices along their normal; the map is that much larger.

    Returns
    -------
    dict
        ``origin`` (centre of the light's plane, one extent before the sphere's centre),
        ``right``, ``up``, ``direction`` (unit, the light's direction of travel) and ``extent``
        (half-size of the square map and half the depth range, world units).
    """
    centre, radius = _bounding_sphere(obj)
    extent = radius + 2.0 * grow
    d = np.asarray(light.direction, np.float64)
    helper = np.array([1.0, 0.0, 0.0]) if abs(d[1]) > 0.9 else np.array([0.0, 1.0, 0.0])
    right = np.cross(d, helper)
    right /= np.linalg.norm(right)
    return {"origin": centre - extent * d, "right": right, "up": np.cross(right, d), "direction": d,
            "extent": extent}


def _frames(scene, obj, grow):
    return [light_frame(obj, li, grow) for li in scene.lights]


def _bounding_sphere(obj):
    """Centre of ``obj``'s world bounding box and a radius enclosing every vertex (with margin)."""
    v = obj.world_vertices()
    centre = (v.min(0) + v.max(0)) / 2
    return centre, max(float(np.linalg.norm(v - centre, axis=1).max()) * _EXTENT_MARGIN, 1e-6)


def texel_size(obj, size):
    """Light-map texel size, world units, for ``size`` texels per side."""
    return 2.0 * _bounding_sphere(obj)[1] / size


def _stack(frames, key):
    return np.array([f[key] for f in frames], np.float64)


# ----------------------------------------------------------------------------- the effect

def _mode_define(mode):
    return f"SSS_{mode.upper().replace('-', '_')}"


@register_effect
class SssEffect(Effect):
    """Light scattered below the surface of ``Translucent`` objects, by the rung ``sss`` picks."""
    name = "sss"
    order = 30
    options = (SSS, SSS_ATTENUATION, SSS_PATH, SSS_WRAP, SSS_MAP_SIZE, SSS_SAMPLES, SSS_SEED)

    def in_cube(self, scene, index, obj, opts):
        # the light-space maps and the tracer's buffers are not planned for a cube face's view: wrap lighting there
        return {"sss": "wrap"} if _uses_map(opts) or _uses_bvh(opts) else True

    def applies(self, scene, index, obj, opts):
        return isinstance(obj.material, Translucent)

    def defines(self, scene, index, obj, opts):
        if not scene.lights:
            raise ValueError(f"object {index}{' (' + obj.name + ')' if obj.name else ''} is Translucent: subsurface "
                             "scattering is lit by directional lights, but the scene has none; add "
                             "glfx.Scene(lights=[glfx.Light(direction=(0, -1, 0))])")
        mode = opts["sss"]
        if mode == "dipole" and opts["sss_map_size"] > DIPOLE_MAX_MAP:
            raise ValueError(f"sss='dipole' with sss_map_size={opts['sss_map_size']}: the dipole sums every texel of "
                             f"the map per pixel and light ({opts['sss_map_size']}^2 = {opts['sss_map_size'] ** 2} "
                             "profile evaluations), which would run for seconds a frame on a GPU and trip its "
                             f"watchdog; use sss_map_size <= {DIPOLE_MAX_MAP} ({DIPOLE_MAX_MAP ** 2} per pixel), or "
                             "sss='depth-map' for larger maps")
        d = {_mode_define(mode): True, "NUM_LIGHTS": len(scene.lights)}
        if _uses_map(opts):
            d["SSS_MAP_SIZE"] = opts["sss_map_size"]
        if mode == "depth-map":
            d[f"SSS_PATH_{opts['sss_path'].upper().replace('-', '_')}"] = True
            if opts["sss_path"] in TRACED_PATHS:
                from .multiple_refraction_traced import BVH_STACK
                d["TRACE_BVH_STACK"] = BVH_STACK
        if mode == "traced":
            from .multiple_refraction_traced import BVH_STACK
            d.update({"TRACE_BVH_STACK": BVH_STACK, "SSS_MAX_EVENTS": TRACED_MAX_EVENTS})
        if mode == "depth-map":
            d[f"SSS_ATTENUATION_{opts['sss_attenuation'].upper()}"] = True
            if opts["sss_attenuation"] == "walk":
                d.update({"SSS_SLAB_ROWS": SLAB_TABLE_ROWS, "SSS_SLAB_BANDS": SLAB_TABLE_BANDS})
        if mode == "wrap":
            d[f"SSS_WRAP_{opts['sss_wrap'].upper()}"] = True
        return d

    def params(self, scene, index, obj, opts):
        m, mode = obj.material, opts["sss"]
        co = m.dipole_coefficients()
        u = {"u_light_to": np.array([[-x for x in li.direction] for li in scene.lights]),
             "u_light_color": np.array([li.color for li in scene.lights]),
             "u_albedo": m.albedo, "u_ior": m.ior, "u_wrap": m.wrap, "u_scatter_color": m.scatter_color,
             "u_scatter_width": m.scatter_width, "u_distortion": m.distortion, "u_power": m.power,
             "u_scale": m.scale, "u_ambient": m.ambient, "u_sigma_tr": m.sigma_tr, "u_sigma_t": m.sigma_t,
             "u_r0": optics.fresnel_r0(1.0, m.ior),
             "u_dipole_total": optics.dipole_total_reflectance(m.reduced_albedo, m.ior),
             "u_dipole_sigma_tr": co["sigma_tr"], "u_dipole_z_r": co["z_r"], "u_dipole_z_v": co["z_v"],
             "u_dipole_alpha": co["alpha_prime"]}
        if mode == "traced":
            from .multiple_refraction_traced import EPSILON, scene_size
            u.update({"u_sigma_a": m.sigma_a, "u_sigma_s": m.sigma_s, "u_g": m.g, "u_sss_self": index,
                      "u_sss_samples": opts["sss_samples"], "u_sss_seed": opts["sss_seed"],
                      "u_sss_epsilon": EPSILON * scene_size(scene)})
        if _uses_bvh(opts):
            from .multiple_refraction_traced import EPSILON, scene_size
            u["u_sss_epsilon"] = EPSILON * scene_size(scene)
        if mode == "depth-map" and opts["sss_attenuation"] == "walk":
            s_max, decay = slab_table_extent(m)
            u.update({"u_slab_s_max": s_max, "u_slab_decay": decay,
                      "textures": {**u.get("textures", {}), "u_slab_table": f"slab-table[{index}]"}})
        if _uses_map(opts):
            size = opts["sss_map_size"]
            frames = _frames(scene, obj, _grow(obj, mode, size))
            u.update({"u_light_origin": _stack(frames, "origin"), "u_light_right": _stack(frames, "right"),
                      "u_light_up": _stack(frames, "up"), "u_light_extent": frames[0]["extent"],
                      "u_texel_area": (2.0 * frames[0]["extent"] / size) ** 2,
                      "u_near_radius": NEAR_TEXELS * 2.0 * frames[0]["extent"] / size,
                      "textures": {**u.get("textures", {}), "u_light_map": f"{MAP_MODES[mode]}[{index}]"}})
        return u

    def object_passes(self, scene, index, obj, opts):
        table = []
        if opts["sss"] == "depth-map" and opts["sss_attenuation"] == "walk":
            m = obj.material
            s_max = slab_table_extent(m)[0]
            table = [Pass(f"slab-table[{index}]", "slab-table",
                          f"the float64 random walk through slabs of object {index}'s medium (sigma_a {m.sigma_a}, "
                          f"sigma_s {m.sigma_s}, g {m.g}, ior {m.ior}): transmitted radiance in {SLAB_TABLE_ROWS} "
                          f"thicknesses up to {tuple(round(float(x), 3) for x in s_max)} x {SLAB_TABLE_BANDS} exit "
                          f"cosines ({SLAB_TABLE_PATHS} photons each, fitted a + b mu per thickness; cached on disk), because diffusion's slab law "
                          "misses thin parts' forward-peaked exit and low reduced albedo", object=index,
                          params={"sigma_a": m.sigma_a, "sigma_s": m.sigma_s, "g": m.g, "ior": m.ior,
                                  "s_max": tuple(float(x) for x in s_max)},
                          writes=(f"slab-table[{index}]",))]
        return table + self._object_passes(scene, index, obj, opts)

    def _object_passes(self, scene, index, obj, opts):
        mode = opts["sss"]
        if _uses_bvh(opts):
            n = sum(len(o.mesh.faces) for o in scene.objects)
            what = (f"random walk ({opts['sss_samples']} paths per pixel)" if mode == "traced" else
                    {"traced": "path to the light (one ray per pixel and light)",
                     "normal": "thickness along the inward normal (one ray per pixel and light)",
                     "shorter": "path to the light and thickness along the inward normal (two rays per pixel and "
                                "light)"}[opts["sss_path"]])
            return [Pass(f"sss-trace-scene[{index}]", "sss-trace-scene",
                         f"bind the scene's {n} triangles and their BVH (storage buffers) for object {index}'s {what}",
                         object=index, writes=("sss-trace-scene",))]
        if mode == "frostbite":
            return [Pass(f"local-thickness[{index}]", "local-thickness",
                         f"Frostbite's local thickness of object {index}'s vertices: {LOCAL_THICKNESS_RAYS} "
                         "inward rays each, traced once per mesh", object=index,
                         writes=(f"local-thickness[{index}]",))]
        if _uses_map(opts):
            size, n = opts["sss_map_size"], len(scene.lights)
            grow = _grow(obj, mode, size)
            what = ("depth to the first surface (vertices grown half a texel)" if mode == "depth-map"
                    else "first surface and its Fresnel transmittance, the dipole's sources")
            name = f"{MAP_MODES[mode]}[{index}]"
            return [Pass(name, "light-map", f"object {index} seen by {n} light(s), {size}x{size} orthographic: {what}",
                         object=index, params={"size": size, "grow": grow, "frames": _frames(scene, obj, grow),
                                               "ior": obj.material.ior},
                         writes=(name,))]
        return []


def slab_table_extent(material):
    """``(s_max, decay)`` (3,) float64 of the walk's slab table for ``material`` (:data:`SLAB_TABLE_OPTICAL_DEPTH`).

    ``decay`` is the diffusion's sigma_tr, at least ``1 / s_max`` (where nothing is absorbed T falls like 1/s,
    whose log-slope at s_max that is).
    """
    tr = np.asarray(material.dipole_coefficients()["sigma_tr"], np.float64)
    stp = np.asarray(material.sigma_a, np.float64) + np.asarray(material.sigma_s_prime, np.float64)
    s_max = np.minimum(SLAB_TABLE_OPTICAL_DEPTH / np.maximum(tr, 1e-300), SLAB_TABLE_MAX_TRANSPORT_PATHS / stp)
    return s_max, np.maximum(tr, 1.0 / s_max)


_SLAB_TABLES: dict = {}


def slab_table(sigma_a, sigma_s, g, ior, s_max) -> np.ndarray:
    """:func:`glfx.reference.sss.slab_walk_table` for a medium, (rows, bands, 3) float64; kept in memory and on disk.

    On disk under ``$GLFX_CACHE`` (or ``~/.cache/glfx``), folder ``sss-slab-table``, keyed by the medium, the
    table's size, photons and seed and the walk's source text (a changed walk is re-run). 2-5 s to build
    (2 CPU cores; the torus's g = 0.5 medium is the slower), 5 ms to read back.
    """
    import inspect

    from ..diskcache import cached_array
    from ..reference import sss as ref
    args = (tuple(map(float, sigma_a)), tuple(map(float, sigma_s)), float(g), float(ior), tuple(map(float, s_max)),
            SLAB_TABLE_ROWS, SLAB_TABLE_BANDS, SLAB_TABLE_PATHS, 0)
    key = hashlib.sha1((repr(args) + inspect.getsource(ref.slab_walk_table) + inspect.getsource(ref._scatter))
                       .encode()).hexdigest()
    if key in _SLAB_TABLES:
        return _SLAB_TABLES[key]
    table = cached_array("sss-slab-table", key, (SLAB_TABLE_ROWS, SLAB_TABLE_BANDS, 3), np.float64,
                         lambda: ref.slab_walk_table(*args[:5], rows=SLAB_TABLE_ROWS, bands=SLAB_TABLE_BANDS,
                                                     n_paths=SLAB_TABLE_PATHS, seed=0))
    _SLAB_TABLES[key] = table
    return table


def smooth_exit_cosine(table) -> np.ndarray:
    """Each row and channel of a walk table replaced by its least-squares fit ``a + b mu`` over the bands.

    A band of a few thousand photons is ~6 % noisy, and a linear read between noisy bands draws rings of constant
    N.V on a body of constant thickness (the sphere); diffuse light leaving a slab is close to ``a + b mu``
    (Eddington's form, through the Fresnel boundary), so the fit keeps the forward peak and drops the noise. Each
    band's regressor is its mean ``mu`` in the Lambertian measure, ``2/3 (mu_2^3 - mu_1^3) / (mu_2^2 - mu_1^2)``.
    """
    t = np.asarray(table, np.float64)
    bands = t.shape[1]
    e = np.sqrt(np.arange(bands + 1) / bands)
    x = 2.0 / 3.0 * (e[1:] ** 3 - e[:-1] ** 3) / (e[1:] ** 2 - e[:-1] ** 2)
    if bands < 2:
        return t.copy()
    A = np.stack([np.ones(bands), x], axis=1)                                 # (bands, 2)
    coef = np.linalg.lstsq(A, t.transpose(1, 0, 2).reshape(bands, -1), rcond=None)[0]
    fit = (A @ coef).reshape(bands, t.shape[0], 3).transpose(1, 0, 2)
    return np.maximum(fit, 0.0)


@executor("slab-table")
def run_slab_table(frame, p):
    """Upload object ``p.object``'s walk table (:func:`slab_table`) as an RGB32F texture, bands wide, rows high."""
    name = p.writes[0]
    key = ("slab-table", name, p.params["sigma_a"], p.params["sigma_s"], p.params["g"], p.params["ior"],
           p.params["s_max"])

    def build():
        t = smooth_exit_cosine(slab_table(p.params["sigma_a"], p.params["sigma_s"], p.params["g"], p.params["ior"],
                                          p.params["s_max"]))
        tex = frame.ctx.texture((t.shape[1], t.shape[0]), 3, np.ascontiguousarray(t, np.float32).tobytes(), dtype="f4")
        tex.filter = (frame.ctx.NEAREST, frame.ctx.NEAREST)
        return tex
    frame.res[name] = frame.cache.get(key, build)


TRACED_PATHS = ("traced", "normal", "shorter")
"""The ``sss_path`` values measured by rays through the scene's BVH instead of the light map."""


def _uses_map(opts):
    """Whether the rung reads a light-space map (the dipole; the depth map unless its path is traced)."""
    return opts["sss"] == "dipole" or (opts["sss"] == "depth-map" and opts["sss_path"] == "light-map")


def _uses_bvh(opts):
    """Whether the rung traces the scene's BVH (the random walk; the depth map's traced paths)."""
    return opts["sss"] == "traced" or (opts["sss"] == "depth-map" and opts["sss_path"] in TRACED_PATHS)


def _grow(obj, mode, size):
    return GROW_TEXELS * texel_size(obj, size) if mode == "depth-map" else 0.0


# ----------------------------------------------------------------------------- executors

@executor("light-map")
def run_light_map(frame, p):
    """Draw object ``p.object`` once per light into its tile of the light-space atlas."""
    ctx, size, frames = frame.ctx, p.params["size"], p.params["frames"]
    name = p.writes[0]
    target = frame.target(name, components=4, dtype="f4", depth=True, size=(size * len(frames), size))
    target["fbo"].use()
    target["fbo"].clear(0.0, 0.0, 0.0, -1.0, depth=1.0)
    ctx.disable(ctx.BLEND | ctx.CULL_FACE)
    ctx.enable(ctx.DEPTH_TEST)
    prog = frame.program("programs/light_map.vert", "programs/light_map.frag")
    vao = frame.mesh(p.object).vao(ctx, prog)
    try:
        for j, f in enumerate(frames):
            ctx.viewport = (j * size, 0, size, size)
            frame.set_uniforms(prog, **object_uniforms(frame, p.object), u_light_origin=f["origin"],
                               u_light_right=f["right"], u_light_up=f["up"], u_light_direction=f["direction"],
                               u_light_extent=f["extent"], u_grow=p.params["grow"], u_ior=p.params["ior"])
            vao.render(ctx.TRIANGLES)
    finally:
        ctx.disable(ctx.DEPTH_TEST)
        ctx.viewport = (0, 0, frame.width, frame.height)
    frame.res[name] = target


_LOCAL_THICKNESS: dict = {}


def local_thickness(ctx, mesh, rays=LOCAL_THICKNESS_RAYS) -> np.ndarray:
    """Frostbite's local thickness per vertex of ``mesh`` (object space), traced on the GPU.

    The mean distance to the far side along ``rays`` cosine-weighted directions about the inward
    normal (:func:`glfx.reference.sss.cosine_directions`); cached per mesh content and ray count.

    Parameters
    ----------
    ctx : moderngl.Context
    mesh : trimesh.Trimesh
        As drawn (outward vertex normals), object space.
    rays : int, default 64
        Directions per vertex, >= 1.

    Returns
    -------
    ndarray (V,) float64, object-space units; 0 where no ray meets the far side (open mesh).
    """
    from .. import context, shaderlib
    from .multiple_refraction_traced import BVH_STACK, bind_bvh, bvh_buffers, pack_scene
    v = np.asarray(mesh.vertices, np.float64)
    n = np.asarray(mesh.vertex_normals, np.float64)
    f = np.asarray(mesh.faces, np.int64)
    key = (hashlib.sha1(v.tobytes() + n.tobytes() + f.tobytes()).hexdigest(), int(rays))
    if key in _LOCAL_THICKNESS:
        return _LOCAL_THICKNESS[key]
    nodes, tris, _ = pack_scene(v[f], n[f], np.zeros(len(f), np.int64))
    verts = np.zeros((len(v), 2, 4), np.float32)
    verts[:, 0, :3], verts[:, 1, :3] = v, n
    dirs = np.zeros((int(rays), 4), np.float32)
    dirs[:, :3] = cosine_directions(rays)
    scale = float(np.ptp(v, axis=0).max()) or 1.0
    what, hint = f"Frostbite's local thickness of a {len(f)}-triangle mesh", "use a coarser mesh, or sss='depth-map'"
    with context.use(ctx):
        context.check_limit(ctx, "GL_MAX_SHADER_STORAGE_BLOCK_SIZE", verts.nbytes, f"{what} (vertices)", hint)
        context.check_limit(ctx, "GL_MAX_COMPUTE_WORK_GROUP_COUNT", (len(v) + 63) // 64,
                            f"Frostbite's local thickness of {len(v)} vertices (work groups of 64)", hint)
        cs = shaderlib.compute(ctx, "programs/local_thickness.comp", {"TRACE_BVH_STACK": BVH_STACK})
        bvh = bvh_buffers(ctx, nodes, tris, what, hint)
        bufs = [ctx.buffer(a.tobytes()) for a in (verts, dirs)] + list(bvh.values())
        out = ctx.buffer(reserve=4 * len(v))
        bufs[0].bind_to_storage_buffer(0)
        bufs[1].bind_to_storage_buffer(1)
        bind_bvh(bvh)
        out.bind_to_storage_buffer(2)
        cs["u_count"].value, cs["u_rays"].value, cs["u_epsilon"].value = len(v), int(rays), 1e-5 * scale
        cs.run((len(v) + 63) // 64)
        context.read_barrier(ctx)      # the compute shader's storage writes, before the CPU reads them
        result = np.frombuffer(out.read(), np.float32).astype(np.float64)
        for b in bufs + [out]:
            b.release()
    _LOCAL_THICKNESS[key] = result
    return result


from .sss_draws import PATHS_PER_DRAW, traced_draws  # noqa: F401  (the renderer reads them there: no cycle)


@executor("sss-trace-scene")
def run_sss_trace_scene(frame, p):
    """Bind the scene's triangles and BVH (glfx.passes.multiple_refraction_traced.scene_buffers) for the walk."""
    from .multiple_refraction_traced import bind_bvh, scene_buffers
    bufs = scene_buffers(frame)
    bind_bvh(bufs)
    frame.res["sss-trace-scene"] = bufs


@executor("local-thickness")
def run_local_thickness(frame, p):
    frame.mesh(p.object).attribute(frame.ctx, "in_local_thickness", lambda shaded: local_thickness(frame.ctx, shaded))


# ----------------------------------------------------------------------------- the depth-map probe

def light_path_map(scene, index=0, width=128, height=128, *, light=0, ctx=None, **options) -> dict:
    """What Green's depth map gives each pixel of a Translucent object: the path s inside.

    The plan of ``sss="depth-map"`` runs as for :func:`glfx.render` (light pass included), then
    object ``index`` is drawn with a probe that evaluates the render's own ``light_path``.

    Parameters
    ----------
    scene : Scene
        With a Translucent object ``index`` and at least ``light + 1`` lights.
    index : int, default 0
    width, height : int, default 128
        Pixels, > 0.
    light : int, default 0
        Which light's path, in [0, len(scene.lights)).
    ctx : moderngl.Context, optional
    **options
        Other render options (``sss_map_size``; ``sss_path``: the light map's path, the traced chord, the
        thickness along the inward normal or the shorter of those, as that rung uses); ``sss`` is always
        ``"depth-map"``.

    Returns
    -------
    dict
        ``path`` (H, W) float32 world units (0 off the object), ``position`` (H, W, 3) float32
        world position of the visible surface, ``mask`` (H, W) bool. Row 0 is the top.
    """
    from dataclasses import replace

    from ..planner import plan as make_plan
    from ..renderer import default_renderer
    if not 0 <= index < len(scene.objects) or not isinstance(scene.objects[index].material, Translucent):
        raise ValueError(f"light_path_map needs object {index} to be a Translucent object of the scene")
    if not 0 <= light < len(scene.lights):
        raise ValueError(f"light_path_map: light {light} is not one of the scene's {len(scene.lights)} light(s)")
    options["sss"] = "depth-map"
    plan = make_plan(scene, **options)
    (surf,) = [p for p in plan.find("surface") if p.object == index]
    probe = replace(surf, name=f"sss-path-probe[{index}]", kind="sss-path-probe",
                    reason=f"Green's path inside object {index} for light {light}",
                    params={**surf.params, "u_probe_light": int(light)}, writes=("sss-path-probe",))
    a = default_renderer(ctx).run(plan.with_passes(plan.passes + [probe]), width, height,
                                  read="sss-path-probe")["sss-path-probe"]
    mask = a[..., 3] >= 0.0
    return {"path": np.where(mask, a[..., 3], 0.0).astype(np.float32),
            "position": np.ascontiguousarray(a[..., :3]), "mask": mask}


@executor("sss-path-probe")
def run_sss_path_probe(frame, p):
    """Draw object ``p.object`` with programs/sss_path_probe.frag: world position and path s."""
    c = frame.ctx
    target = frame.target("sss-path-probe", components=4, dtype="f4", depth=True)
    target["fbo"].use()
    c.viewport = (0, 0, frame.width, frame.height)
    target["fbo"].clear(0.0, 0.0, 0.0, -1.0, depth=1.0)
    c.enable(c.DEPTH_TEST)
    prog = frame.program("programs/surface.vert", "programs/sss_path_probe.frag", defines=p.defines)
    bind_textures(frame, prog, p.params.get("textures", {}))
    uniforms = {k: v for k, v in p.params.items() if k.startswith("u_")}
    frame.set_uniforms(prog, **object_uniforms(frame, p.object), **uniforms)
    frame.mesh(p.object).vao(c, prog).render(c.TRIANGLES)
    c.disable(c.DEPTH_TEST)
    frame.res["sss-path-probe"] = target


# ----------------------------------------------------------------------------- progressive frames of the truth

def progressive(scene, width=128, height=128, frames=8, *, ctx=None, **options):
    """Running means of ``sss="traced"`` frames with seeds 0, 1, 2, ...: the live view's progressive truth.

    Parameters
    ----------
    scene : Scene
        With at least one Translucent object.
    width, height : int, default 128
    frames : int, default 8
        How many frames to yield, >= 1.
    ctx : moderngl.Context, optional
    **options
        Render options; ``sss`` is ``"traced"``, ``sss_samples`` the paths of each frame (default 16).

    Yields
    ------
    (frame, image) : int, ndarray (H, W, 3) float32
        The mean of frames 0 .. ``frame``: deterministic, and independent of how many frames are asked.
    """
    from ..renderer import default_renderer
    if int(frames) < 1:
        raise ValueError(f"progressive needs frames >= 1; got {frames!r}")
    options = {**options, "sss": "traced"}
    r = default_renderer(ctx)
    total = None
    for k in range(int(frames)):
        img = r.render(scene, width, height, **{**options, "sss_seed": k}).astype(np.float64)
        total = img if total is None else total + img
        yield k, (total / (k + 1)).astype(np.float32)
