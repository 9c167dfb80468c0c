"""The caustics problem and the scene's side of it: :class:`Pool` (what a method computes),
:class:`Water` (the material), :func:`pool_objects` (a water body with a floor inside it), and the
image helpers the comparisons share (:func:`box_filter`, :func:`floor_flux`).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from ..materials import Glass
from ..numerics import f64 as _f64
from .waves import HALO_RADIUS_DEG, N_WATER, SUN_RADIUS_DEG, WATER_SIGMA, WaterSurface, etendue_limit

# ----------------------------------------------------------------------------- image helpers

def box_filter(image, size, periodic=True):
    """Mean over a ``size`` x ``size`` box around each pixel (the comparisons' common filter).

    Parameters
    ----------
    image : (H, W) or (H, W, C) array
    size : int, odd, >= 1, pixels
    periodic : bool, default True
        Wrap around the edges (a periodic patch); otherwise repeat the edge pixels.

    Returns
    -------
    ndarray, float32, the shape of ``image``.
    """
    if not isinstance(size, numbers.Integral) or size < 1 or size % 2 == 0:
        raise ValueError(f"box filter size must be an odd number of pixels >= 1 (an even box shifts the "
                         f"image by half a pixel); got {size!r}")
    a = _f64(image)
    r = size // 2
    for axis in (0, 1):
        if periodic:
            a = sum(np.roll(a, s, axis=axis) for s in range(-r, r + 1)) / size
        else:
            pad = [(0, 0)] * a.ndim
            pad[axis] = (r, r)
            p = np.pad(a, pad, mode="edge")
            n = a.shape[axis]
            a = sum(np.take(p, range(s, s + n), axis=axis) for s in range(size)) / size
    return a.astype(np.float32)


def floor_flux(image, size):
    """Power landing on the floor patch: ``sum E A_bin`` per channel (world units^2 x E).

    Parameters
    ----------
    image : (H, W, 3) array
        Caustic irradiance.
    size : float, world units, > 0
        Side of the square patch the image covers.
    """
    a = _f64(image)
    return a.sum(axis=(0, 1)) * (size * size / (a.shape[0] * a.shape[1]))


# ----------------------------------------------------------------------------- the effect

def positive_number(name, v, why, who="WaterCaustics"):
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) or v <= 0:
        raise ValueError(f"{who} {name} must be a finite number > 0 ({why}); got {v!r}")
    return float(v)


def count_in(name, v, low, high, why):
    if isinstance(v, bool) or not isinstance(v, numbers.Integral) or not low <= v <= high:
        raise ValueError(f"WaterCaustics {name} must be an integer in [{low}, {high}] ({why}); got {v!r}")
    return int(v)


def sigma_rgb(v, who):
    s = np.broadcast_to(_f64(v), (3,)).copy() if np.ndim(v) in (0, 1) and np.size(v) in (1, 3) else None
    if s is None or not np.all(np.isfinite(s)) or np.any(s < 0):
        raise ValueError(f"{who} sigma must be a number or 3 numbers >= 0 (absorption per world unit); got {v!r}")
    return s


def check_light(direction, who):
    if direction[1] >= -math.cos(math.radians(85.0)):
        raise ValueError(f"{who} light direction {tuple(float(x) for x in direction)} must travel downward, at most "
                         "85 degrees from the zenith (y < -0.087): grazing light crosses many patches")


# ----------------------------------------------------------------------------- the problem

@dataclass(frozen=True, eq=False)
class Pool:
    """One caustics problem, everything a method needs: a water surface around y = 0, a floor
    ``depth`` below it, the square floor patch ``(x_min, z_min, side)`` the map covers, and a
    directional light. Built by :class:`CausticsEffect` from a scene (glfx/passes/caustics.py) and
    by :class:`WaterCaustics` from its arguments; the executors and the photon reference read it.
    """
    surface: WaterSurface
    depth: float
    patch: tuple
    light_dir: tuple = (0.0, -1.0, 0.0)
    light_color: tuple = (1.0, 1.0, 1.0)
    ior: float = N_WATER
    sigma: tuple = WATER_SIGMA
    time: float = 0.0
    sun_radius: float = SUN_RADIUS_DEG
    halo_radius: float = HALO_RADIUS_DEG
    max_ratio: float = 0.0

    @property
    def periodic(self) -> bool:
        """Whether the surface tiles the patch (then the energy balance is exact)."""
        return self.surface.is_periodic(self.patch[2])

    def reach(self) -> float:
        """Bound on the horizontal distance light travels from the surface to the floor.

        The refracted ray lies on the arc between the light and -N, so its angle from the
        vertical is at most ``min(max(tau, theta_l), theta_l + g(theta_l + tau))`` with tau the
        largest normal tilt and ``g(theta) = theta - asin(sin(theta) / n)`` the bending.
        """
        down = math.acos(min(1.0, -self.light_dir[1]))
        tau = math.atan(self.surface.max_slope())
        t = min(down + tau, math.pi / 2)
        bend = t - math.asin(math.sin(t) / self.ior)
        angle = min(max(tau, down), down + bend)
        return (self.depth + self.surface.max_height()) * math.tan(angle)

    def source_region(self, cells: int):
        """``(x_min, z_min, side, cells)``: the surface region whose light can land on the patch,
        on a lattice of ``cells`` per patch side (extended by whole cells)."""
        x0, z0, L = self.patch
        h = L / cells
        ext = int(math.ceil(self.reach() / h - 1e-9))
        if ext > 4 * cells:
            raise ValueError(f"light can travel {self.reach():.3g} world units sideways, more than 4 patch "
                             "widths: lower the waves' slope or the depth, or raise the sun")
        return x0 - ext * h, z0 - ext * h, (cells + 2 * ext) * h, cells + 2 * ext

    def mesh_region(self, grid: int, width: int, height: int):
        """The mesh's source region: :meth:`source_region` widened by one pixel (a triangle's
        footprint reaches past its centroid) and shifted by an irrational fraction of a cell, so grid
        vertices do not sit on pixel centres: a point-sampled vertex picks one of its triangles
        by angle, not area, which biases the flux."""
        sx, sz, side, cells = self.source_region(grid)
        h = side / cells
        pad = int(math.ceil(self.patch[2] / min(width, height) / h))
        return (sx - (pad + MESH_OFFSET[0]) * h, sz - (pad + MESH_OFFSET[1]) * h, side + (2 * pad + 1) * h,
                cells + 2 * pad + 1)


MESH_OFFSET = (0.3819660112501051, 0.6180339887498949)
"""Shift of the mesh's source lattice, in cells (the golden ratio's fractional parts)."""


# ----------------------------------------------------------------------------- the material

class Water(Glass):
    """A body of water under a wavy surface: it refracts as glass of index ``ior``, absorbs by
    ``sigma``, and throws caustics on what lies ``inside`` it (a pool floor), lit by the scene's
    first light (slides "Caustics" and "Water Caustics"; the option ``caustics`` picks the method).

    The surface is analytic (``surface``, around the top of the water object's bounds); the water
    object's mesh is what the camera sees of it.

    Parameters
    ----------
    surface : WaterSurface
    ior : float, default 1.333, >= 1
        Index of the water (air above is 1).
    sigma : float or (3,) float, default :data:`WATER_SIGMA`, 1/world units, >= 0
        Absorption per RGB channel (0: clear).
    time : float, default 0.0, seconds
        When the waves are seen.
    sun_radius, halo_radius : float, default 0.265 and 2.65, degrees, 0 < sun < halo < 45
        The sun's angular radius (its disc bounds how far light can concentrate: the cusp clamp
        at the etendue limit) and GSC's halo (the artistic constant of the cheapest rung).
    max_ratio : float, optional, > 0
        Cusp clamp of the area ratio A0/A1; default :func:`etendue_limit` of ``ior`` and the sun.
    name : str, default "water"
    """

    def __init__(self, surface, ior=N_WATER, sigma=WATER_SIGMA, time=0.0, sun_radius=SUN_RADIUS_DEG,
                 halo_radius=HALO_RADIUS_DEG, max_ratio=None, name="water"):
        if not isinstance(surface, WaterSurface):
            raise TypeError(f"Water surface must be a glfx.caustics.WaterSurface; got {type(surface).__name__}")
        ior = positive_number("ior", ior, "the water's refractive index; air is 1", who="Water")
        if ior < 1.0:
            raise ValueError(f"Water ior must be >= 1 (water is denser than the air above it); got {ior!r}")
        super().__init__(ior=ior, name=name)
        self.surface = surface
        self.water_sigma = sigma_rgb(sigma, "Water")
        if isinstance(time, bool) or not isinstance(time, numbers.Real) or not math.isfinite(time):
            raise ValueError(f"Water time must be a finite number of seconds; got {time!r}")
        self.time = float(time)
        self.sun_radius = positive_number("sun_radius", sun_radius, "degrees", who="Water")
        self.halo_radius = positive_number("halo_radius", halo_radius, "degrees", who="Water")
        if not self.sun_radius < self.halo_radius < 45.0:
            raise ValueError(f"Water needs 0 < sun_radius < halo_radius < 45 degrees; got {sun_radius!r}, "
                             f"{halo_radius!r}")
        self.max_ratio = etendue_limit(ior, self.sun_radius) if max_ratio is None else \
            positive_number("max_ratio", max_ratio, "the cusp clamp of A0/A1", who="Water")

    @property
    def absorbs(self) -> bool:
        return bool(np.any(self.water_sigma > 0))

    def sigma(self) -> np.ndarray:
        return self.water_sigma.copy()

    def __repr__(self):
        return f"Water({self.surface!r}, ior={self.ior}, sigma={tuple(float(x) for x in self.water_sigma)})"


def pool_objects(surface, depth, size=1.0, center=(0.0, 0.0), water=None, floor=None, thickness=0.02):
    """The two objects of a pool: the water (a box from below the floor up to y = 0, over the
    patch) and the floor ``inside`` it (a slab whose top is the patch at y = -depth).

    Parameters
    ----------
    surface : WaterSurface
    depth : float, world units, > the surface's largest height
    size : float, default 1.0
        Side of the square floor patch, world units.
    center : (2,) float, default (0, 0)
        (x, z) of the patch centre.
    water : Water, optional
        Default ``Water(surface)``.
    floor : Material, optional
        Default a tiled-turquoise ``Diffuse``.
    thickness : float, default 0.02
        The floor slab's thickness, world units.

    Returns
    -------
    list of glfx.Object
        ``[water, floor]``.
    """
    from ..materials import Diffuse
    from ..meshes import box
    from ..scene import Object
    cx, cz = (float(c) for c in center)
    lo_y = -depth - 2.0 * thickness
    wt, ft = np.eye(4), np.eye(4)
    wt[:3, 3] = (cx, lo_y / 2.0, cz)
    ft[:3, 3] = (cx, -depth - thickness / 2.0, cz)
    meshes = []
    for extents in ((size, -lo_y, size), (size, thickness, size)):
        m = box(extents)
        m.metadata["glfx_mesh"] = {"name": "box", "size": [float(x) for x in extents]}   # a scene file names it
        meshes.append(m)
    w = Object(meshes[0], water or Water(surface), wt, name="water")
    f = Object(meshes[1], floor or Diffuse((0.55, 0.78, 0.82)), ft, name="pool floor", inside=w)
    return [w, f]


def patch_bilinear(img, u, v):
    """Bilinear, wrapped sample of an (h, w, 3) image at patch coordinates (u, v) in [0, 1)."""
    h, w = img.shape[:2]
    x, y = u * w - 0.5, v * h - 0.5
    i0, j0 = np.floor(y).astype(np.int64), np.floor(x).astype(np.int64)
    fy, fx = (y - i0)[..., None], (x - j0)[..., None]
    i0, j0, i1, j1 = i0 % h, j0 % w, (i0 + 1) % h, (j0 + 1) % w
    top = img[i0, j0] * (1 - fx) + img[i0, j1] * fx
    bottom = img[i1, j0] * (1 - fx) + img[i1, j1] * fx
    return top * (1 - fy) + bottom * fy


def mip_levels(img):
    """Box-filtered levels of an (h, w, 3) image: itself, then 2 x 2 means while both sides are
    even, ending with its mean (1 x 1)."""
    levels = [_f64(img)]
    while levels[-1].shape[0] % 2 == 0 and levels[-1].shape[1] % 2 == 0 and min(levels[-1].shape[:2]) > 1:
        a = levels[-1]
        levels.append(a.reshape(a.shape[0] // 2, 2, a.shape[1] // 2, 2, a.shape[2]).mean(axis=(1, 3)))
    if levels[-1].shape[:2] != (1, 1):
        levels.append(levels[0].mean(axis=(0, 1), keepdims=True))
    return levels


#: Most taps of :func:`patch_mipmapped` along a footprint's long axis (GL's max anisotropy).
MAX_ANISOTROPY = 8


def patch_mipmapped(img, u, v, du, dv, max_anisotropy=MAX_ANISOTROPY):
    """Anisotropic trilinear, wrapped sample of an (h, w, 3) image at patch coordinates (u, v),
    like a GL mipmapped texture with anisotropic filtering (the GL spec's approximation).

    ``du``, ``dv``: (..., 2) the screen-space derivatives of (u, v) along the pixel's x and y
    (``dFdx``, ``dFdy``). With P the footprint's axes in texels, ``N = min(ceil(Pmax / Pmin),
    max_anisotropy)`` taps spread along the longer axis, each trilinear at level of detail
    ``log2(Pmax / N)`` over :func:`mip_levels` (the last level the image's mean). A footprint of
    at most one texel is :func:`patch_bilinear` itself."""
    levels = mip_levels(img)
    h, w = img.shape[:2]
    du, dv = _f64(du), _f64(dv)
    jx = np.stack([du[..., 0] * w, dv[..., 0] * h], -1)          # texels per pixel along x
    jy = np.stack([du[..., 1] * w, dv[..., 1] * h], -1)
    px, py = np.linalg.norm(jx, axis=-1), np.linalg.norm(jy, axis=-1)
    major = np.where((px >= py)[..., None], jx, jy)
    pmax, pmin = np.maximum(px, py), np.minimum(px, py)
    n = np.clip(np.ceil(pmax / np.maximum(pmin, 1e-12)), 1, max_anisotropy)
    lod = np.clip(np.log2(np.maximum(pmax / n, 1.0)), 0.0, len(levels) - 1.0)
    out = np.zeros(np.shape(u) + (img.shape[2],))
    for i in range(int(n.max()) if n.size else 0):
        m = n > i
        off = ((i + 0.5) / n[m] - 0.5)[:, None] * major[m] / np.array([w, h])
        ut, vt = u[m] + off[:, 0], v[m] + off[:, 1]
        tap = np.zeros((int(m.sum()), img.shape[2]))
        for k, lev in enumerate(levels):
            wk = np.maximum(0.0, 1.0 - np.abs(lod[m] - k))
            mk = wk > 0
            if mk.any():
                tap[mk] += wk[mk][:, None] * patch_bilinear(lev, ut[mk], vt[mk])
        out[m] += tap / n[m][:, None]
    return out


def floor_albedo(a):
    a = _f64(a)
    if a.ndim != 3 or a.shape[2] != 3 or min(a.shape[:2]) < 1:
        raise ValueError(f"floor_image albedo must be an (h, w, 3) linear RGB image; got shape {a.shape}")
    if not np.all(np.isfinite(a)) or a.min() < 0 or a.max() > 1:
        raise ValueError("floor_image albedo must be finite and within [0, 1] (a reflectance)")
    return a


#: Half the width of a grout line, in tiles (lines 6 % of a tile wide), and the two albedos.
GROUT_HALF_WIDTH = 0.03
TILE_ALBEDO = (0.55, 0.78, 0.82)
GROUT_ALBEDO = (0.22, 0.25, 0.25)


def _grout_integral(s, half):
    """Length of grout in [-half, s - half] along one axis (lines are [k - half, k + half])."""
    k = np.floor(s)
    return k * (2.0 * half) + np.minimum(s - k, 2.0 * half)


def grout_coverage(x, width, half=GROUT_HALF_WIDTH):
    """Fraction of the box footprint ``[x - width/2, x + width/2]`` (one axis, in tiles) that the
    grout lines ``|x - k| < half`` (every integer k) cover: the analytic box filter of the line
    pattern (a "filtered grid", after Inigo Quilez), so a footprint far larger than a tile gives
    the lines' average ``2 half`` instead of aliasing. ``width == 0`` is a point sample (1 on a
    line, 0 between; a point exactly at ``|x - k| == half`` is tile).

    Parameters
    ----------
    x : array, tiles
    width : array, tiles, >= 0 (broadcast with ``x``)
    half : float in (0, 0.5)

    Returns
    -------
    ndarray float64 in [0, 1].
    """
    x, w = np.broadcast_arrays(_f64(x), np.abs(_f64(width)))
    if not 0.0 < half < 0.5:
        raise ValueError(f"grout_coverage half must be in (0, 0.5) tiles; got {half!r}")
    point = (np.abs(x - np.round(x)) < half).astype(np.float64)
    lo, hi = x - 0.5 * w + half, x + 0.5 * w + half
    # whole periods first (exact for a footprint of many tiles), then the remainder
    box = (_grout_integral(hi, half) - _grout_integral(lo, half)) / np.where(w > 0, w, 1.0)
    return np.clip(np.where(w > 1e-9, box, point), 0.0, 1.0)


def pool_tiles(u, v, tiles=8, footprint=0.0):
    """Linear albedo of pool tiles over patch coordinates (u, v): ``tiles`` per side, light
    turquoise with dark grout lines 6% of a tile wide.

    ``footprint``: the width of each sample's box footprint along u and v (patch units; a scalar,
    or an array broadcast with ``(..., 2)`` as (du, dv)), e.g. ``|du/dx| + |du/dy|`` of the pixel
    grid. The grout is box filtered over it (:func:`grout_coverage` along each axis, lines along u
    and v combined as ``1 - (1 - cu)(1 - cv)``), so tiles far away fade to their average colour
    instead of shimmering; 0 (default) point samples them.

    Returns
    -------
    ndarray (..., 3), float64 in [0, 1].
    """
    u, v = _f64(u), _f64(v)
    fp = np.broadcast_to(np.abs(_f64(footprint)), np.broadcast_shapes(np.shape(footprint), (2,))
                         if np.ndim(footprint) else (2,))
    cu = grout_coverage(u * tiles, fp[..., 0] * tiles)
    cv = grout_coverage(v * tiles, fp[..., 1] * tiles)
    grout = 1.0 - (1.0 - cu) * (1.0 - cv)
    return np.asarray(TILE_ALBEDO) + grout[..., None] * (np.asarray(GROUT_ALBEDO) - np.asarray(TILE_ALBEDO))
