"""Environment maps: the float64 twins of the mapping chunks, the procedural environments, the
sampling twins, texel geometry, and the GPU side (upload, conversion between lat-long, cube and
sphere maps, read-back, lookups at given directions).

Twins (same names and argument order as the GLSL in ``shaders/envmap/``, registered in
:data:`TWIN_SPECS`): ``latlong_uv``, ``latlong_dir``, ``sphere_uv``, ``sphere_dir``,
``cube_face_uv``, ``cube_dir``, ``env_white``, ``env_sky``, ``env_panel``, ``env_studio``.
The sampling twins ``latlong_bilinear``, ``sphere_sample_bilinear`` and ``cube_sample_bilinear``
reproduce the GPU's level-0 bilinear lookups (seamless across cube faces). Map conventions are
those of CONVENTIONS.md; the cube face table is PHYSICS.md section 9.
"""
from __future__ import annotations

import numpy as np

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

def _smoothstep(e0, e1, x):
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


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


def as_environment(env):
    """An ``Environment`` from an ``Environment``, a procedural name (``"studio"``) or an
    (H, W, 3) lat-long array."""
    from .scene import Environment
    if isinstance(env, Environment):
        return env
    if isinstance(env, str):
        return Environment.procedural(env)
    return Environment.latlong(env)


def load(path, kind="latlong"):
    """Read an environment map file (``.hdr``, ``.exr``, ``.npy``, ``.png``, ``.jpg``).

    8-bit and 16-bit pictures are sRGB-decoded to linear radiance (:func:`glfx.imageio.read_image`);
    ``kind`` is ``"latlong"`` or ``"sphere"``. A cube map's six faces are one (6, N, N, 3) array:
    ``Environment.cube(numpy.load(path))``.
    """
    from .scene import Environment
    if kind not in ("latlong", "sphere"):
        raise ValueError(f"load() reads one image, a lat-long or sphere map; got kind {kind!r} "
                         "(a cube map is six faces: Environment.cube(numpy.load(path)))")
    return Environment.load(path, kind=kind)


# ----------------------------------------------------------------------------- GPU textures

def glsl_defines(kind, name=""):
    """The defines that make ``environment()`` read a map of ``kind``."""
    d = {f"ENVMAP_TYPE_{kind.upper()}": True}
    if kind == "procedural":
        d["ENV_PROCEDURAL"] = f"env_{name}"
    return d


def _finish(tex, ctx, repeat_x=False):
    tex.repeat_x, tex.repeat_y = repeat_x, False
    tex.build_mipmaps()
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    return tex


def upload_latlong(ctx, img):
    """A trilinear, mipmapped RGB32F texture: REPEAT in u, CLAMP_TO_EDGE in v (image row 0 is
    GL row 0, t = v)."""
    img = np.ascontiguousarray(img, np.float32)
    h, w = img.shape[:2]
    return _finish(ctx.texture((w, h), 3, img.tobytes(), dtype="f4"), ctx, repeat_x=True)


def upload_sphere(ctx, img):
    """A trilinear, mipmapped RGB32F sphere map, CLAMP_TO_EDGE (image row 0 is GL row 0)."""
    img = np.ascontiguousarray(img, np.float32)
    n = img.shape[0]
    return _finish(ctx.texture((n, n), 3, img.tobytes(), dtype="f4"), ctx)


def upload_cube(ctx, faces):
    """A trilinear, mipmapped RGB32F cube map from (6, N, N, 3) faces in GL order."""
    faces = np.ascontiguousarray(faces, np.float32)
    n = faces.shape[1]
    tex = ctx.texture_cube((n, n), 3, faces.tobytes(), dtype="f4")
    tex.build_mipmaps()
    tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
    return tex


def upload(ctx, env):
    """The texture of an environment map as it is (``None`` for procedural environments).

    Raises
    ------
    glfx.errors.LimitError
        When the map is larger than GL_MAX_TEXTURE_SIZE (GL_MAX_CUBE_MAP_TEXTURE_SIZE for a cube).
    """
    from . import context
    up = {"latlong": upload_latlong, "cube": upload_cube, "sphere": upload_sphere}
    if env.kind not in up:
        return None
    shape = env.data.shape
    limit = "GL_MAX_CUBE_MAP_TEXTURE_SIZE" if env.kind == "cube" else "GL_MAX_TEXTURE_SIZE"
    context.check_limit(ctx, limit, max(shape[-3:-1]),
                        f"the {env.kind} environment map {env.name!r} ({shape[-2]}x{shape[-3]} texels)",
                        "downsample the image before making the Environment (e.g. env[::2, ::2])")
    return gpu_alloc(f"the {env.kind} environment map {env.name!r}", int(np.prod(shape[-3:-1])) * 12
                     * (6 if env.kind == "cube" else 1), lambda: up[env.kind](ctx, env.data))


def gpu_alloc(what, nbytes, make, hint=""):
    """``make()``, turning the driver's refusal (out of memory, an incomplete framebuffer) into a
    LimitError that says what could not be allocated and how big it was."""
    import moderngl
    from .errors import LimitError
    try:
        return make()
    except moderngl.Error as e:
        size = f"{nbytes / 2**30:.3g} GiB" if nbytes >= 2**30 else f"{nbytes / 2**20:.3g} MiB"
        raise LimitError(f"{what} needs {size} of GPU memory and this driver could not allocate it "
                         f"({str(e).strip()[:120]})" + (f"; {hint}" if hint else ""),
                         limit="GPU memory", needed=nbytes) from None


def _set(prog, **values):
    from .renderer import set_uniform
    for k, v in values.items():
        if k in prog:
            set_uniform(prog, k, v)


def _fullscreen(ctx, prog, fbo, size):
    fbo.use()
    ctx.viewport = (0, 0) + tuple(size)
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
    vao = ctx.vertex_array(prog, [])
    vao.render(ctx.TRIANGLES, vertices=3)
    vao.release()


def copy_to_cube_face(ctx, src, cube, face):
    """GPU copy of the 2D RGBA32F texture ``src`` into face ``face`` (GL order) of ``cube``."""
    from . import shaderlib
    cs = shaderlib.compute(ctx, "programs/copy_to_cube.comp")
    src.bind_to_image(0, read=True, write=False)
    cube.bind_to_image(1, read=False, write=True)
    cs["u_face"].value = face
    w, h = src.size
    cs.run((w + 7) // 8, (h + 7) // 8, 1)
    ctx.memory_barrier()


def _check_size(name, size, low, high):
    if not isinstance(size, (int, np.integer)) or isinstance(size, bool) or not low <= size <= high:
        raise ValueError(f"{name} must be an integer number of texels in [{low}, {high}]; got {size!r}")
    return int(size)


def _check_view(view):
    v = np.asarray(view, np.float64)
    if v.shape != (4, 4) or not np.all(np.isfinite(v)):
        raise ValueError(f"view must be a finite 4x4 world-to-view matrix; got shape {v.shape}")
    r = v[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=1e-6):
        raise ValueError("view's 3x3 part must be a rotation (orthonormal): a sphere map is made for a "
                         "camera orientation, without scale or shear")
    return v


def bake(ctx, env, target, size, *, view=None, source_tex=None, source_view=None):
    """Resample an environment into a map of another kind on the GPU.

    Parameters
    ----------
    ctx : moderngl.Context
    env : glfx.Environment
        The source (any kind); a procedural one is evaluated exactly per texel.
    target : {"latlong", "cube", "sphere"}
    size : int
        Lat-long height (width 2 * size), cube face size, or sphere-map size, texels.
    view : (4, 4) float, optional
        World-to-view matrix a sphere map is made for (identity by default).
    source_tex : moderngl texture, optional
        The source map already on the GPU (uploaded here, and released after, when omitted).
    source_view : (4, 4) float, optional
        The view a sphere-map source was made for (identity by default).

    Returns
    -------
    moderngl.Texture or moderngl.TextureCube
        RGBA32F, trilinear and mipmapped (lat-long: REPEAT in u, CLAMP_TO_EDGE in v).
    """
    from . import context, shaderlib
    if target not in ("latlong", "cube", "sphere"):
        raise ValueError(f"unknown environment target {target!r}; known: latlong, cube, sphere")
    own = source_tex is None and env.kind != "procedural"
    with context.use(ctx):
        src = upload(ctx, env) if own else source_tex
        defines = glsl_defines(env.kind, env.name)
        prog = shaderlib.program(ctx, "programs/fullscreen.vert", f"programs/bake_{target}.frag", defines=defines)
        if src is not None:
            src.use(0)
        _set(prog, u_env=0, u_env_view=np.eye(4) if source_view is None else source_view,
             u_target_view=np.eye(4) if view is None else view)
        try:
            tex = _bake_into(ctx, prog, target, size)
        finally:
            if own:
                src.release()
        if target == "cube":
            tex.build_mipmaps()
            tex.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
            return tex
        return _finish(tex, ctx, repeat_x=target == "latlong")


def _bake_into(ctx, prog, target, size):
    from . import context
    option = "cube_size" if target == "cube" else "envmap_size"
    if target != "cube":
        wh = (2 * size, size) if target == "latlong" else (size, size)
        context.check_limit(ctx, "GL_MAX_TEXTURE_SIZE", wh[0], f"the {wh[0]}x{wh[1]} {target} map ({option}={size})",
                            f"lower {option}")
        what = f"the {wh[0]}x{wh[1]} RGBA32F {target} map ({option}={size})"
        tex, fbo = gpu_alloc(what, wh[0] * wh[1] * 16, lambda: _texture_and_fbo(ctx, wh),
                             f"lower {option} (each halving needs a quarter of the memory)")
        _set(prog, u_target_size=(float(wh[0]), float(wh[1])))
        _fullscreen(ctx, prog, fbo, wh)
        fbo.release()
        return tex
    context.check_limit(ctx, "GL_MAX_CUBE_MAP_TEXTURE_SIZE", size, f"the cube map ({option}={size})", f"lower {option}")
    what = f"the {size}x{size} RGBA32F cube map ({option}={size})"
    tex = gpu_alloc(what, size * size * 16 * 6, lambda: ctx.texture_cube((size, size), 4, dtype="f4"),
                    f"lower {option}")
    face_tex, fbo = gpu_alloc(what, size * size * 16, lambda: _texture_and_fbo(ctx, (size, size)), f"lower {option}")
    _set(prog, u_target_size=(float(size), float(size)))
    for face, (ma, s, t) in enumerate(CUBE_FACES):
        _set(prog, u_face_major=ma, u_face_s=s, u_face_t=t)
        _fullscreen(ctx, prog, fbo, (size, size))
        copy_to_cube_face(ctx, face_tex, tex, face)
    fbo.release()
    face_tex.release()
    return tex


def _texture_and_fbo(ctx, wh):
    tex = ctx.texture(wh, 4, dtype="f4")
    try:
        return tex, ctx.framebuffer([tex])
    except Exception:
        tex.release()
        raise


def read_texture(tex):
    """A float texture's level-0 texels as float32 RGB: (H, W, 3) with GL row 0 first, or
    (6, N, N, 3) for a cube map (texel row 0 of each face is t = 0)."""
    import moderngl
    from . import context
    w, h = tex.size
    with context.use(tex.ctx):
        if isinstance(tex, moderngl.TextureCube):
            return np.stack([np.frombuffer(tex.read(f), np.float32).reshape(h, w, -1)[..., :3] for f in range(6)])
        return np.frombuffer(tex.read(), np.float32).reshape(h, w, -1)[..., :3].copy()


def _bake_read(env, target, size, ctx, view=None):
    from . import context
    env = as_environment(env)
    ctx = context.get(ctx)
    with context.use(ctx):
        tex = bake(ctx, env, target, size, view=view)
        try:
            return read_texture(tex)
        finally:
            tex.release()


def make_latlong(env, height, ctx=None):
    """A lat-long map of ``env`` baked on the GPU.

    Parameters
    ----------
    env : glfx.Environment or (H, W, 3) array
        Any kind; an array is a lat-long map, a string a procedural environment's name.
    height : int
        Rows, in [2, 8192]; the map has 2 * height columns.
    ctx : moderngl.Context, optional

    Returns
    -------
    (height, 2 * height, 3) float32
        Linear radiance, row 0 straight up (CONVENTIONS.md).
    """
    return _bake_read(env, "latlong", _check_size("height", height, 2, 8192), ctx)


def make_sphere_map(env, size, view=np.eye(4), ctx=None):
    """Photograph a mirrored ball: the sphere map (GL_SPHERE_MAP) of ``env`` for a view, on the GPU.

    Parameters
    ----------
    env : glfx.Environment or (H, W, 3) array
        Any kind; an array is a lat-long map, a string a procedural environment's name.
    size : int
        Image side in texels, in [2, 8192].
    view : (4, 4) float, default identity
        World-to-view matrix (a rotation, plus any translation) of the camera the map is for.
    ctx : moderngl.Context, optional

    Returns
    -------
    (size, size, 3) float32
        Row 0 at the top of the ball; texels outside the disc hold the rim direction
        ``(0, 0, -1)`` of view space.
    """
    return _bake_read(env, "sphere", _check_size("size", size, 2, 8192), ctx, view=_check_view(view))


def latlong_to_cube(img_or_env, size, ctx=None):
    """Resample an environment into a cube map on the GPU (Greene, OpenGL face table).

    Parameters
    ----------
    img_or_env : (H, W, 3) array, glfx.Environment or str
        A lat-long map, any environment, or a procedural environment's name.
    size : int
        Face size in texels, in [1, 4096].
    ctx : moderngl.Context, optional

    Returns
    -------
    (6, size, size, 3) float32
        GL face order +X, -X, +Y, -Y, +Z, -Z; texel row 0 of each face is t = 0, column 0 is
        s = 0 (the layout :meth:`glfx.Environment.cube` takes).
    """
    return _bake_read(img_or_env, "cube", _check_size("size", size, 1, 4096), ctx)


def lookup(env, dirs, *, lod=0.0, view=None, nearest=False, ctx=None):
    """Sample an environment on the GPU along given directions, at an explicit mip level.

    Parameters
    ----------
    env : glfx.Environment, (H, W, 3) array or str
        Read as it is (a lat-long, cube or sphere texture, or the procedural function).
    dirs : (..., 3) float
        World directions, non-zero (normalised here).
    lod : float, default 0.0
        Mip level (``environment_lod``); 0 is the full-resolution map.
    view : (4, 4) float, optional
        The view a sphere map was made for (identity by default).
    nearest : bool, default False
        Sample without filtering: the texel each direction lands in (shows, for instance,
        which cube face the hardware picks on an edge).
    ctx : moderngl.Context, optional

    Returns
    -------
    (..., 3) float32
        What a shader's ``environment_lod(d, lod)`` returns.
    """
    from . import context, shaderlib
    env = as_environment(env)
    d = np.asarray(dirs, np.float64)
    if d.shape[-1:] != (3,):
        raise ValueError(f"dirs must end in an axis of 3 (x, y, z); got shape {d.shape}")
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    if not np.all(np.isfinite(d)) or np.any(norm < 1e-12):
        raise ValueError("dirs must be finite and non-zero")
    flat = (d / norm).reshape(-1, 3)
    n = len(flat)
    w = min(n, 1024)
    h = -(-n // w)
    buf = np.zeros((h * w, 3), np.float32)
    buf[:n] = flat
    ctx = context.get(ctx)
    with context.use(ctx):
        src = upload(ctx, env)
        if src is not None and nearest:
            src.filter = (ctx.NEAREST_MIPMAP_NEAREST, ctx.NEAREST)
        dtex = ctx.texture((w, h), 3, buf.tobytes(), dtype="f4")
        out = ctx.texture((w, h), 4, dtype="f4")
        fbo = ctx.framebuffer([out])
        prog = shaderlib.program(ctx, "programs/fullscreen.vert", "programs/env_lookup.frag",
                                 defines=glsl_defines(env.kind, env.name))
        if src is not None:
            src.use(0)
        dtex.use(1)
        _set(prog, u_env=0, u_dirs=1, u_lod=float(lod), u_env_view=np.eye(4) if view is None else view)
        _fullscreen(ctx, prog, fbo, (w, h))
        res = np.frombuffer(out.read(), np.float32).reshape(-1, 4)[:n, :3]
        for o in (fbo, out, dtex) + ((src,) if src is not None else ()):
            o.release()
    return res.reshape(d.shape).copy()


# ----------------------------------------------------------------------------- twin registry

def _f32(a):
    """Round to float32 first, so the GLSL and numpy twins see the same inputs."""
    return np.asarray(a, np.float32).astype(np.float64)


def _unit_dirs(rng, n):
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def _rows(rows, names):
    """(labels, hard) of a table of ``(label, value, ...)`` rows, one value per parameter."""
    labels = [r[0] for r in rows]

    def hard():
        return {p: _f32([r[1 + k] for r in rows]) for k, p in enumerate(names)}
    return labels, hard


def _nrm(*v):
    v = np.asarray(v, np.float64)
    return tuple(v / np.linalg.norm(v))


_DIR_ROWS = [
    ("north pole +Y", (0.0, 1.0, 0.0)), ("south pole -Y", (0.0, -1.0, 0.0)),
    ("-Z (centre column, sphere-map centre's opposite)", (0.0, 0.0, -1.0)),
    ("+Z (the u seam)", (0.0, 0.0, 1.0)),
    ("just left of the seam", _nrm(-1e-4, 0.0, 1.0)), ("just right of the seam", _nrm(1e-4, 0.0, 1.0)),
    ("+X (u = 0.75)", (1.0, 0.0, 0.0)), ("-X (u = 0.25)", (-1.0, 0.0, 0.0)),
    ("near the north pole", _nrm(1e-5, 1.0, 1e-5)), ("near the south pole", _nrm(-1e-5, -1.0, 2e-5)),
    ("horizon toward the sun", _nrm(SUN_DIR[0], 0.0, SUN_DIR[2])), ("the sun", tuple(SUN_DIR)),
    ("3 degrees off the sun (edge of its disc)", tuple(latlong_dir(latlong_uv(SUN_DIR) + [0.0, 3.0 / 180]))),
    ("just below the horizon", _nrm(0.3, -1e-4, -1.0)), ("ground at 45 degrees", _nrm(0.0, -1.0, -1.0)),
    ("cube edge x = y", _nrm(1.0, 1.0, 0.0)), ("cube corner x = y = z", _nrm(1.0, 1.0, 1.0)),
    ("cube edge -x = z", _nrm(-1.0, 0.0, 1.0)),
]
_DIR_LABELS, _dir_hard = _rows(_DIR_ROWS, ("d",))
_SPHERE_ROWS = [
    ("toward the viewer +Z (centre)", (0.0, 0.0, 1.0)),
    ("rim singularity r = (0, 0, -1)", (0.0, 0.0, -1.0)),
    ("just off the singularity", _nrm(1e-3, 0.0, -1.0)), ("very close to it", _nrm(0.0, 1e-6, -1.0)),
    ("+X (s = 1/2 + 1/(2 sqrt 2))", (1.0, 0.0, 0.0)), ("+Y", (0.0, 1.0, 0.0)), ("-Y", (0.0, -1.0, 0.0)),
    ("diagonal away from the viewer", _nrm(1.0, 1.0, -1.0)),
]
_SPHERE_LABELS, _sphere_hard = _rows(_SPHERE_ROWS, ("r",))
_ST_ROWS = [
    ("centre", (0.5, 0.5)), ("rim +s", (1.0, 0.5)), ("rim -t", (0.5, 0.0)), ("outside the disc", (1.0, 1.0)),
    ("corner 0, 0", (0.0, 0.0)), ("just inside the rim", (0.5 + 0.4999, 0.5)),
]
_ST_LABELS, _st_hard = _rows(_ST_ROWS, ("st",))
_UV_ROWS = [
    ("u = 0, v = 0 (pole, seam)", (0.0, 0.0)), ("u = 0.5, v = 0 (north pole)", (0.5, 0.0)),
    ("u = 1, v = 1 (south pole, seam)", (1.0, 1.0)), ("u = 0 (seam, +Z)", (0.0, 0.5)), ("u = 1 (seam, +Z)", (1.0, 0.5)),
    ("u = 0.75 (+X)", (0.75, 0.5)), ("centre -Z", (0.5, 0.5)), ("u outside [0, 1] wraps", (1.25, 0.25)),
]
_UV_LABELS, _uv_hard = _rows(_UV_ROWS, ("uv",))
_CUBE_DIR_ROWS = [(f"face {CUBE_FACE_NAMES[f]} at {st}", f, st)
                  for f in range(6) for st in ((0.5, 0.5), (0.0, 0.0), (1.0, 0.25))]
_CUBE_DIR_LABELS = [r[0] for r in _CUBE_DIR_ROWS]


def _cube_dir_hard():
    return {"face": np.array([r[1] for r in _CUBE_DIR_ROWS], np.int32), "st": _f32([r[2] for r in _CUBE_DIR_ROWS])}


_PANEL_ROWS = [
    ("centre of a panel", 0.0, 0.25, 0.0, 0.25, 0.35, 0.22), ("on its edge", 0.33, 0.25, 0.0, 0.25, 0.35, 0.22),
    ("outside", 1.0, -0.5, 0.0, 0.25, 0.35, 0.22), ("across the azimuth wrap", -3.1, 0.15, PI, 0.15, 0.45, 0.25),
]
_PANEL_LABELS, _panel_hard = _rows(_PANEL_ROWS, ("az", "el", "az0", "el0", "hw", "hh"))


def _spec(sample, hard, labels, atol, chunk, rtol=0.0):
    return {"sample": sample, "hard": hard, "hard_labels": labels, "atol": atol, "rtol": rtol, "chunk": chunk}


def _dirs_sample(rng, n):
    return {"d": _f32(_unit_dirs(rng, n))}


def _panel_sample(rng, n):
    return {"az": _f32(rng.uniform(-PI, PI, n)), "el": _f32(rng.uniform(-1.2, 1.2, n)),
            "az0": _f32(rng.uniform(-PI, PI, n)), "el0": _f32(rng.uniform(-0.5, 0.5, n)),
            "hw": _f32(rng.uniform(0.1, 0.6, n)), "hh": _f32(rng.uniform(0.1, 0.6, n))}


TWIN_SPECS = {
    # u wraps at the seam: a direction a float32 rounding away from +Z can land on u = 0 or 1,
    # so the random samples are the same unit vectors in both languages (rounded to float32).
    "latlong_uv": _spec(_dirs_sample, _dir_hard, _DIR_LABELS, 2e-6, "envmap/latlong.glsl"),
    "latlong_dir": _spec(lambda rng, n: {"uv": _f32(rng.uniform(0, 1, (n, 2)))}, _uv_hard, _UV_LABELS, 2e-6,
                         "envmap/latlong.glsl"),
    "sphere_uv": _spec(lambda rng, n: {"r": _f32(_unit_dirs(rng, n))}, _sphere_hard, _SPHERE_LABELS, 2e-5,
                       "envmap/sphere.glsl"),
    "sphere_dir": _spec(lambda rng, n: {"st": _f32(rng.uniform(-0.1, 1.1, (n, 2)))}, _st_hard, _ST_LABELS, 2e-5,
                        "envmap/sphere.glsl"),
    "cube_face_uv": _spec(_dirs_sample, _dir_hard, _DIR_LABELS, 2e-6, "envmap/cube.glsl"),
    "cube_dir": _spec(lambda rng, n: {"face": rng.integers(0, 6, n).astype(np.int32),
                                      "st": _f32(rng.uniform(0, 1, (n, 2)))}, _cube_dir_hard, _CUBE_DIR_LABELS,
                      2e-6, "envmap/cube.glsl"),
    "env_white": _spec(_dirs_sample, _dir_hard, _DIR_LABELS, 0.0, "envmap/procedural.glsl"),
    # relative 1e-3: Mesa's float32 pow() in the sun's glow, and the sun disc's 1-degree edge
    "env_sky": _spec(_dirs_sample, _dir_hard, _DIR_LABELS, 5e-4, "envmap/procedural.glsl", rtol=1e-3),
    "env_panel": _spec(_panel_sample, _panel_hard, _PANEL_LABELS, 1e-4, "envmap/procedural.glsl"),
    "env_studio": _spec(_dirs_sample, _dir_hard, _DIR_LABELS, 5e-4, "envmap/procedural.glsl", rtol=1e-3),
}
"""Cross-language test registry (walked by tests/test_twins.py): GLSL function name -> sample
and hard inputs, and the tolerance between the float32 GLSL and the float64 twin."""
