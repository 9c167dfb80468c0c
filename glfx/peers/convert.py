"""One conversion: a :class:`glfx.Scene` to a Mitsuba 3 scene description (its dict API).

Conventions matched (CONVENTIONS.md on the glfx side, Mitsuba 3's plugin sources on the other):

* **Camera.** Mitsuba's ``perspective`` sensor, ``fov_axis="y"``, ``fov = fov_y`` and
  ``to_world = look_at(eye, target, up)``. Mitsuba's frame is ``(left, up_cam, forward)`` with
  ``left = cross(up, forward) = -right``; its film maps x in [0, 1] from left to right and y from
  the top row down, so film position ``((j + 0.5)/W, (i + 0.5)/H)`` is glfx's pixel (i, j) centre
  ray. The film is ``hdrfilm`` with a ``box`` pixel filter (a pixel is the mean over its square).
* **Environment.** Mitsuba's ``envmap`` reads direction ``v = to_world^-1 d`` at
  ``u_m = atan2(v.x, -v.z) / 2pi``, ``v_m = acos(v.y) / pi``; glfx's lat-long is
  ``u = 0.5 + atan2(d.x, -d.z) / 2pi`` with the same v. A half turn about +Y
  (:data:`ENV_TO_WORLD`) maps ``(x, z) -> (-x, -z)``, which adds pi to the azimuth, so
  ``u_m = u`` (mod 1) and the map's columns keep glfx's order. Mitsuba samples the map bilinearly
  with texel centres at ``u = (k + 0.5)/W`` (as glfx does) but rows at ``v = i/(H - 1)``, poles
  included (glfx: ``(i + 0.5)/H``), so every environment, procedural or a map, is baked anew at
  Mitsuba's texel directions (:func:`texel_directions`) from glfx's own float64 evaluation
  (:func:`glfx.envmap.evaluate`), by default 3072 rows (0.06 degrees per texel).
* **Meshes** go in world space as drawn by glfx (split at creases over 30 degrees, vertex normals
  interpolated), wound outward; a mirroring transform flips the winding as glfx's tracer does.
* **Materials.** ``Glass``: ``dielectric`` with ``int_ior`` = the glass's index and ``ext_ior`` =
  the index of the medium around it (air 1.0, not Mitsuba's default 1.000277; for
  ``Object(..., inside=other)`` the other object's index), and, when it absorbs, a
  ``homogeneous`` interior medium with ``sigma_t = -ln(color)/depth`` and albedo 0 (pure
  absorption: Beer-Lambert along every path). ``Translucent``: the same boundary with
  ``sigma_t = sigma_a + sigma_s``, ``albedo = sigma_s/sigma_t`` and an ``hg`` phase function of
  mean cosine g. ``Mirror``: ``conductor`` of material ``none`` (reflectance 1) times the colour.
  ``Diffuse``: a two-sided ``diffuse``. ``Light``: ``directional`` with ``irradiance = color``.
* **Lights.** A ``Light`` is Mitsuba's ``directional`` emitter with ``irradiance = color``. A
  path tracer cannot connect a delta light through a smooth (delta) refraction, so with the
  environment left out (``lighting="lights"``, glfx's translucent shading) a ``Translucent``
  boundary becomes a ``roughdielectric`` of GGX alpha 0.02 (next-event estimation then connects
  at every boundary vertex; it still converges slowly), and where glass is lit the lights become
  discs of 2 degrees of the same irradiance (:func:`sun_discs`).
* **Dispersion.** A Mitsuba RGB render has one index per interface. A dispersive glass is
  rendered once per colour channel with that channel's index (``Glass.ior_channels()``, glfx's
  ``dispersion="rgb"``) and each render gives its own channel (``channel=`` here;
  :func:`glfx.peers.render` runs the three); ``channel=None`` uses n_d (glfx's ``dispersion="none"``).

Every function here except :func:`texel_directions`, :func:`bake_environment` and
:func:`describe` needs Mitsuba imported with a variant set; glfx runs them in a child process
(:mod:`glfx.peers.worker`) so Mitsuba never shares glfx's process or its EGL context.
"""
from __future__ import annotations

import math
import warnings

import numpy as np

ENV_TO_WORLD_DEG = 180.0
"""Rotation about +Y (degrees) taking a map in glfx's column order to Mitsuba's envmap frame."""
ENV_HEIGHT = 3072
"""Default rows of the lat-long map baked for Mitsuba's envmap (twice as many columns)."""
SUN_HALF_ANGLE_DEG = 2.0
"""Half-angle of the disc a ``Light`` becomes when it must reach a medium through a smooth
dielectric (:func:`sun_discs`): a delta light cannot be reached there by a path tracer."""
TRANSLUCENT_ROUGHNESS = 0.02
"""GGX alpha of a ``Translucent`` boundary lit by lights only: a rough boundary lets Mitsuba's
next-event estimation reach a directional light from inside the medium (a smooth one cannot)."""
SUN_MAP_HEIGHT = 1024
"""Rows of the lat-long map holding the sun discs (0.18 degrees per texel)."""
CREASE_DEG = 30.0
"""glfx's renderer splits vertex normals at creases sharper than this (``renderer.GpuMesh``)."""


# ----------------------------------------------------------------------------- environment

def texel_directions(height: int) -> np.ndarray:
    """Unit directions of the texels of Mitsuba's envmap, in glfx's world frame.

    Parameters
    ----------
    height : int
        Rows, >= 3 (Mitsuba's minimum); the map has ``2 * height`` columns.

    Returns
    -------
    (height, 2 height, 3) float64
        Row i at polar angle ``pi i / (height - 1)`` (row 0 straight up, the last straight
        down), column k at glfx's ``u = (k + 0.5) / (2 height)``.
    """
    h = int(height)
    if h < 3:
        raise ValueError(f"a Mitsuba environment map needs at least 3 rows; got {height}")
    from ..envmap import latlong_dir
    u = (np.arange(2 * h) + 0.5) / (2 * h)
    v = np.arange(h) / (h - 1)
    uv = np.stack(np.broadcast_arrays(u[None, :], v[:, None]), -1)
    return latlong_dir(uv)


def bake_environment(env, height: int = ENV_HEIGHT, camera=None, evaluate=None) -> np.ndarray:
    """The environment as Mitsuba's envmap bitmap (read with :data:`ENV_TO_WORLD_DEG`).

    Parameters
    ----------
    env : glfx.Environment
    height : int, default :data:`ENV_HEIGHT`
        Rows (columns are twice as many).
    camera : glfx.Camera, optional
        For a sphere map, whose directions are in the camera's view space.
    evaluate : callable, optional
        ``evaluate(dirs) -> (..., 3)`` radiance; by default :func:`glfx.envmap.evaluate` in
        float64 (exact for procedural environments, glfx's bilinear twin for maps), row block
        by row block.

    Returns
    -------
    (height, 2 height, 3) float32
        Linear radiance, finite and >= 0.
    """
    from .. import envmap as envmaps
    view = camera.view_matrix() if (camera is not None and env.kind == "sphere") else None
    fn = evaluate or (lambda d: envmaps.evaluate(env, d, view=view))
    dirs = texel_directions(height)
    out = np.empty(dirs.shape, np.float32)
    step = max(1, (1 << 20) // dirs.shape[1])
    for r in range(0, dirs.shape[0], step):
        out[r:r + step] = fn(dirs[r:r + step])
    if not np.all(np.isfinite(out)) or out.min() < 0:
        raise ValueError("the baked environment has non-finite or negative radiance")
    return out


def sun_discs(lights, height: int = SUN_MAP_HEIGHT, half_angle_deg: float = SUN_HALF_ANGLE_DEG) -> np.ndarray:
    """Each directional light as a small uniform disc in a map for Mitsuba's envmap.

    A path tracer cannot reach a delta (directional) light from inside a medium through a
    smooth dielectric: the refraction would have to hit one exact direction. A disc of
    half-angle ``alpha`` centred on ``-direction`` can be hit; its radiance is normalised
    with the map's own texel solid angles so that the irradiance on a surface facing it is
    exactly the light's ``color`` (about ``color / (pi sin^2 alpha)``). Its edge is smoothed
    over the outer tenth of ``alpha`` so the map's bilinear lookup does not alias.

    Parameters
    ----------
    lights : sequence of glfx.Light
    height : int, default :data:`SUN_MAP_HEIGHT`
    half_angle_deg : float, default :data:`SUN_HALF_ANGLE_DEG`
        In (0, 30].

    Returns
    -------
    (height, 2 height, 3) float32
    """
    if not 0.0 < float(half_angle_deg) <= 30.0:
        raise ValueError(f"half_angle_deg must be in (0, 30]; got {half_angle_deg}")
    d = texel_directions(height)
    h = d.shape[0]
    theta = np.pi * np.arange(h) / (h - 1)
    solid = (2 * np.pi / d.shape[1]) * (np.pi / (h - 1)) * np.maximum(np.sin(theta), 0.0)
    solid[[0, -1]] = (2 * np.pi / d.shape[1]) * (1 - np.cos(np.pi / (2 * (h - 1))))   # the pole caps
    a = math.radians(half_angle_deg)
    out = np.zeros(d.shape, np.float64)
    for li in lights:
        c = -np.asarray(li.direction, np.float64)
        ang = np.arccos(np.clip(d @ c, -1.0, 1.0))
        t = np.clip((a - ang) / (0.1 * a), 0.0, 1.0)
        w = t * t * (3 - 2 * t)
        e = float(np.sum(w * np.maximum(d @ c, 0.0) * solid[:, None]))       # irradiance of radiance 1
        if e <= 0:
            raise ValueError(f"sun disc of {half_angle_deg} degrees is smaller than the map's texels at {height} rows")
        out += w[..., None] * np.asarray(li.color, np.float64) / e
    return out.astype(np.float32)


# ----------------------------------------------------------------------------- description

def _shaded(mesh):
    """The mesh as glfx's renderer draws it (vertex normals split at :data:`CREASE_DEG`)."""
    import trimesh
    return trimesh.graph.smooth_shade(mesh, angle=np.radians(CREASE_DEG)) if len(mesh.faces) else mesh


def world_mesh(obj):
    """``(vertices, normals, faces)`` of an object in world space as glfx draws it, wound outward.

    Returns
    -------
    vertices : (V, 3) float64
    normals : (V, 3) float64
        Unit, transformed by the inverse transpose.
    faces : (F, 3) int64
    """
    m = _shaded(obj.mesh)
    M = np.asarray(obj.transform, np.float64)
    v = np.asarray(m.vertices, np.float64) @ M[:3, :3].T + M[:3, 3]
    n = np.asarray(m.vertex_normals, np.float64) @ np.linalg.inv(M[:3, :3])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    f = np.asarray(m.faces, np.int64)
    if np.linalg.det(M[:3, :3]) < 0:
        f = f[:, [0, 2, 1]]
    return v, n, f


def _glass_ior(material, channel):
    if channel is None:
        return float(material.ior_d)
    return float(material.ior_channels()[channel])


def _ior(material, channel) -> float:
    """Index of refraction of an object's material (1.0 for opaque ones)."""
    from ..materials import Glass
    from ..materials import Translucent
    if isinstance(material, Glass):
        return _glass_ior(material, channel)
    if isinstance(material, Translucent):
        return float(material.ior)
    return 1.0


def _medium(material):
    """``(sigma_t, albedo, g)`` of the medium inside a material, or None (clear or opaque)."""
    from ..materials import Glass
    from ..materials import Translucent
    if isinstance(material, Glass) and material.absorbs:
        return np.asarray(material.sigma(), float), np.zeros(3), 0.0
    if isinstance(material, Translucent):
        sa, ss = np.asarray(material.sigma_a, float), np.asarray(material.sigma_s, float)
        st = sa + ss
        return st, ss / st, float(material.g)
    return None


def describe(scene, channel=None, roughness: float = 0.0) -> list:
    """Per object: what it becomes in Mitsuba (plain data, no Mitsuba needed).

    Parameters
    ----------
    scene : glfx.Scene
    channel : {None, 0, 1, 2}
        Colour channel whose index a dispersive glass takes (None: n_d).
    roughness : float, default 0
        GGX alpha of ``Translucent`` boundaries (``roughdielectric``); 0 is smooth.

    Returns
    -------
    list of dict
        ``name``, ``bsdf`` (a Mitsuba dict), ``medium`` (``(sigma_t, albedo, g)`` or None),
        ``outside`` (index of the object around it, or None for air) and ``ext_ior``.

    Raises
    ------
    ValueError
        A material Mitsuba cannot be given (named), or an ``inside`` that is not in the scene.
    """
    from ..materials import Diffuse, Glass, Mirror
    from ..materials import Translucent
    index = {id(o): k for k, o in enumerate(scene.objects)}
    out = []
    for k, o in enumerate(scene.objects):
        m = o.material
        around = getattr(o, "inside", None)
        if around is not None and id(around) not in index:
            raise ValueError(f"object {k} ({o.name or 'unnamed'}) is inside an object that is not in the scene")
        outside = None if around is None else index[id(around)]
        ext = 1.0 if around is None else _ior(around.material, channel)
        if isinstance(m, Translucent) and roughness > 0:
            bsdf = {"type": "roughdielectric", "distribution": "ggx", "alpha": float(roughness),
                    "int_ior": _ior(m, channel), "ext_ior": ext}
        elif isinstance(m, (Glass, Translucent)):
            bsdf = {"type": "dielectric", "int_ior": _ior(m, channel), "ext_ior": ext}
        elif isinstance(m, Mirror):
            bsdf = {"type": "conductor", "material": "none", "specular_reflectance": _rgb(m.color)}
        elif isinstance(m, Diffuse):
            texture = getattr(m, "texture", None)
            if texture is not None or getattr(m, "checker", None) is not None:
                raise ValueError(f"object {k}: textured Diffuse materials (a world-space checker) are not converted "
                                 "to Mitsuba yet")
            bsdf = {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": _rgb(m.color)}}
        else:
            raise ValueError(f"object {k} ({o.name or 'unnamed'}): no Mitsuba equivalent for material "
                             f"{type(m).__name__}; the peer converts Glass, Translucent, Mirror and Diffuse")
        out.append({"name": o.name or f"object {k}", "bsdf": bsdf, "medium": _medium(m),
                    "outside": outside, "ext_ior": ext})
    return out


def _rgb(c):
    return {"type": "rgb", "value": [float(x) for x in c]}


def has_media(scene) -> bool:
    """True when some object holds a medium (absorbing glass or a translucent material)."""
    return any(_medium(o.material) is not None for o in scene.objects)


def dispersive(scene) -> bool:
    """True when some glass has a different index per colour channel."""
    from ..materials import Glass
    return any(isinstance(o.material, Glass) and o.material.dispersive for o in scene.objects)


# ----------------------------------------------------------------------------- Mitsuba objects

def _mi():
    """Mitsuba with the peer's variant set; in a process that has not loaded drjit yet, the
    libLLVM :func:`glfx.peers.find_libllvm` finds is named to it first (``DRJIT_LIBLLVM_PATH``)."""
    import os
    import sys

    from .install import PIP_HINT, VARIANT, PeerUnavailable, find_libllvm
    if "drjit" not in sys.modules and not os.environ.get("DRJIT_LIBLLVM_PATH"):
        lib, _ = find_libllvm()
        if lib:
            os.environ["DRJIT_LIBLLVM_PATH"] = lib
    try:
        import mitsuba as mi
    except ImportError as e:
        raise PeerUnavailable(f"converting a scene to Mitsuba needs Mitsuba 3 ({e}): {PIP_HINT}") from None
    if mi.variant() is None:
        mi.set_variant(VARIANT)
    return mi


def camera_dict(camera, width: int, height: int) -> dict:
    """Mitsuba ``perspective`` sensor of a glfx camera (see the module notes), ``hdrfilm`` + ``box``."""
    mi = _mi()
    return {"type": "perspective", "fov": float(camera.fov_y), "fov_axis": "y",
            "near_clip": 1e-3, "far_clip": 1e5,
            "to_world": mi.ScalarTransform4f().look_at(origin=[float(x) for x in camera.eye],
                                                      target=[float(x) for x in camera.target],
                                                      up=[float(x) for x in camera.up]),
            "film": {"type": "hdrfilm", "width": int(width), "height": int(height),
                     "rfilter": {"type": "box"}, "pixel_format": "rgb", "component_format": "float32"},
            "sampler": {"type": "independent"}}


def environment_dict(env_map) -> dict:
    """Mitsuba ``envmap`` of a map baked by :func:`bake_environment`."""
    mi = _mi()
    return {"type": "envmap", "bitmap": mi.Bitmap(np.array(env_map, dtype=np.float32, order="C")),
            "to_world": mi.ScalarTransform4f().rotate(axis=[0, 1, 0], angle=ENV_TO_WORLD_DEG)}


def medium_dict(sigma_t, albedo, g) -> dict:
    """Mitsuba ``homogeneous`` medium: RGB ``sigma_t`` (1 / world unit) carried by ``scale``."""
    st = np.asarray(sigma_t, float)
    scale = float(st.max()) if st.max() > 0 else 1.0
    return {"type": "homogeneous", "sigma_t": _rgb(st / scale), "scale": scale,
            "albedo": _rgb(np.clip(albedo, 0.0, 1.0)), "phase": {"type": "hg", "g": float(g)}}


def mesh_object(name, vertices, normals, faces, bsdf, interior=None, exterior=None):
    """An in-memory Mitsuba ``Mesh`` with its BSDF and media."""
    mi = _mi()
    props = mi.Properties()
    props["bsdf"] = mi.load_dict(bsdf)
    if interior is not None:
        props["interior"] = interior
    if exterior is not None:
        props["exterior"] = exterior
    mesh = mi.Mesh(name, len(vertices), len(faces), props=props, has_vertex_normals=True)
    p = mi.traverse(mesh)
    p["vertex_positions"] = mi.Float(np.asarray(vertices, np.float32).ravel())
    p["vertex_normals"] = mi.Float(np.asarray(normals, np.float32).ravel())
    p["faces"] = mi.UInt32(np.asarray(faces, np.uint32).ravel())
    p.update()
    return mesh


def light_model(scene, lighting: str) -> str:
    """``"disc"`` when, with the environment left out (``lighting="lights"``), the lights must
    light glass (a smooth boundary, which no path can connect through to a delta light), else
    ``"directional"`` (translucent boundaries are then made rough: :data:`TRANSLUCENT_ROUGHNESS`)."""
    from ..materials import Glass
    glass = any(isinstance(o.material, Glass) for o in scene.objects)
    return "disc" if lighting == "lights" and glass and scene.lights else "directional"


def to_mitsuba(scene, width: int, height: int, *, env_map=None, env_height: int = ENV_HEIGHT,
               channel=None, lighting: str = "all", max_depth=None, lights: str = "auto",
               sun_half_angle: float = SUN_HALF_ANGLE_DEG, roughness=None, environment=None) -> dict:
    """The Mitsuba 3 scene dict of a glfx scene (``mi.load_dict(to_mitsuba(...))``).

    Parameters
    ----------
    scene : glfx.Scene
    width, height : int
        Film size, pixels.
    env_map : (H, 2H, 3) float array, optional
        The environment already baked by :func:`bake_environment` (baked here when omitted).
    env_height : int, default :data:`ENV_HEIGHT`
        Rows of the bake when ``env_map`` is omitted.
    channel : {None, 0, 1, 2}, default None
        Colour channel whose index a dispersive glass takes; ``None`` gives it n_d. A Mitsuba
        RGB render has one index per interface: render once per channel for dispersion.
    lighting : {"all", "lights"}, default "all"
        ``"lights"`` leaves the environment out, so only the scene's lights illuminate the
        objects (glfx's translucent shading; the background is put back by
        :func:`glfx.peers.render`).
    max_depth : int, optional
        Longest path (Mitsuba counts every surface and medium event). Default: 64, or
        unlimited (``-1``, Russian roulette after 5) when a translucent medium scatters.
    lights : {"auto", "directional", "disc"}, default "auto"
        Each ``Light`` as Mitsuba's ``directional`` emitter (irradiance = colour), or as a
        small disc of the same irradiance (:func:`sun_discs`), which paths leaving a medium
        through a smooth dielectric can reach; ``"auto"``: :func:`light_model`.
    sun_half_angle : float, default :data:`SUN_HALF_ANGLE_DEG`
        Degrees, for ``lights="disc"``.
    roughness : float, optional
        GGX alpha of ``Translucent`` boundaries; default :data:`TRANSLUCENT_ROUGHNESS` with
        ``lighting="lights"`` (so the lights reach the medium), else 0 (smooth, as glfx).
    environment : mitsuba Emitter, optional
        An envmap already loaded (shared between the per-channel scenes of a dispersive glass);
        replaces ``env_map`` and the sun discs.

    Returns
    -------
    dict
        Mitsuba's dict API: ``integrator`` (``path``, or ``volpath`` when an object holds a
        medium), ``sensor``, ``environment`` (an ``envmap``), one in-memory mesh per object,
        one ``directional`` emitter per light (or the lights as discs in the envmap).
    """
    if channel not in (None, 0, 1, 2):
        raise ValueError(f"channel must be None, 0, 1 or 2; got {channel!r}")
    if lighting not in ("all", "lights"):
        raise ValueError(f"lighting must be 'all' or 'lights'; got {lighting!r}")
    if channel is None and dispersive(scene):
        warnings.warn("the scene's glass is dispersive; a single Mitsuba RGB render gives it n_d "
                      "(render once per channel with channel=0, 1, 2 for rgb dispersion)", UserWarning, stacklevel=2)
    mi = _mi()
    from ..materials import Translucent
    scatters = any(isinstance(o.material, Translucent) for o in scene.objects)
    if max_depth is None:
        max_depth = -1 if scatters else 64
    media = has_media(scene)
    d = {"type": "scene",
         "integrator": {"type": "volpath" if media else "path", "max_depth": int(max_depth), "rr_depth": 5},
         "sensor": camera_dict(scene.camera, width, height)}
    model = light_model(scene, lighting) if lights == "auto" else lights
    if model not in ("directional", "disc"):
        raise ValueError(f"lights must be 'auto', 'directional' or 'disc'; got {lights!r}")
    if model == "disc" and lighting == "all":
        raise ValueError("lights='disc' puts the lights in the envmap, which lighting='all' holds the environment in")
    if environment is not None:
        d["environment"] = environment
    elif lighting == "all":
        if env_map is None:
            env_map = bake_environment(scene.environment, env_height, scene.camera)
        d["environment"] = environment_dict(env_map)
    elif model == "disc":
        d["environment"] = environment_dict(sun_discs(scene.lights, half_angle_deg=sun_half_angle))
    if roughness is None:
        roughness = TRANSLUCENT_ROUGHNESS if lighting == "lights" else 0.0
    info = describe(scene, channel, roughness)
    mediums = [None if i["medium"] is None else mi.load_dict(medium_dict(*i["medium"])) for i in info]
    for k, (o, i) in enumerate(zip(scene.objects, info)):
        v, n, f = world_mesh(o)
        ext = None if i["outside"] is None else mediums[i["outside"]]
        d[f"object_{k}"] = mesh_object(i["name"], v, n, f, i["bsdf"], interior=mediums[k], exterior=ext)
    for k, li in enumerate(scene.lights if model == "directional" else ()):
        d[f"light_{k}"] = {"type": "directional", "direction": [float(x) for x in li.direction],
                           "irradiance": _rgb(li.color)}
    if not scene.lights and lighting == "lights":
        raise ValueError("lighting='lights' with a scene that has no lights: nothing would light it")
    return d


def fov_x(camera, width, height) -> float:
    """Horizontal field of view in degrees (for checks against Mitsuba's ``fov_axis="x"``)."""
    t = math.tan(math.radians(camera.fov_y) / 2) * width / height
    return math.degrees(2 * math.atan(t))
