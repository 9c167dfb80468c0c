"""General float64 ray tracer for dielectric glass meshes in air: ground truth beyond spheres.

Rays are processed as wavefronts, one batch per bounce level. At each hit:

* the medium is decided from the geometric normal: ``dot(dir, Ng) < 0`` enters
  the glass, ``> 0`` leaves it (so the segment just travelled was inside and is
  absorbed by ``exp(-sigma * length)``);
* the exact unpolarised Fresnel reflectance (cosine form, PHYSICS.md section 3)
  splits the weight into a reflected and a refracted child; under total internal
  reflection the whole weight reflects;
* a ray that reaches ``max_depth`` or whose weight drops below ``min_weight``
  carries its remaining weight straight on to the environment.

Every split conserves weight, so a white environment with ``sigma = 0`` gives
exactly 1 (the white furnace). Nested or overlapping solids are not supported.
"""

import numpy as np
import trimesh

from .rays import fresnel_exact, normalize, reflect, refract
from .thickness import as_rays, mesh_scale, candidate_hits

__all__ = ["first_hits", "trace_glass"]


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


def _interact(d, Ng, Ns, ior):
    """Split every hit: incident-side geometric normal, reflectance, reflected and refracted directions.

    The shading normal is used where it gives directions on the correct sides
    of the geometric surface; elsewhere the geometric normal is used instead.
    """
    entering = np.einsum("ij,ij->i", d, Ng) < 0.0
    Ng_inc = np.where(entering[:, None], Ng, -Ng)
    Ns_inc = Ns * np.sign(np.einsum("ij,ij->i", Ns, Ng_inc) + 1e-300)[:, None]
    n1 = np.where(entering, 1.0, ior)
    n2 = np.where(entering, ior, 1.0)
    R, r, t = _scatter(d, Ns_inc, n1, n2)
    wrong = (np.einsum("ij,ij->i", r, Ng_inc) <= 0.0) | ((R < 1.0) & (np.einsum("ij,ij->i", t, Ng_inc) >= 0.0))
    if wrong.any():
        R[wrong], r[wrong], t[wrong] = _scatter(d[wrong], Ng_inc[wrong], n1[wrong], n2[wrong])
    return Ng_inc, R, r, t


def _accumulate(out, pix, weight, radiance):
    """``out[pix] += weight * radiance``, with repeated pixel indices summed."""
    np.add.at(out, pix, weight * radiance)


class _Wavefront:
    """One bounce level of rays: spawn origin, surface point, direction, weight, pixel."""

    def __init__(self, origin, surface, direction, weight, pixel):
        self.origin, self.surface, self.direction = origin, surface, direction
        self.weight, self.pixel = weight, pixel

    def take(self, mask):
        """The rays selected by ``mask``."""
        return _Wavefront(self.origin[mask], self.surface[mask], self.direction[mask],
                          self.weight[mask], self.pixel[mask])

    def finish(self, out, env):
        """Send every ray's weight straight on to the environment."""
        if len(self.pixel):
            _accumulate(out, self.pixel, self.weight, env(self.direction))


def _children(rays, P, Ng_inc, eps, R, r, tdir):
    """Reflected and refracted child rays with non-zero weight, spawned just off the surface."""
    refr = R < 1.0
    origin = np.concatenate([P + eps * Ng_inc, P[refr] - eps * Ng_inc[refr]])
    weight = np.concatenate([rays.weight * R[:, None], rays.weight[refr] * (1.0 - R[refr])[:, None]])
    children = _Wavefront(origin, np.concatenate([P, P[refr]]), np.concatenate([r, tdir[refr]]),
                          weight, np.concatenate([rays.pixel, rays.pixel[refr]]))
    return children.take(weight.max(axis=1) > 0.0)


def _bounce(mesh, rays, out, env, ior, sigma, normals, crease_cos, last):
    """Advance one wavefront to its next hits; return the child wavefront (None when done)."""
    hit, tri, t = first_hits(mesh, rays.origin, rays.direction)
    rays.take(~hit).finish(out, env)
    rays, tri, t = rays.take(hit), tri[hit], t[hit]
    P = rays.origin + t[:, None] * rays.direction
    Ng = mesh.face_normals[tri]
    leaving = np.einsum("ij,ij->i", rays.direction, Ng) > 0.0
    length = np.einsum("ij,ij->i", P - rays.surface, rays.direction)  # from the true surface point
    rays.weight = rays.weight * np.where(leaving[:, None], np.exp(-np.outer(length, sigma)), 1.0)
    if last:
        rays.finish(out, env)
        return None
    Ns = _shading_normals(mesh, tri, P, normals, crease_cos)
    Ng_inc, R, r, tdir = _interact(rays.direction, Ng, Ns, ior)
    return _children(rays, P, Ng_inc, 1e-7 * mesh_scale(mesh), R, r, tdir)


def _trace_one_ior(mesh, ior, origins, dirs, env, sigma, max_depth, normals, min_weight, crease_cos):
    """Radiance (N, 3) along every ray for one scalar index ``ior``."""
    out = np.zeros((len(dirs), 3))
    rays = _Wavefront(origins, origins, dirs, np.ones((len(dirs), 3)), np.arange(len(dirs)))
    for depth in range(max_depth + 1):
        rays = _bounce(mesh, rays, out, env, ior, sigma, normals, crease_cos, depth == max_depth)
        if rays is None:
            break
        small = rays.weight.max(axis=1) < min_weight
        rays.take(small).finish(out, env)
        rays = rays.take(~small)
        if len(rays.pixel) == 0:
            break
    return out


def trace_glass(mesh, ior, origins, dirs, env, sigma=(0.0, 0.0, 0.0), max_depth=8,
                normals="auto", min_weight=1e-6, crease_angle=30.0):
    """Ground-truth radiance along rays through a closed dielectric mesh in air.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight mesh with outward normals (see ``glfx.meshes.validate_mesh``).
    ior : float or sequence of 3 floats
        Absolute index of the glass (air = 1), > 0; an (r, g, b) triple traces each channel separately.
    origins : array_like, shape (..., 3)
        Ray origins outside the mesh, world units (broadcast against ``dirs``).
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
    if normals not in ("auto", "smooth", "flat"):
        raise ValueError(f"normals must be 'auto', 'smooth' or 'flat', got {normals!r}")
    ior = np.broadcast_to(np.asarray(ior, dtype=np.float64), (3,))
    sigma = np.broadcast_to(np.asarray(sigma, dtype=np.float64), (3,))
    if not np.all(ior > 0) or np.any(sigma < 0) or not np.all(np.isfinite(sigma)):
        raise ValueError(f"need ior > 0 and finite sigma >= 0, got ior={ior.tolist()}, sigma={sigma.tolist()}")
    if int(max_depth) < 0:
        raise ValueError(f"max_depth must be >= 0, got {max_depth}")
    origins, dirs, shape = as_rays(origins, dirs)
    crease_cos = np.cos(np.radians(float(crease_angle)))
    args = (origins, dirs, env, sigma, int(max_depth), normals, float(min_weight), crease_cos)
    if np.all(ior == ior[0]):
        out = _trace_one_ior(mesh, ior[0], *args)
    else:
        out = np.stack([_trace_one_ior(mesh, ior[c], *args)[:, c] for c in range(3)], axis=-1)
    return out.reshape(shape + (3,))
