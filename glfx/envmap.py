"""Environment maps (slide "Environment Mapping"): the float64 twins of the mapping chunks, the
procedural environments, the sampling twins and texel geometry. The GPU side (upload, conversion
between lat-long, cube and sphere maps, read-back, lookups at given directions) is
:mod:`glfx.passes.envmap_bake`; the effect and its passes are :mod:`glfx.passes.envmap`.

Twins (same names and argument order as the GLSL in ``shaders/envmap/``, tested through
:mod:`glfx.twin_specs.envmap`): ``latlong_uv``, ``latlong_dir``, ``sphere_uv``, ``sphere_dir``,
``cube_face_uv``, ``cube_dir``, ``env_white``, ``env_sky``, ``env_panel``, ``env_studio``.
The sampling twins ``latlong_bilinear``, ``sphere_sample_bilinear`` and ``cube_sample_bilinear``
reproduce the GPU's level-0 bilinear lookups (seamless across cube faces). Map conventions are
those of CONVENTIONS.md; the cube face table is PHYSICS.md section 9.
"""
from __future__ import annotations

import numpy as np
from .numerics import smoothstep as _smoothstep

PI = np.pi
SUN_DIR = np.array([0.4, 0.5, -0.6]) / np.linalg.norm([0.4, 0.5, -0.6])
SUN_COS_IN = np.cos(np.radians(2.5))
SUN_COS_OUT = np.cos(np.radians(3.5))
SPHERE_RIM_M = 1e-6
"""Below this ``m`` a direction is the sphere map's singular point ``(0, 0, -1)``."""


# ----------------------------------------------------------------------------- mapping twins

def latlong_uv(d):
    """Blinn & Newell lat-long coordinates of directions.

    Parameters
    ----------
    d : (..., 3) float
        Unit world directions.

    Returns
    -------
    (..., 2) float64
        ``u = 0.5 + atan2(d.x, -d.z) / (2 pi)`` in [0, 1] (the seam u = 0 = 1 looks along +Z),
        ``v = atan2(|d.xz|, d.y) / pi`` in [0, 1] (0 straight up). At the poles
        (``|d.xz| < 1e-12``), where atan2(0, 0) is undefined, u is 0.5.
    """
    d = np.asarray(d, np.float64)
    r = np.hypot(d[..., 0], d[..., 2])
    u = np.where(r < 1e-12, 0.5, 0.5 + np.arctan2(d[..., 0], -d[..., 2]) / (2 * PI))
    v = np.arctan2(r, d[..., 1]) / PI
    return np.stack([u, v], -1)


def latlong_dir(uv):
    """Inverse of :func:`latlong_uv`: ``phi = 2 pi (u - 0.5)``, ``theta = pi v``.

    Parameters
    ----------
    uv : (..., 2) float
        Lat-long coordinates; u wraps, v in [0, 1].

    Returns
    -------
    (..., 3) float64
        ``(sin theta sin phi, cos theta, -sin theta cos phi)``.
    """
    uv = np.asarray(uv, np.float64)
    phi = 2 * PI * (uv[..., 0] - 0.5)
    theta = PI * uv[..., 1]
    return np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)


def sphere_uv(r):
    """GL_SPHERE_MAP coordinates (Miller & Hoffman) of view-space directions.

    Parameters
    ----------
    r : (..., 3) float
        Unit directions in view space (viewer on +Z).

    Returns
    -------
    (..., 2) float64
        ``(s, t) = r.xy / m + 1/2`` with ``m = 2 sqrt(r.x^2 + r.y^2 + (r.z + 1)^2)``; row 0 of a
        sphere image is t = 1. At the rim singularity ``r = (0, 0, -1)`` (``m < 1e-6``) the rim
        point ``(1, 1/2)``: every rim point holds that one direction.
    """
    r = np.asarray(r, np.float64)
    m = 2 * np.sqrt(r[..., 0] ** 2 + r[..., 1] ** 2 + (r[..., 2] + 1) ** 2)
    rim_singularity = m < SPHERE_RIM_M
    m = np.where(rim_singularity, 1.0, m)
    s = np.where(rim_singularity, 1.0, r[..., 0] / m + 0.5)
    t = np.where(rim_singularity, 0.5, r[..., 1] / m + 0.5)
    return np.stack([s, t], -1)


def sphere_dir(st):
    """Inverse of :func:`sphere_uv`: the reflection off a mirrored ball seen along -Z.

    Parameters
    ----------
    st : (..., 2) float
        Sphere-map coordinates; outside the unit disc the rim direction ``(0, 0, -1)``.

    Returns
    -------
    (..., 3) float64
        ``reflect((0, 0, -1), n)`` with the ball's normal ``n = (2s - 1, 2t - 1, sqrt(...))``.
    """
    st = np.asarray(st, np.float64)
    xy = 2 * st - 1
    rr = np.sum(xy * xy, -1, keepdims=True)
    outside = rr >= 1
    xy = np.where(outside, xy / np.sqrt(np.maximum(rr, 1e-300)), xy)
    n = np.concatenate([xy, np.where(outside, 0.0, np.sqrt(np.maximum(0, 1 - rr)))], -1)
    i = np.array([0.0, 0.0, -1.0])
    return i - 2 * np.sum(n * i, -1, keepdims=True) * n


#: Cube faces in GL order +X, -X, +Y, -Y, +Z, -Z: (major axis, s axis, t axis) with
#: ``d = major + sc * S + tc * T`` (PHYSICS.md section 9).
CUBE_FACES = (
    ((1, 0, 0), (0, 0, -1), (0, -1, 0)),    # +X: sc = -rz, tc = -ry
    ((-1, 0, 0), (0, 0, 1), (0, -1, 0)),    # -X: sc = +rz, tc = -ry
    ((0, 1, 0), (1, 0, 0), (0, 0, 1)),      # +Y: sc = +rx, tc = +rz
    ((0, -1, 0), (1, 0, 0), (0, 0, -1)),    # -Y: sc = +rx, tc = -rz
    ((0, 0, 1), (1, 0, 0), (0, -1, 0)),     # +Z: sc = +rx, tc = -ry
    ((0, 0, -1), (-1, 0, 0), (0, -1, 0)),   # -Z: sc = -rx, tc = -ry
)
#: Camera up vector that renders each face with a 90-degree camera (right = forward x up = S,
#: up_cam = T, so GL framebuffer row 0 is t = 0, texel row 0 of the face).
CUBE_UP = ((0, -1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1), (0, -1, 0), (0, -1, 0))
CUBE_FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")
_CUBE = np.asarray(CUBE_FACES, np.float64)


def cube_face_uv(d):
    """Face and coordinates of the OpenGL cube-map lookup along ``d``.

    Parameters
    ----------
    d : (..., 3) float
        Directions (any non-zero length).

    Returns
    -------
    (..., 3) float64
        ``(face, s, t)``: face 0..5 in GL order (as a float, like the GLSL twin), s and t in
        [0, 1]. Ties go to Z before Y before X, as llvmpipe breaks them; the zero vector gives
        ``(4, 0.5, 0.5)``.
    """
    d = np.asarray(d, np.float64)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    zf = (az >= ax) & (az >= ay)
    yf = ~zf & (ay >= ax)
    face = np.where(zf, np.where(z >= 0, 4, 5), np.where(yf, np.where(y >= 0, 2, 3), np.where(x >= 0, 0, 1)))
    sc = np.where(zf, np.where(z >= 0, x, -x), np.where(yf, x, np.where(x >= 0, -z, z)))
    tc = np.where(zf, -y, np.where(yf, np.where(y >= 0, z, -z), -y))
    ma = np.maximum(np.where(zf, az, np.where(yf, ay, ax)), 1e-30)
    return np.stack([face.astype(np.float64), 0.5 * (sc / ma + 1), 0.5 * (tc / ma + 1)], -1)


def cube_dir(face, st):
    """Inverse of :func:`cube_face_uv`: the unit direction through ``st`` of face ``face``.

    Parameters
    ----------
    face : (...) int
        0..5 in GL order (+X, -X, +Y, -Y, +Z, -Z).
    st : (..., 2) float
        Face coordinates; values outside [0, 1] extend the face's plane.
    """
    f = np.asarray(face).astype(np.int64)
    if np.any((f < 0) | (f > 5)):
        raise ValueError("cube face index must be 0..5 (+X, -X, +Y, -Y, +Z, -Z)")
    st = np.asarray(st, np.float64)
    c = 2 * st - 1
    m = _CUBE[f]
    d = m[..., 0, :] + c[..., :1] * m[..., 1, :] + c[..., 1:] * m[..., 2, :]
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


# ----------------------------------------------------------------------------- procedural twins

def env_white(d):
    """Uniform radiance 1 (the white furnace).

    Parameters
    ----------
    d : (..., 3) float
        Unit world directions.

    Returns
    -------
    (..., 3) float64
        Ones.
    """
    d = np.asarray(d, np.float64)
    return np.ones(d.shape[:-1] + (3,))


def env_sky(d):
    """Sky gradient, a sun and plain ground.

    Parameters
    ----------
    d : (..., 3) float
        Unit world directions.

    Returns
    -------
    (..., 3) float64
        Linear radiance: horizon (0.85, 0.80, 0.72) to zenith (0.18, 0.36, 0.85) over 0..0.6 in
        d.y, ground (0.30, 0.26, 0.22) below a 0.03 blend, a sun of (50, 46, 38) toward
        :data:`SUN_DIR`, 2.5 to 3.5 degrees in radius (smooth edge), and a cos^64 glow.
    """
    d = np.asarray(d, np.float64)
    y = np.clip(d[..., 1], -1, 1)[..., None]
    horizon = np.array([0.85, 0.80, 0.72])
    zenith = np.array([0.18, 0.36, 0.85])
    sky = horizon + (zenith - horizon) * _smoothstep(0.0, 0.6, y)
    ground = np.array([0.30, 0.26, 0.22])
    c = ground + (sky - ground) * _smoothstep(-0.03, 0.03, y)
    cs = np.sum(d * SUN_DIR, -1)[..., None]
    c = c + np.array([50.0, 46.0, 38.0]) * _smoothstep(SUN_COS_OUT, SUN_COS_IN, cs)
    c = c + np.array([1.5, 1.3, 1.0]) * np.maximum(cs, 0.0) ** 64
    return c


def env_panel(az, el, az0, el0, hw, hh):
    """Mask of a smooth-edged rectangle in (azimuth, elevation).

    Parameters
    ----------
    az, el : (...) float
        Direction's azimuth ``atan2(x, -z)`` and elevation, radians.
    az0, el0 : (...) float
        The panel's centre, radians (azimuth wraps).
    hw, hh : (...) float
        Half width and half height, radians, > 0.04 (the width of the soft edge).

    Returns
    -------
    (...) float64
        1 inside, 0 outside, smoothstep over the outer 0.04 rad.
    """
    da = np.abs(np.mod(az - az0 + PI, 2 * PI) - PI)
    return (1.0 - _smoothstep(hw - 0.04, hw, da)) * (1.0 - _smoothstep(hh - 0.04, hh, np.abs(el - el0)))


#: (colour, azimuth, elevation, half width, half height) of the studio's panels, radians;
#: azimuth 0 is -Z (the default camera's view), +pi/2 is +X.
STUDIO_PANELS = (((0.10, 1.60, 0.15), 0.0, 0.20, 0.14, 0.10),     # green, -Z
                 ((2.00, 0.12, 0.08), -0.55, 0.10, 0.20, 0.22),   # red, toward -X
                 ((0.10, 0.25, 2.00), 0.55, 0.10, 0.20, 0.22),    # blue, toward +X
                 ((1.80, 1.40, 0.10), PI, 0.15, 0.45, 0.25))      # yellow, +Z (the lat-long seam)


def env_studio(d):
    """The default environment: :func:`env_sky`, a checkered ground and four coloured HDR panels.

    Parameters
    ----------
    d : (..., 3) float
        Unit world directions.

    Returns
    -------
    (..., 3) float64
        Linear radiance. Below the horizon the ground is modulated by a checkerboard of unit
        squares on the plane y = -1 (0.35x to 1.6x), faded out toward the horizon; the panels
        of :data:`STUDIO_PANELS` are painted over the sky (not added to it), so they stay
        saturated after tone mapping and legible through glass.
    """
    d = np.asarray(d, np.float64)
    c = env_sky(d)
    y = np.clip(d[..., 1], -1, 1)
    p = d[..., [0, 2]] / np.maximum(-y, 1e-3)[..., None]
    k = _smoothstep(-0.15, 0.15, np.sin(PI * p[..., 0]) * np.sin(PI * p[..., 1]))
    fade = np.exp(-0.12 * np.linalg.norm(p, axis=-1)) * (1.0 - _smoothstep(-0.03, 0.0, y))
    ground = 1 + ((0.35 + 1.25 * k) - 1) * fade
    c = c * np.where(y < 0, ground, 1.0)[..., None]
    r = np.hypot(d[..., 0], d[..., 2])
    az = np.where(r > 0.0, np.arctan2(d[..., 0], -d[..., 2]), 0.0)   # the GLSL's guard of atan(0, 0)
    el = np.arctan2(y, r)
    for col, a0, e0, hw, hh in STUDIO_PANELS:
        m = env_panel(az, el, a0, e0, hw, hh)[..., None]
        c = c + (np.array(col) - c) * m
    return c


PROCEDURAL_FUNCS = {"studio": env_studio, "sky": env_sky, "white": env_white}


# ----------------------------------------------------------------------------- sampling twins

def _bilinear(img, x, y, wrap_x=False):
    """Bilinear lookup of ``img`` (H, W, C) at continuous texel coordinates (texel centres at
    integers), clamping to the edge texels (or wrapping in x)."""
    h, w = img.shape[:2]
    y = np.clip(y, 0, h - 1)
    if not wrap_x:
        x = np.clip(x, 0, w - 1)
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    if wrap_x:
        x0, x1 = x0 % w, (x0 + 1) % w
    else:
        x1 = np.minimum(x0 + 1, w - 1)
    y1 = np.minimum(y0 + 1, h - 1)
    top = img[y0, x0] * (1 - fx) + img[y0, x1] * fx
    bot = img[y1, x0] * (1 - fx) + img[y1, x1] * fx
    return top * (1 - fy) + bot * fy


def latlong_bilinear(img, d):
    """Bilinear lat-long lookup in float64 (CONVENTIONS.md).

    Parameters
    ----------
    img : (H, W, C) array
        Lat-long map, row 0 straight up.
    d : (..., 3) float
        Unit world directions.

    Returns
    -------
    (..., C) float64
        The map at continuous pixel coordinates ``(u*W - 0.5, v*H - 0.5)``, wrapping in u and
        clamping in v: the GPU's level-0 ``GL_LINEAR`` result.
    """
    img = np.asarray(img, np.float64)
    h, w = img.shape[:2]
    uv = latlong_uv(d)
    return _bilinear(img, uv[..., 0] * w - 0.5, uv[..., 1] * h - 0.5, wrap_x=True)


def sphere_sample_bilinear(img, r_view):
    """Bilinear sphere-map lookup in float64 (the twin of ``sphere_sample`` at mip level 0).

    Parameters
    ----------
    img : (N, N, C) array
        Sphere map stored like a photograph of a mirrored ball (row 0 is the top, t = 1).
    r_view : (..., 3) float
        Unit view-space directions (viewer on +Z).

    Returns
    -------
    (..., C) float64
        Clamped to the edge texels; ``r = (0, 0, -1)`` reads the rim point ``(1, 1/2)``.
    """
    img = np.asarray(img, np.float64)
    n = img.shape[0]
    st = sphere_uv(r_view)
    return _bilinear(img, st[..., 0] * n - 0.5, (1 - st[..., 1]) * n - 0.5)


def _cube_padded(faces):
    """Faces with a one-texel border taken from their neighbours, as seamless filtering reads
    them; a corner of the border is the mean of the three texels that meet at the cube corner."""
    n = faces.shape[1]
    k = np.arange(-1, n + 1)
    tt, ss = np.meshgrid((k + 0.5) / n, (k + 0.5) / n, indexing="ij")
    ring = np.ones((n + 2, n + 2), bool)
    ring[1:-1, 1:-1] = False
    out = np.zeros((6, n + 2, n + 2) + faces.shape[3:])
    out[:, 1:-1, 1:-1] = faces
    for f in range(6):
        d = cube_dir(np.full(ring.sum(), f), np.stack([ss[ring], tt[ring]], -1))
        fst = cube_face_uv(d)
        fi = fst[:, 0].astype(np.int64)
        col = np.clip(np.floor(fst[:, 1] * n), 0, n - 1).astype(np.int64)
        row = np.clip(np.floor(fst[:, 2] * n), 0, n - 1).astype(np.int64)
        out[f][ring] = faces[fi, row, col]
        for i, j, di, dj in ((0, 0, 1, 1), (0, n + 1, 1, -1), (n + 1, 0, -1, 1), (n + 1, n + 1, -1, -1)):
            out[f, i, j] = (out[f, i + di, j + dj] + out[f, i, j + dj] + out[f, i + di, j]) / 3
    return out


def cube_sample_bilinear(faces, d):
    """Bilinear cube-map lookup in float64 with seamless filtering (level 0).

    Parameters
    ----------
    faces : (6, N, N, C) array
        GL face order, each face stored with texel row 0 at t = 0 and column 0 at s = 0.
    d : (..., 3) float
        Directions (any non-zero length).

    Returns
    -------
    (..., C) float64
        The face chosen by :func:`cube_face_uv`, sampled at ``(s*N - 0.5, t*N - 0.5)``; texels
        beyond an edge come from the neighbouring face (``GL_TEXTURE_CUBE_MAP_SEAMLESS``).
    """
    faces = np.asarray(faces, np.float64)
    n = faces.shape[1]
    pad = _cube_padded(faces)
    fst = cube_face_uv(d)
    f = fst[..., 0].astype(np.int64)
    x = np.clip(fst[..., 1] * n + 0.5, 0, n + 1)
    y = np.clip(fst[..., 2] * n + 0.5, 0, n + 1)
    x0 = np.minimum(np.floor(x).astype(np.int64), n)
    y0 = np.minimum(np.floor(y).astype(np.int64), n)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    top = pad[f, y0, x0] * (1 - fx) + pad[f, y0, x0 + 1] * fx
    bot = pad[f, y0 + 1, x0] * (1 - fx) + pad[f, y0 + 1, x0 + 1] * fx
    return top * (1 - fy) + bot * fy


# ----------------------------------------------------------------------------- texel geometry

def latlong_texel_dirs(h, w=None):
    """Directions of the texel centres of an (h, w) lat-long map (w = 2h by default), float64."""
    w = w or 2 * h
    uu, vv = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    return latlong_dir(np.stack([uu, vv], -1))


def sphere_texel_dirs(n):
    """View-space directions of the texel centres of an (n, n) sphere map (row 0 at the top)."""
    ss, rows = np.meshgrid((np.arange(n) + 0.5) / n, (np.arange(n) + 0.5) / n)
    return sphere_dir(np.stack([ss, 1 - rows], -1))


def cube_texel_dirs(n):
    """Directions of the texel centres of an n x n cube map, (6, n, n, 3) in GL face order."""
    tt, ss = np.meshgrid((np.arange(n) + 0.5) / n, (np.arange(n) + 0.5) / n, indexing="ij")
    st = np.stack([ss, tt], -1)
    return np.stack([cube_dir(np.full((n, n), f), st) for f in range(6)])


def texel_corners(kind, size):
    """Directions of the texel corners of a map: (H+1, W+1, 3), or (6, N+1, N+1, 3) for a cube.

    ``kind`` is ``"latlong"`` (``size`` rows, 2 * size columns), ``"sphere"`` (size x size,
    view space) or ``"cube"`` (size x size per face).
    """
    g = np.arange(size + 1) / size
    if kind == "latlong":
        uu, vv = np.meshgrid(np.arange(2 * size + 1) / (2 * size), g)
        return latlong_dir(np.stack([uu, vv], -1))
    if kind == "sphere":
        ss, rows = np.meshgrid(g, g)
        return sphere_dir(np.stack([ss, 1 - rows], -1))
    if kind == "cube":
        tt, ss = np.meshgrid(g, g, indexing="ij")
        return np.stack([cube_dir(np.full(ss.shape, f), np.stack([ss, tt], -1)) for f in range(6)])
    raise ValueError(f"unknown map kind {kind!r}; known: latlong, sphere, cube")


def _triangle_solid_angle(a, b, c):
    """Solid angle of the spherical triangle a, b, c (Van Oosterom & Strackee 1983)."""
    num = np.abs(np.sum(a * np.cross(b, c), -1))
    den = 1 + np.sum(a * b, -1) + np.sum(b * c, -1) + np.sum(c * a, -1)
    return 2 * np.arctan2(num, den)


def texel_solid_angles(kind, size):
    """Solid angle (steradians) covered by each texel of a map, shaped like the map.

    ``kind`` and ``size`` as in :func:`texel_corners`. Over a whole map they sum to 4 pi.

    - lat-long: exactly ``(2 pi / W)(cos theta0 - cos theta1)``, shrinking as sin(theta) toward
      the poles (where the map wastes texels);
    - cube: exact spherical quads (a face's texel edges are great circles), shrinking by
      (1 + sc^2 + tc^2)^-3/2 toward a face corner, about 5.2x;
    - sphere: the map is equal-area, 16 / N^2 for every texel inside the disc (texels on the
      rim: 4 x their area inside the disc in (2s - 1, 2t - 1) units, from 16 x 16 sub-samples),
      0 outside; it is instead stretched without bound toward the rim (:func:`texel_extent`).
    """
    if kind == "latlong":
        theta = PI * np.arange(size + 1) / size
        band = (np.cos(theta[:-1]) - np.cos(theta[1:])) * (2 * PI / (2 * size))
        return np.repeat(band[:, None], 2 * size, 1)
    if kind == "sphere":
        sub = (np.arange(size * 16) + 0.5) / (size * 16) * 2 - 1
        inside = (sub[:, None] ** 2 + sub[None, :] ** 2) < 1
        frac = inside.reshape(size, 16, size, 16).mean((1, 3))
        return frac * 16.0 / size ** 2
    c = texel_corners(kind, size)
    a, b = c[..., :-1, :-1, :], c[..., :-1, 1:, :]
    d, e = c[..., 1:, :-1, :], c[..., 1:, 1:, :]
    return _triangle_solid_angle(a, b, e) + _triangle_solid_angle(a, e, d)


def texel_extent(kind, size):
    """Longest and shortest angular edge of each texel, radians: ``(longest, shortest)``, each
    shaped like the map (``kind`` and ``size`` as in :func:`texel_corners`). Their ratio is the
    texel's anisotropy: 1 at the lat-long equator (a W = 2H map), unbounded at the poles and at
    the sphere map's rim, at most about 1.4 on a cube."""
    c = texel_corners(kind, size)

    def arc(p, q):
        return np.arccos(np.clip(np.sum(p * q, -1), -1, 1))
    edges = np.stack([arc(c[..., :-1, :-1, :], c[..., :-1, 1:, :]), arc(c[..., 1:, :-1, :], c[..., 1:, 1:, :]),
                      arc(c[..., :-1, :-1, :], c[..., 1:, :-1, :]), arc(c[..., :-1, 1:, :], c[..., 1:, 1:, :])])
    return edges.max(0), edges.min(0)


# ----------------------------------------------------------------------------- environments

def evaluate(env, dirs, view=None):
    """Float64 radiance of an environment along unit world directions.

    Parameters
    ----------
    env : glfx.Environment
    dirs : (..., 3) float
        Unit world directions.
    view : (4, 4) float, optional
        World-to-view matrix a sphere map was made for (identity: view space is world space).

    Returns
    -------
    (..., 3) float64
        Exact for procedural environments; the level-0 bilinear twin for maps.
    """
    dirs = np.asarray(dirs, np.float64)
    if env.kind == "procedural":
        return PROCEDURAL_FUNCS[env.name](dirs)
    if env.kind == "latlong":
        return latlong_bilinear(env.data, dirs)
    if env.kind == "cube":
        return cube_sample_bilinear(env.data, dirs)
    if env.kind == "sphere":
        v = np.eye(3) if view is None else np.asarray(view, np.float64)[:3, :3]
        return sphere_sample_bilinear(env.data, dirs @ v.T)
    raise ValueError(f"unknown environment kind {env.kind!r}")


def cube_local_hit(P, d, r0, r1, r2, lo, hi):
    """Twin of GLSL ``cube_local_hit`` (``envmap/cube_local.glsl``): the ray parameter of the
    nearest hit in front of ``P`` of the ray ``(P, d)`` with the box ``[lo, hi]`` given in its own
    frame (``r0``..``r2``: the rows of the world-to-box matrix, translation in ``w``); the exit
    where ``P`` is inside; -1 where the ray misses. (..., 3)/(..., 4) arrays, float64."""
    P, d = np.asarray(P, np.float64), np.asarray(d, np.float64)
    rows = [np.asarray(r, np.float64) for r in (r0, r1, r2)]
    o = np.stack([np.sum(r[..., :3] * P, -1) + r[..., 3] for r in rows], -1)
    v = np.stack([np.sum(r[..., :3] * d, -1) for r in rows], -1)
    safe = np.where(np.abs(v) < 1e-20, np.where(v >= 0.0, 1e-20, -1e-20), v)
    ta, tb = (np.asarray(lo, np.float64) - o) / safe, (np.asarray(hi, np.float64) - o) / safe
    t0 = np.minimum(ta, tb).max(-1)
    t1 = np.maximum(ta, tb).min(-1)
    return np.where((t0 > t1) | (t1 <= 0.0), -1.0, np.where(t0 > 0.0, t0, t1))


def cube_local_direction(P, d, centre, t):
    """Twin of GLSL ``cube_local_direction``: ``P + t d - centre`` where ``t > 0`` (the ray met
    a proxy box), else ``d``."""
    P, d, c = (np.asarray(x, np.float64) for x in (P, d, centre))
    t = np.asarray(t, np.float64)[..., None]
    return np.where(t > 0.0, P + t * d - c, d)
