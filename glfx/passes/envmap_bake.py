"""Environment maps on the GPU (slide "Environment Mapping"): upload, conversion between lat-long,
cube and sphere maps (Blinn & Newell, Miller & Hoffman, Greene), read-back, and lookups at given
directions.

The ``envmap`` pass bakes with :func:`bake` (glfx/passes/envmap.py); lessons and tests use
:func:`make_latlong`, :func:`make_sphere_map`, :func:`latlong_to_cube` and :func:`lookup`. The
float64 twins of the lookups are in :mod:`glfx.envmap`.
"""
from __future__ import annotations

import numpy as np

from .. import context, shaderlib
from ..context import gpu_alloc
from ..envmap import CUBE_FACES
from ..renderer import set_uniform
from ..scene import Environment


def as_environment(env):
    """An ``Environment`` from an ``Environment``, a procedural name (``"studio"``) or an
    (H, W, 3) lat-long array."""
    if isinstance(env, Environment):
        return env
    if isinstance(env, str):
        return Environment.procedural(env)
    return Environment.latlong(env)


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


def _set(prog, **values):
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
    w, h = tex.size
    with context.use(tex.ctx):
        if isinstance(tex, moderngl.TextureCube):
            return np.stack([np.frombuffer(tex.read(f), np.float32).reshape(h, w, -1)[..., :3] for f in range(6)])
        return np.frombuffer(tex.read(), np.float32).reshape(h, w, -1)[..., :3].copy()


def _bake_read(env, target, size, ctx, view=None):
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
