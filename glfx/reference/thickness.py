"""Exact (float64) thickness along rays: the oracle for every thickness pass (PHYSICS.md section 5).

Each ray is cast against every triangle it crosses (trimesh's float64,
rtree-backed ``RayMeshIntersector``, all hits). Hits are sorted by distance; a hit enters the solid
where ``dot(dir, face_normal) < 0`` and leaves where it is > 0. Duplicate hits
where a ray crosses a shared edge or vertex are merged, and a tangent graze
(an entering and a leaving hit at the same point) is dropped, so the result
does not depend on how the mesh happens to be triangulated.
"""

import numpy as np
import trimesh
import trimesh.ray.ray_triangle

from .rays import camera_rays

__all__ = ["ray_hits", "raycast_thickness", "raycast_layers", "thickness_image", "sphere_chord"]


def as_rays(origins, dirs):
    """Broadcast origins and unit-normalised directions to flat (N, 3) float64 arrays."""
    origins, dirs = np.broadcast_arrays(np.asarray(origins, dtype=np.float64),
                                        np.asarray(dirs, dtype=np.float64))
    if dirs.shape[-1] != 3:
        raise ValueError(f"ray origins and directions must have shape (..., 3), got {dirs.shape}")
    flat_d = dirs.reshape(-1, 3)
    length = np.linalg.norm(flat_d, axis=1, keepdims=True)
    if np.any(length == 0) or not np.all(np.isfinite(flat_d)) or not np.all(np.isfinite(origins)):
        raise ValueError("ray origins and directions must be finite and directions non-zero")
    return np.ascontiguousarray(origins.reshape(-1, 3)), flat_d / length, dirs.shape[:-1]


def mesh_scale(mesh):
    """Largest bounding-box extent of ``mesh`` (1.0 for a degenerate box)."""
    return float(np.ptp(mesh.vertices, axis=0).max()) or 1.0


def _box_hit(origins, dirs, bounds):
    """Mask of rays that meet the (slightly padded) axis-aligned box ``bounds`` at t >= 0."""
    pad = 1e-6 * (float(np.ptp(bounds, axis=0).max()) or 1.0)
    lo, hi = bounds[0] - pad, bounds[1] + pad
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / dirs
        t0, t1 = (lo - origins) * inv, (hi - origins) * inv
    t0 = np.where(np.isnan(t0), -np.inf, t0)
    t1 = np.where(np.isnan(t1), np.inf, t1)
    t_near = np.minimum(t0, t1).max(axis=1)
    t_far = np.maximum(t0, t1).min(axis=1)
    return (t_far >= np.maximum(t_near, 0.0))


RAY_CHUNK = 1024
"""Rays handed to trimesh's intersector at a time (its candidate lists grow with all of them)."""


def candidate_hits(mesh, origins, dirs):
    """Every forward ray-triangle hit, with its distance.

    Uses trimesh's float64 rtree-backed ``RayMeshIntersector`` (chosen explicitly,
    so an installed float32 Embree backend never replaces it), all hits per ray,
    after a cheap bounding-box test that skips rays missing the mesh.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Any triangle mesh.
    origins, dirs : ndarray, shape (N, 3), float64
        Ray origins and unit directions.

    Returns
    -------
    tri, ray : ndarray, (h,) int
        Triangle and ray index of each hit, unsorted.
    t : ndarray, (h,) float64
        Distance along the ray to the triangle's plane, > 0.
    cos : ndarray, (h,) float64
        ``dot(dir, face_normal)``: < 0 where the ray enters through the face.
    """
    empty = (np.zeros(0, dtype=np.int64),) * 2 + (np.zeros(0),) * 2
    candidates = np.flatnonzero(_box_hit(origins, dirs, mesh.bounds))
    if len(candidates) == 0:
        return empty
    intersector = trimesh.ray.ray_triangle.RayMeshIntersector(mesh)
    tris, rays = [], []
    for c in range(0, len(candidates), RAY_CHUNK):   # trimesh holds every ray's candidate triangles at once:
        part = candidates[c:c + RAY_CHUNK]           # in chunks the memory stays bounded (128^2 rays on
        tri, ray = intersector.intersects_id(origins[part], dirs[part],        # the wine glass: 1.9 GB at once)
                                             multiple_hits=True, return_locations=False)
        tris.append(np.asarray(tri, dtype=np.int64))
        rays.append(part[np.asarray(ray, dtype=np.int64)])
    tri, ray = np.concatenate(tris), np.concatenate(rays)
    normals = mesh.face_normals[tri]
    cos = np.einsum("ij,ij->i", dirs[ray], normals)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.einsum("ij,ij->i", mesh.triangles[tri, 0] - origins[ray], normals) / cos
    keep = (cos != 0.0) & (t > 0.0)
    return tri[keep], ray[keep], t[keep], cos[keep]


def _all_hits(mesh, origins, dirs):
    """Every forward (ray, distance, sign) hit; sign -1 enters, +1 leaves."""
    _, ray, t, cos = candidate_hits(mesh, origins, dirs)
    return ray, t, np.sign(cos).astype(np.int64)


def _merge_duplicates(ray, t, sign, tol):
    """Merge hits on one ray closer than ``tol``: one hit per crossing, none for a tangent graze."""
    order = np.lexsort((t, ray))
    ray, t, sign = ray[order], t[order], sign[order]
    if len(ray) == 0:
        return ray, t, sign
    new_cluster = np.ones(len(ray), dtype=bool)
    new_cluster[1:] = (ray[1:] != ray[:-1]) | (np.diff(t) > tol)
    cluster = np.cumsum(new_cluster) - 1
    starts = np.flatnonzero(new_cluster)
    enters = np.bincount(cluster, weights=sign < 0) > 0
    leaves = np.bincount(cluster, weights=sign > 0) > 0
    crossing = enters ^ leaves
    first = starts[crossing]
    return ray[first], t[first], np.where(enters[crossing], -1, 1)


def ray_hits(mesh, origins, dirs, tol=1e-9):
    """Cleaned, sorted surface crossings of every ray.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight mesh with outward normals.
    origins : array_like, shape (..., 3)
        Ray origins, world units (broadcast against ``dirs``).
    dirs : array_like, shape (..., 3)
        Ray directions (normalised here).
    tol : float, default 1e-9
        Hits on one ray closer than ``tol * mesh scale`` are one crossing.

    Returns
    -------
    ray : ndarray, (h,) int
        Flat ray index of each crossing, sorted by ray then distance.
    t : ndarray, (h,) float64
        Distance from the origin along the unit direction, >= 0.
    sign : ndarray, (h,) int
        -1 where the ray enters the solid, +1 where it leaves.
    """
    origins, dirs, _ = as_rays(origins, dirs)
    ray, t, sign = _all_hits(mesh, origins, dirs)
    return _merge_duplicates(ray, t, sign, tol * mesh_scale(mesh))


def raycast_thickness(mesh, origins, dirs, tol=1e-9):
    """Total length of each ray inside the mesh (Beer-Lambert's ``d``, PHYSICS.md section 5).

    A ray that starts inside the solid (net crossing count -1) counts its first
    segment from the origin too; only crossings at distance >= 0 count.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight mesh with outward normals.
    origins : array_like, shape (..., 3)
        Ray origins, world units (broadcast against ``dirs``).
    dirs : array_like, shape (..., 3)
        Ray directions; normalised here, so the result is a length in world units.
    tol : float, default 1e-9
        Duplicate-hit tolerance relative to the mesh's scale.

    Returns
    -------
    ndarray, shape (...), float64
        Inside length, world units, >= 0; 0 for rays that miss.
    """
    origins, dirs, shape = as_rays(origins, dirs)
    ray, t, sign = _merge_duplicates(*_all_hits(mesh, origins, dirs), tol * mesh_scale(mesh))
    n = len(origins)
    depth_change = -sign
    start_inside = -np.bincount(ray, weights=depth_change, minlength=n)
    ray_start = np.searchsorted(ray, np.arange(n))
    running = np.cumsum(depth_change)
    before_ray = np.concatenate([[0], running])[ray_start]
    depth_after = running - before_ray[ray] + start_inside[ray]
    same_ray = np.zeros(len(ray), dtype=bool)
    same_ray[:-1] = ray[1:] == ray[:-1]
    seg = np.zeros(len(ray))
    seg[:-1] = np.diff(t)
    inside = same_ray & (depth_after > 0)
    total = np.bincount(ray[inside], weights=seg[inside], minlength=n).astype(np.float64)
    total += _leading_segment(ray, t, ray_start, start_inside, n)
    return total.reshape(shape)


def _leading_segment(ray, t, ray_start, start_inside, n):
    """Distance from the origin to the first crossing, for rays that start inside."""
    lead = np.zeros(n)
    has_hit = np.bincount(ray, minlength=n) > 0
    starts_inside = has_hit & (start_inside > 0)
    lead[starts_inside] = t[ray_start[starts_inside]]
    return lead


def raycast_layers(mesh, origins, dirs, max_layers=8, tol=1e-9):
    """Sorted crossing distances per ray: the oracle for depth peeling.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight mesh with outward normals.
    origins : array_like, shape (..., 3)
        Ray origins, world units.
    dirs : array_like, shape (..., 3)
        Ray directions (normalised here).
    max_layers : int, default 8
        Number of layers K kept (the nearest K crossings), >= 1.
    tol : float, default 1e-9
        Duplicate-hit tolerance relative to the mesh's scale.

    Returns
    -------
    ndarray, shape (..., K), float64
        Layer k's distance along the ray, world units; NaN where the ray has fewer crossings.
    """
    if int(max_layers) < 1:
        raise ValueError(f"max_layers must be >= 1, got {max_layers}")
    origins, dirs, shape = as_rays(origins, dirs)
    ray, t, _ = _merge_duplicates(*_all_hits(mesh, origins, dirs), tol * mesh_scale(mesh))
    layers = np.full((len(origins), int(max_layers)), np.nan)
    rank = np.arange(len(ray)) - np.searchsorted(ray, ray)
    kept = rank < max_layers
    layers[ray[kept], rank[kept]] = t[kept]
    return layers.reshape(shape + (int(max_layers),))


def thickness_image(mesh, eye, target, up, fov_y, width, height, transform=None):
    """Exact view-ray thickness of every pixel (the two-pass / peel / additive oracle).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight mesh in object space.
    eye, target, up : array_like, shape (3,)
        Camera frame, world units (CONVENTIONS.md).
    fov_y : float
        Vertical field of view, degrees, in (0, 180).
    width, height : int
        Image size W x H in pixels.
    transform : array_like, shape (4, 4), optional
        Object-to-world matrix applied to a copy of ``mesh``.

    Returns
    -------
    ndarray, shape (H, W), float64
        Inside length along each pixel's centre ray, world units; row 0 at the top.
    """
    if transform is not None:
        mesh = mesh.copy()
        mesh.apply_transform(np.asarray(transform, dtype=np.float64))
    dirs = camera_rays(eye, target, up, fov_y, width, height)
    return raycast_thickness(mesh, np.asarray(eye, dtype=np.float64), dirs)


def sphere_chord(b, R):
    """Analytic chord ``2 sqrt(R^2 - b^2)`` of a sphere at impact parameter ``b``.

    Parameters
    ----------
    b : float or array_like
        Distance from the sphere's centre to the (straight) ray, world units, >= 0.
    R : float
        Sphere radius, world units, > 0.

    Returns
    -------
    ndarray, float64
        Chord length, world units; 0 where ``b >= R`` (the ray misses).
    """
    b = np.asarray(b, dtype=np.float64)
    return 2.0 * np.sqrt(np.maximum(R * R - b * b, 0.0))
