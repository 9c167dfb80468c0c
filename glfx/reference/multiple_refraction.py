"""General float64 ray tracer for nested dielectric glass meshes: ground truth beyond spheres.

Rays are processed as wavefronts, one batch per bounce level. At each hit:

* the geometric normal says whether the ray enters (``dot(dir, Ng) < 0``) or leaves the
  object hit; the ray's set of media (nested dielectrics by priority, Schmidt & Budge 2002,
  see :func:`trace_media`) then gives the index on each side, and every segment is absorbed
  by ``exp(-sigma * length)`` with the sigma of the medium it crossed;
* a surface that does not change the index (a lower-priority object's, or eta = 1) is passed
  straight through, without counting as an interface;
* the exact unpolarised Fresnel reflectance (cosine form, PHYSICS.md section 3)
  splits the weight into a reflected and a refracted child; under total internal
  reflection the whole weight reflects;
* a ray that reaches ``max_depth`` or whose weight drops below ``min_weight``
  carries its remaining weight straight on to the environment.

Every split conserves weight, so a white environment with ``sigma = 0`` gives
exactly 1 (the white furnace).
"""

import numpy as np
import trimesh

from .rays import fresnel_exact, normalize, reflect, refract
from .thickness import as_rays, mesh_scale, candidate_hits

__all__ = ["first_hits", "trace_glass", "trace_media", "trace_scene"]


def first_hits(mesh, origins, dirs):
    """Nearest forward hit of every ray.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Triangle mesh.
    origins, dirs : ndarray, shape (N, 3), float64
        Ray origins and unit directions.

    Returns
    -------
    hit : ndarray, (N,) bool
        Rays that hit the mesh.
    tri : ndarray, (N,) int
        Index of the triangle hit (-1 where missed).
    t : ndarray, (N,) float64
        Hit distance, world units (inf where missed).
    """
    tri_all, ray_all, t_all, _ = candidate_hits(mesh, origins, dirs)
    order = np.lexsort((t_all, ray_all))
    ray_sorted = ray_all[order]
    first = order[np.flatnonzero(np.r_[True, ray_sorted[1:] != ray_sorted[:-1]])] if len(order) else order
    hit = np.zeros(len(origins), dtype=bool)
    tri = np.full(len(origins), -1, dtype=np.int64)
    t = np.full(len(origins), np.inf)
    hit[ray_all[first]] = True
    tri[ray_all[first]] = tri_all[first]
    t[ray_all[first]] = t_all[first]
    return hit, tri, t


def _shading_normals(mesh, tri, points, normals, crease_cos):
    """Unit shading normals at ``points`` on triangles ``tri`` ('smooth', 'flat' or 'auto')."""
    flat = mesh.face_normals[tri]
    if normals == "flat":
        return flat
    vn = normalize(mesh.vertex_normals[mesh.faces[tri]])
    bary = trimesh.triangles.points_to_barycentric(mesh.triangles[tri], points)
    smooth = normalize(np.einsum("ij,ijk->ik", bary, vn))
    if normals == "smooth":
        return smooth
    creased = (np.einsum("ijk,ik->ij", vn, flat) < crease_cos).any(axis=1)
    return np.where(creased[:, None], flat, smooth)


def _scatter(d, N, n1, n2):
    """Fresnel reflectance and reflected/refracted directions about incident-side normal N."""
    cos_i = np.clip(-np.einsum("ij,ij->i", d, N), 0.0, 1.0)
    R = fresnel_exact(cos_i, n1, n2)
    t, total_internal_reflection = refract(d, N, n1 / n2)
    R = np.where(total_internal_reflection, 1.0, R)
    return R, reflect(d, N), normalize(t)


def _interact(d, Ng, Ns, n1, n2):
    """Split every hit: incident-side geometric normal, reflectance, reflected and refracted directions.

    ``n1`` is the index on the incident side, ``n2`` on the far side (per ray). The shading normal
    is used where it gives directions on the correct sides of the geometric surface; elsewhere the
    geometric normal is used instead.
    """
    entering = np.einsum("ij,ij->i", d, Ng) < 0.0
    Ng_inc = np.where(entering[:, None], Ng, -Ng)
    Ns_inc = Ns * np.sign(np.einsum("ij,ij->i", Ns, Ng_inc) + 1e-300)[:, None]
    R, r, t = _scatter(d, Ns_inc, n1, n2)
    wrong = (np.einsum("ij,ij->i", r, Ng_inc) <= 0.0) | ((R < 1.0) & (np.einsum("ij,ij->i", t, Ng_inc) >= 0.0))
    if wrong.any():
        R[wrong], r[wrong], t[wrong] = _scatter(d[wrong], Ng_inc[wrong], n1[wrong], n2[wrong])
    return Ng_inc, R, r, t


def _accumulate(out, pix, weight, radiance):
    """``out[pix] += weight * radiance``, with repeated pixel indices summed."""
    np.add.at(out, pix, weight * radiance)


class _Wavefront:
    """One bounce level of rays: spawn origin, surface point, direction, weight, pixel and the
    media the ray is in (a bit mask over :class:`_Media` ranks)."""

    def __init__(self, origin, surface, direction, weight, pixel, media):
        self.origin, self.surface, self.direction = origin, surface, direction
        self.weight, self.pixel, self.media = weight, pixel, media

    def take(self, mask):
        """The rays selected by ``mask``."""
        return _Wavefront(self.origin[mask], self.surface[mask], self.direction[mask],
                          self.weight[mask], self.pixel[mask], self.media[mask])

    def finish(self, out, env):
        """Send every ray's weight straight on to the environment."""
        if len(self.pixel):
            _accumulate(out, self.pixel, self.weight, env(self.direction))


class _Media:
    """Nested dielectrics by priority (Schmidt & Budge 2002, "Simple nested dielectrics in ray
    traced images", JGT 7(2)): a ray carries the set of objects it is inside; the medium it
    travels in is the one of highest priority, and a surface is an interface only where crossing
    it changes that medium (n1 = index of the medium before, n2 = after). Priority is nesting
    depth (an object inside another wins), then the object's index. Rank r is bit r of a mask.
    """

    def __init__(self, iors, sigmas, inside):
        k = len(iors)
        if k > 62:
            raise ValueError(f"the float64 tracer nests at most 62 media; got {k} objects")
        depth = []
        for i in range(k):
            n, c = 0, inside[i]
            while c is not None:
                n, c = n + 1, inside[c]
            depth.append(n)
        order = sorted(range(k), key=lambda i: (depth[i], i))
        self.rank = np.empty(k, np.int64)
        self.rank[order] = np.arange(k)
        self.row = np.asarray(order, np.int64)           # rank -> object
        self.ior = np.concatenate([[1.0], np.asarray(iors, np.float64)[self.row]])   # by rank + 1
        self.sigma = np.vstack([np.zeros((1, 3)), np.asarray(sigmas, np.float64).reshape(k, 3)[self.row]])
        self.k = k

    def top(self, mask):
        """Rank + 1 of each mask's medium (0: the scene's air)."""
        top = np.zeros(len(mask), np.int64)
        for r in range(self.k - 1, -1, -1):
            top = np.where((top == 0) & ((mask >> r) & 1 == 1), r + 1, top)
        return top

    def bit(self, obj):
        return np.left_shift(np.int64(1), self.rank[obj])


def _start_media(meshes, media, origins, dirs):
    """Mask of the objects containing each origin: the first hit on that object alone leaves it."""
    mask = np.zeros(len(origins), np.int64)
    for k, m in enumerate(meshes):
        hit, tri, _ = first_hits(m, origins, dirs)
        inside = hit & (np.einsum("ij,ij->i", dirs, m.face_normals[np.maximum(tri, 0)]) > 0.0)
        mask |= np.where(inside, media.bit(np.array([k]))[0], 0)
    return mask


class _SceneMesh:
    """All objects' triangles in one mesh, with each face's object."""

    def __init__(self, meshes):
        self.mesh = meshes[0] if len(meshes) == 1 else trimesh.util.concatenate(meshes)
        self.obj = np.concatenate([np.full(len(m.faces), k, np.int64) for k, m in enumerate(meshes)])
        self.eps = 1e-7 * mesh_scale(self.mesh)


def _children(rays, P, Ng_inc, eps, R, r, tdir, media_after):
    """Reflected and refracted child rays with non-zero weight, spawned just off the surface."""
    refr = R < 1.0
    origin = np.concatenate([P + eps * Ng_inc, P[refr] - eps * Ng_inc[refr]])
    weight = np.concatenate([rays.weight * R[:, None], rays.weight[refr] * (1.0 - R[refr])[:, None]])
    children = _Wavefront(origin, np.concatenate([P, P[refr]]), np.concatenate([r, tdir[refr]]),
                          weight, np.concatenate([rays.pixel, rays.pixel[refr]]),
                          np.concatenate([rays.media, media_after[refr]]))
    return children.take(weight.max(axis=1) > 0.0)


def _next_interface(scene, media, rays, out, env):
    """Advance every ray to its next true interface, absorbing along every segment (the sigma of
    the medium it travels in) and passing straight through surfaces that do not change the index
    (a lower-priority object's surface, or eta = 1). Misses go to the environment.

    Returns the rays at their interfaces and, per ray: hit point, triangle, rank + 1 of the
    medium before and after, and the mask after."""
    done = []
    for _ in range(256):
        hit, tri, t = first_hits(scene.mesh, rays.origin, rays.direction)
        rays.take(~hit).finish(out, env)
        rays, tri = rays.take(hit), tri[hit]
        P = rays.origin + t[hit][:, None] * rays.direction
        length = np.einsum("ij,ij->i", P - rays.surface, rays.direction)  # from the true surface point
        before = media.top(rays.media)
        rays.weight = rays.weight * np.exp(-length[:, None] * media.sigma[before])
        Ng = scene.mesh.face_normals[tri]
        leaving = np.einsum("ij,ij->i", rays.direction, Ng) > 0.0
        bit = media.bit(scene.obj[tri])
        after_mask = np.where(leaving, rays.media & ~bit, rays.media | bit)
        after = media.top(after_mask)
        through = media.ior[before] == media.ior[after]
        done.append((rays.take(~through), P[~through], tri[~through], before[~through], after[~through],
                     after_mask[~through]))
        if not through.any():
            break
        rays = rays.take(through)
        cos = np.abs(np.einsum("ij,ij->i", rays.direction, Ng[through]))
        rays.origin = P[through] + (scene.eps / np.maximum(cos, 0.1))[:, None] * rays.direction
        rays.surface, rays.media = P[through], after_mask[through]
    else:
        raise RuntimeError("the float64 tracer passed through 256 surfaces in one segment")
    cat = [np.concatenate(x) for x in zip(*[(d[0].origin, d[0].surface, d[0].direction, d[0].weight,
                                              d[0].pixel, d[0].media) + d[1:] for d in done])]
    return _Wavefront(*cat[:6]), cat[6], cat[7], cat[8], cat[9], cat[10]


def _bounce(scene, media, rays, out, env, normals, crease_cos, last):
    """Advance one wavefront to its next interfaces; return the child wavefront (None when done)."""
    rays, P, tri, before, after, after_mask = _next_interface(scene, media, rays, out, env)
    if last:
        rays.finish(out, env)
        return None
    Ns = _shading_normals(scene.mesh, tri, P, normals, crease_cos)
    Ng = scene.mesh.face_normals[tri]
    Ng_inc, R, r, tdir = _interact(rays.direction, Ng, Ns, media.ior[before], media.ior[after])
    return _children(rays, P, Ng_inc, scene.eps, R, r, tdir, after_mask)


def _trace_one_ior(scene, media, start, origins, dirs, env, max_depth, normals, min_weight, crease_cos):
    """Radiance (N, 3) along every ray for one scalar index per object."""
    out = np.zeros((len(dirs), 3))
    rays = _Wavefront(origins, origins, dirs, np.ones((len(dirs), 3)), np.arange(len(dirs)), start)
    for depth in range(max_depth + 1):
        rays = _bounce(scene, media, rays, out, env, normals, crease_cos, depth == max_depth)
        if rays is None:
            break
        small = rays.weight.max(axis=1) < min_weight
        rays.take(small).finish(out, env)
        rays = rays.take(~small)
        if len(rays.pixel) == 0:
            break
    return out


def trace_media(meshes, iors, origins, dirs, env, sigmas=None, inside=None, max_depth=8,
                normals="auto", min_weight=1e-6, crease_angle=30.0):
    """Ground-truth radiance along rays through nested and touching dielectric meshes.

    Each object is a closed mesh of one medium; ``inside[k]`` names the object around object k
    (None: the scene's air, n = 1). A ray carries the set of objects it is in and travels in the
    one of highest priority (nesting depth, then index; Schmidt & Budge 2002): a surface whose
    crossing does not change that medium is passed straight through, every other one splits the
    ray by exact Fresnel with n1 / n2 of the media on its two sides, and every segment absorbs
    with its own medium's sigma. Touching media (a liquid against its glass) are modelled by
    letting the inner object overlap slightly into the outer one: its priority decides the
    overlap, so the interface is the inner object's surface and there is no crack of air.

    Parameters
    ----------
    meshes : sequence of trimesh.Trimesh
        World-space watertight meshes with outward normals, one per object.
    iors : sequence of float or of (r, g, b)
        Each object's absolute index, > 0 (air = 1); triples trace each channel separately.
    origins, dirs : array_like, shape (..., 3)
        Ray origins (anywhere: the media around each are found by ray casting) and directions.
    env : callable
        ``env(d)`` maps unit directions (m, 3) to linear RGB radiance (m, 3), at infinity.
    sigmas : sequence of (r, g, b), optional
        Absorption coefficient of each object's medium, 1 / world units, >= 0 (default 0).
    inside : sequence of int or None, optional
        Container index of each object (default: all in air). Must not form a cycle.
    max_depth : int, default 8
        Interfaces (index changes) a path may meet before its weight goes straight to the
        environment, >= 0; surfaces passed straight through do not count.
    normals, min_weight, crease_angle
        As :func:`trace_glass`.

    Returns
    -------
    ndarray, shape (..., 3), float64
        Linear RGB radiance.
    """
    if normals not in ("auto", "smooth", "flat"):
        raise ValueError(f"normals must be 'auto', 'smooth' or 'flat', got {normals!r}")
    k = len(meshes)
    if k == 0:
        raise ValueError("trace_media needs at least one mesh")
    ior = np.stack([np.broadcast_to(np.asarray(n, dtype=np.float64), (3,)) for n in iors])
    sigma = np.zeros((k, 3)) if sigmas is None else np.stack(
        [np.broadcast_to(np.asarray(s, dtype=np.float64), (3,)) for s in sigmas])
    inside = [None] * k if inside is None else list(inside)
    if ior.shape[0] != k or sigma.shape[0] != k or len(inside) != k:
        raise ValueError(f"need one ior, sigma and container per mesh ({k}); got {len(ior)}, {len(sigma)}, "
                         f"{len(inside)}")
    if not np.all(ior > 0) or np.any(sigma < 0) or not np.all(np.isfinite(sigma)):
        raise ValueError(f"need ior > 0 and finite sigma >= 0, got ior={ior.tolist()}, sigma={sigma.tolist()}")
    for i, c in enumerate(inside):
        seen = {i}
        while c is not None:
            if not 0 <= c < k or c in seen:
                raise ValueError(f"inside[{i}] must name another mesh without a cycle; got {inside}")
            seen.add(c)
            c = inside[c]
    if int(max_depth) < 0:
        raise ValueError(f"max_depth must be >= 0, got {max_depth}")
    origins, dirs, shape = as_rays(origins, dirs)
    crease_cos = np.cos(np.radians(float(crease_angle)))
    scene = _SceneMesh(list(meshes))
    media = [_Media(ior[:, c], sigma, inside) for c in range(3)]
    start = _start_media(meshes, media[0], origins, dirs)
    args = (origins, dirs, env, int(max_depth), normals, float(min_weight), crease_cos)
    if np.all(ior == ior[:, :1]):
        out = _trace_one_ior(scene, media[0], start, *args)
    else:
        out = np.stack([_trace_one_ior(scene, media[c], start, *args)[:, c] for c in range(3)], axis=-1)
    return out.reshape(shape + (3,))


def trace_scene(scene, origins, dirs, env, **kwargs):
    """:func:`trace_media` of a :class:`glfx.Scene` of Glass objects (world-space meshes, each
    object's index, or per-channel index, its ``sigma()`` and ``inside``).

    Parameters
    ----------
    scene : glfx.Scene
        Glass objects only.
    origins, dirs, env
        As :func:`trace_media`.
    **kwargs
        ``max_depth``, ``normals``, ``min_weight``, ``crease_angle`` of :func:`trace_media`.

    Returns
    -------
    ndarray, shape (..., 3), float64
    """
    meshes, iors, sigmas = [], [], []
    for k, o in enumerate(scene.objects):
        m = o.material
        if not hasattr(m, "sigma") or not hasattr(m, "ior_d"):
            raise ValueError(f"trace_scene traces Glass objects only; object {k} is {type(m).__name__}")
        meshes.append(o.mesh.copy().apply_transform(o.transform))
        rgb = getattr(m, "ior_rgb", None)
        iors.append(rgb if rgb is not None else m.ior_d)
        sigmas.append(m.sigma())
    inside = [scene.container(k) for k in range(len(scene.objects))]
    return trace_media(meshes, iors, origins, dirs, env, sigmas=sigmas, inside=inside, **kwargs)


def trace_glass(mesh, ior, origins, dirs, env, sigma=(0.0, 0.0, 0.0), max_depth=8,
                normals="auto", min_weight=1e-6, crease_angle=30.0):
    """Ground-truth radiance along rays through a closed dielectric mesh in air
    (:func:`trace_media` of one object).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight mesh with outward normals (see ``glfx.meshes.validate_mesh``).
    ior : float or sequence of 3 floats
        Absolute index of the glass (air = 1), > 0; an (r, g, b) triple traces each channel separately.
    origins : array_like, shape (..., 3)
        Ray origins, world units (broadcast against ``dirs``), outside or inside the mesh.
    dirs : array_like, shape (..., 3)
        Ray directions (normalised here).
    env : callable
        ``env(d)`` maps unit directions (m, 3) to linear RGB radiance (m, 3), at infinity.
    sigma : float or sequence of 3 floats, default (0, 0, 0)
        Absorption coefficient per channel, 1 / world units, >= 0.
    max_depth : int, default 8
        Interfaces a path may meet before its weight goes straight to the environment, >= 0.
    normals : {"auto", "smooth", "flat"}, default "auto"
        Normals for Fresnel and refraction: barycentric interpolation of
        ``mesh.vertex_normals`` ("smooth"), face normals ("flat"), or "auto":
        smooth except on faces with a vertex normal more than ``crease_angle``
        from the face normal (the sharp edges of a box or prism).
        The geometric normal always decides inside from outside.
    min_weight : float, default 1e-6
        Paths whose largest channel weight falls below this stop and go straight
        to the environment, >= 0.
    crease_angle : float, default 30.0
        Crease threshold of ``normals="auto"``, degrees, in [0, 180].

    Returns
    -------
    ndarray, shape (..., 3), float64
        Linear RGB radiance; rays that miss return ``env(dir)``.
    """
    return trace_media([mesh], [ior], origins, dirs, env, sigmas=[sigma], max_depth=max_depth,
                       normals=normals, min_weight=min_weight, crease_angle=crease_angle)
