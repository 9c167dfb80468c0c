"""Environment maps: float64 twins of the mapping chunks, the procedural environments, and the
GPU textures (upload, conversion between lat-long, cube and sphere maps on the GPU).

Twins (same names and arguments as the GLSL in ``shaders/envmap/``):
``latlong_uv``, ``latlong_dir``, ``sphere_uv``, ``sphere_dir``, ``env_white``, ``env_sky``,
``env_studio``. Map conventions are those of CONVENTIONS.md.
"""
from __future__ import annotations

import numpy as np

PI = np.pi
SUN_DIR = np.array([0.4, 0.5, -0.6]) / np.linalg.norm([0.4, 0.5, -0.6])
SUN_COS_IN = np.cos(np.radians(2.5))
SUN_COS_OUT = np.cos(np.radians(3.5))


# ----------------------------------------------------------------------------- mapping twins

def latlong_uv(d):
    """Blinn & Newell lat-long coordinates of unit directions ``d`` (..., 3) -> (..., 2).

    ``u = 0.5 + atan2(d.x, -d.z) / (2 pi)``, ``v = atan2(|d.xz|, d.y) / pi``; at the poles
    (``|d.xz| < 1e-12``) u is 0.5.
    """
    d = np.asarray(d, np.float64)
    r = np.hypot(d[..., 0], d[..., 2])
    u = np.where(r < 1e-12, 0.5, 0.5 + np.arctan2(d[..., 0], -d[..., 2]) / (2 * PI))
    v = np.arctan2(r, d[..., 1]) / PI
    return np.stack([u, v], -1)


def latlong_dir(uv):
    """Inverse of :func:`latlong_uv`: (..., 2) -> unit directions (..., 3)."""
    uv = np.asarray(uv, np.float64)
    phi = 2 * PI * (uv[..., 0] - 0.5)
    theta = PI * uv[..., 1]
    return np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)


def sphere_uv(r):
    """GL_SPHERE_MAP coordinates of view-space directions ``r`` (viewer on +Z); m >= 1e-6."""
    r = np.asarray(r, np.float64)
    m = 2 * np.sqrt(r[..., 0] ** 2 + r[..., 1] ** 2 + (r[..., 2] + 1) ** 2)
    m = np.maximum(m, 1e-6)
    return np.stack([r[..., 0] / m + 0.5, r[..., 1] / m + 0.5], -1)


def sphere_dir(st):
    """Inverse of :func:`sphere_uv`: the reflection off a mirrored ball seen along -Z."""
    st = np.asarray(st, np.float64)
    xy = 2 * st - 1
    rr = np.sum(xy * xy, -1, keepdims=True)
    xy = np.where(rr >= 1, xy / np.sqrt(np.maximum(rr, 1e-300)), xy)
    n = np.concatenate([xy, np.sqrt(np.maximum(0, 1 - np.sum(xy * xy, -1, keepdims=True)))], -1)
    i = np.array([0.0, 0.0, -1.0])
    return i - 2 * np.sum(n * i, -1, keepdims=True) * n


# ----------------------------------------------------------------------------- procedural twins

def _smoothstep(e0, e1, x):
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def env_white(d):
    """Uniform radiance 1 (the white furnace)."""
    d = np.asarray(d, np.float64)
    return np.ones(d.shape[:-1] + (3,))


def env_sky(d):
    """Sky gradient, a sun 2.5-3.5 degrees across at about 50x the sky, and plain ground."""
    d = np.asarray(d, np.float64)
    y = np.clip(d[..., 1], -1, 1)[..., None]
    horizon = np.array([1.0, 0.92, 0.80])
    zenith = np.array([0.22, 0.42, 0.95])
    sky = horizon + (zenith - horizon) * _smoothstep(0.0, 0.6, y)
    ground = np.array([0.30, 0.26, 0.22])
    c = ground + (sky - ground) * _smoothstep(-0.03, 0.03, y)
    cs = np.sum(d * SUN_DIR, -1)[..., None]
    c = c + np.array([50.0, 46.0, 38.0]) * _smoothstep(SUN_COS_OUT, SUN_COS_IN, cs)
    c = c + np.array([1.5, 1.3, 1.0]) * np.maximum(cs, 0.0) ** 64
    return c


def env_panel(az, el, az0, el0, hw, hh):
    """Smooth-edged rectangle in (azimuth, elevation), radians."""
    da = np.abs(np.mod(az - az0 + PI, 2 * PI) - PI)
    return _smoothstep(hw, hw - 0.04, da) * _smoothstep(hh, hh - 0.04, np.abs(el - el0))


def env_studio(d):
    """The default environment: :func:`env_sky`, a checkered ground and four coloured panels."""
    d = np.asarray(d, np.float64)
    c = env_sky(d)
    y = np.clip(d[..., 1], -1, 1)
    p = d[..., [0, 2]] / np.maximum(-y, 1e-3)[..., None]
    k = _smoothstep(-0.15, 0.15, np.sin(PI * p[..., 0]) * np.sin(PI * p[..., 1]))
    fade = np.exp(-0.12 * np.linalg.norm(p, axis=-1)) * _smoothstep(0.0, -0.03, y)
    ground = 1 + ((0.35 + 1.25 * k) - 1) * fade
    c = c * np.where(y < 0, ground, 1.0)[..., None]
    az = np.arctan2(d[..., 0], -d[..., 2])
    el = np.arcsin(y)
    for col, a0, e0, hw, hh in (((0.3, 3.0, 0.4), 0.0, 0.25, 0.35, 0.22),
                                ((4.0, 0.35, 0.25), -1.05, 0.10, 0.30, 0.30),
                                ((0.3, 0.6, 4.0), 1.05, 0.10, 0.30, 0.30),
                                ((3.0, 2.6, 0.3), PI, 0.15, 0.45, 0.25)):
        c = c + np.array(col) * env_panel(az, el, a0, e0, hw, hh)[..., None]
    return c


PROCEDURAL_FUNCS = {"studio": env_studio, "sky": env_sky, "white": env_white}


# ----------------------------------------------------------------------------- sampling twins

def latlong_bilinear(img, d):
    """Bilinear lat-long lookup in float64 (CONVENTIONS.md): continuous pixel coordinates
    ``(u*w - 0.5, v*h - 0.5)``, wrapping in u and clamping in v."""
    img = np.asarray(img, np.float64)
    h, w = img.shape[:2]
    uv = latlong_uv(d)
    x = uv[..., 0] * w - 0.5
    y = np.clip(uv[..., 1] * h - 0.5, 0, h - 1)
    x0 = np.floor(x).astype(np.int64)
    y0 = np.minimum(np.floor(y).astype(np.int64), h - 2) if h > 1 else np.zeros_like(x0)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    x0m, x1m = x0 % w, (x0 + 1) % w
    y1 = np.minimum(y0 + 1, h - 1)
    top = img[y0, x0m] * (1 - fx) + img[y0, x1m] * fx
    bot = img[y1, x0m] * (1 - fx) + img[y1, x1m] * fx
    return top * (1 - fy) + bot * fy


def latlong_texel_dirs(h, w=None):
    """Directions of the texel centres of an (h, 2h) lat-long map, (h, w, 3) float64."""
    w = w or 2 * h
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    uu, vv = np.meshgrid(u, v)
    return latlong_dir(np.stack([uu, vv], -1))


def evaluate(env, dirs):
    """Float64 radiance of ``env`` along ``dirs`` (..., 3)."""
    if env.kind == "procedural":
        return PROCEDURAL_FUNCS[env.name](dirs)
    if env.kind == "latlong":
        return latlong_bilinear(env.data, dirs)
    raise NotImplementedError(f"no float64 evaluation for {env.kind} environments; use a lat-long or procedural one")


# ----------------------------------------------------------------------------- GPU textures

def glsl_defines(kind, name=""):
    """The defines that make ``environment()`` read a map of ``kind``."""
    d = {f"ENVMAP_TYPE_{kind.upper()}": True}
    if kind == "procedural":
        d["ENV_PROCEDURAL"] = f"env_{name}"
    return d


def upload_latlong(ctx, img):
    """A trilinear, mipmapped RGB32F texture: REPEAT in u, CLAMP_TO_EDGE in v."""
    img = np.ascontiguousarray(img, np.float32)
    h, w = img.shape[:2]
    tex = ctx.texture((w, h), 3, img.tobytes(), dtype="f4")
    tex.repeat_x, tex.repeat_y = True, False
    tex.build_mipmaps()
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    return tex


def upload_sphere(ctx, img):
    img = np.ascontiguousarray(img, np.float32)
    n = img.shape[0]
    tex = ctx.texture((n, n), 3, img.tobytes(), dtype="f4")
    tex.repeat_x = tex.repeat_y = False
    tex.build_mipmaps()
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    return tex


def upload_cube(ctx, faces):
    faces = np.ascontiguousarray(faces, np.float32)
    n = faces.shape[1]
    tex = ctx.texture_cube((n, n), 3, faces.tobytes(), dtype="f4")
    tex.build_mipmaps()
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    return tex


#: cube faces in GL order: (major axis, s axis, t axis) such that d = ma + sc*S + tc*T
CUBE_FACES = (
    ((1, 0, 0), (0, 0, -1), (0, -1, 0)),    # +X: sc = -rz, tc = -ry
    ((-1, 0, 0), (0, 0, 1), (0, -1, 0)),    # -X: sc = +rz, tc = -ry
    ((0, 1, 0), (1, 0, 0), (0, 0, 1)),      # +Y: sc = +rx, tc = +rz
    ((0, -1, 0), (1, 0, 0), (0, 0, -1)),    # -Y: sc = +rx, tc = -rz
    ((0, 0, 1), (1, 0, 0), (0, -1, 0)),     # +Z: sc = +rx, tc = -ry
    ((0, 0, -1), (-1, 0, 0), (0, -1, 0)),   # -Z: sc = -rx, tc = -ry
)
