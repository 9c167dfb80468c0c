"""The facade :class:`WaterCaustics`: a caustic map of a pool floor, planned and run on the one road."""
from __future__ import annotations

import math
import numbers

import numpy as np

from ..numerics import f64 as _f64
from .pool import (Pool, Water, floor_albedo, count_in, positive_number, sigma_rgb, box_filter, check_light,
                   patch_bilinear, patch_mipmapped, pool_objects, pool_tiles)
from .waves import (AREAS, HALO_RADIUS_DEG, METHODS, N_WATER, SUN_RADIUS_DEG, WATER_SIGMA, WaterSurface,
                    caustic_weight, etendue_limit, water_normal_from_gradient, wave_state)

# ----------------------------------------------------------------------------- the facade

class WaterCaustics:
    """Caustic irradiance on a pool floor under a wavy water surface: a facade over the planner.

    It builds the pool scene (:meth:`scene`: the water and the floor inside it, lit by ``light``)
    and runs its caustics pass through :meth:`glfx.renderer.Renderer.run`, reading the floor's
    caustic map; ``method``, ``grid``, ``area``, ``photons`` and ``seed`` become the render
    options ``caustics``, ``caustics_grid``, ``caustics_area``, ``caustics_photons`` and
    ``caustics_seed``. The same map lights the floor when the scene is rendered from a camera
    (``glfx.render(wc.scene(), ...)``), and ``glfx plan pool`` explains its passes.

    Parameters
    ----------
    surface : WaterSurface
        The water, around y = 0.
    depth : float, world units, > the surface's largest height
        The floor is the plane y = -depth.
    light : glfx.Light, default sun at the zenith, colour (1, 1, 1)
        Directional light; it must shine downward, at most 85 degrees from the zenith.
        ``color`` is E0, the irradiance on a surface facing it.
    grid : int, default 128, [2, 2048]
        Grid cells per patch side: the wave mesh (mesh) or the floor mesh (gsc).
    ior : float, default 1.333, >= 1
        Index of the water (air above is 1).
    sigma : float or (3,) float, default :data:`WATER_SIGMA`, 1/world units, >= 0
        Absorption coefficient of the water per RGB channel (0: clear).
    method : {"gsc", "mesh", "photons"}, default "mesh"
    size : float, default 1.0, world units, > 0
        Side of the square floor patch.
    center : (2,) float, default (0, 0), world units
        (x, z) of the patch centre.
    area : {"geometry", "derivatives"}, default "geometry"
        How the mesh method finds A0/A1. ``"derivatives"``: ``|det|`` of the screen-space
        derivatives of the source position, per fragment (the WebGL-demo form); a triangle is
        point-sampled, so a cusp sliver that happens to cover a pixel centre deposits far more
        than its flux (smooth away from cusps, noisy at them). ``"geometry"``: the triangle's
        area ratio in a geometry shader, and an exact footprint: each pixel gets the triangle's
        irradiance times the area of the triangle inside it (energy exact, box-filtered: no
        moire where the landing triangles are about a pixel in size, no dropped sub-pixel
        triangles; a triangle inside one pixel or collapsed by a cusp puts its whole flux in
        the pixel under its centroid).
    photons : int or None, default None, [2, 8192]
        Photons per patch side for method "photons" (M, so M^2 rays); None: 8 per pixel side.
    max_ratio : float or None, default None (:func:`etendue_limit`), > 0
        Cusp clamp of A0/A1 for the mesh method.
    sun_radius, halo_radius : float, default 0.265 and 2.65, degrees, 0 < sun < halo < 45
        GSC's sun disc and halo (the sun texture).
    seed : int, default 0
        Photon jitter.
    ctx : moderngl.Context, optional
        Defaults to glfx's context.
    """

    def __init__(self, surface, depth, light=None, grid=128, ior=N_WATER, sigma=WATER_SIGMA, method="mesh",
                 size=1.0, center=(0.0, 0.0), area="geometry", photons=None, max_ratio=None,
                 sun_radius=SUN_RADIUS_DEG, halo_radius=HALO_RADIUS_DEG, seed=0, ctx=None):
        from ..scene import Light
        if not isinstance(surface, WaterSurface):
            raise TypeError(f"WaterCaustics surface must be a glfx.caustics.WaterSurface; got {type(surface).__name__}")
        self.surface = surface
        self.depth = positive_number("depth", depth, "the floor is the plane y = -depth")
        if self.depth <= surface.max_height():
            raise ValueError(f"WaterCaustics depth {depth!r} must exceed the surface's largest height "
                             f"{surface.max_height():.4g}: the troughs would reach through the floor")
        self.light = Light() if light is None else light
        if not isinstance(self.light, Light):
            raise TypeError(f"WaterCaustics light must be a glfx.Light; got {type(self.light).__name__}")
        check_light(self.light.direction, "WaterCaustics")
        self.grid = count_in("grid", grid, 2, 2048, "cells per patch side")
        self.ior = positive_number("ior", ior, "the water's refractive index; air is 1")
        if self.ior < 1.0:
            raise ValueError(f"WaterCaustics ior must be >= 1 (water is denser than the air above it); got {ior!r}")
        self.sigma = sigma_rgb(sigma, "WaterCaustics")
        if method not in METHODS:
            raise ValueError(f"WaterCaustics method must be one of {', '.join(METHODS)}; got {method!r}")
        if area not in AREAS:
            raise ValueError(f"WaterCaustics area must be one of {', '.join(AREAS)}; got {area!r}")
        self.method, self.area = method, area
        self.size = positive_number("size", size, "side of the floor patch")
        c = _f64(center)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise ValueError(f"WaterCaustics center must be 2 finite numbers (x, z); got {center!r}")
        self.center = c
        self.photons = None if photons is None else count_in("photons", photons, 2, 8192, "photons per patch side")
        self.max_ratio = etendue_limit(self.ior) if max_ratio is None else \
            positive_number("max_ratio", max_ratio, "the cusp clamp of A0/A1")
        self.sun_radius = positive_number("sun_radius", sun_radius, "degrees")
        self.halo_radius = positive_number("halo_radius", halo_radius, "degrees")
        if not self.sun_radius < self.halo_radius < 45.0:
            raise ValueError(f"WaterCaustics needs 0 < sun_radius < halo_radius < 45 degrees; got "
                             f"{sun_radius!r}, {halo_radius!r}")
        self.seed = int(seed)
        self.ctx = ctx

    # ---- geometry
    @property
    def periodic(self) -> bool:
        """Whether the surface tiles the patch (then the energy balance is exact)."""
        return self.surface.is_periodic(self.size)

    @property
    def patch(self):
        """``(x_min, z_min, side)`` of the floor patch."""
        half = self.size / 2
        return float(self.center[0] - half), float(self.center[1] - half), self.size

    def pool(self, time=0.0) -> Pool:
        """The caustics problem this facade describes, at ``time``."""
        return Pool(self.surface, self.depth, self.patch, self.light.direction, self.light.color, self.ior,
                    tuple(self.sigma), float(time), self.sun_radius, self.halo_radius, self.max_ratio)

    def reach(self) -> float:
        """Bound on the horizontal distance light travels from the surface to the floor (:meth:`Pool.reach`)."""
        return self.pool().reach()

    def source_region(self, cells: int):
        """The surface region whose light can land on the patch (:meth:`Pool.source_region`)."""
        return self.pool().source_region(cells)

    # ---- the scene and its plan
    def scene(self, time=0.0, camera=None):
        """The pool as a :class:`glfx.Scene`: the water (:class:`Water`) and the floor inside it,
        lit by this facade's light, seen by ``camera`` (default: from above the patch)."""
        from ..scene import Camera, Environment, Scene
        water = Water(self.surface, self.ior, self.sigma, time, self.sun_radius, self.halo_radius, self.max_ratio)
        cx, cz = self.center
        cam = camera or Camera(eye=(cx, 0.9 * self.size, cz + 1.1 * self.size), target=(cx, -self.depth, cz),
                               fov_y=45.0)
        return Scene(camera=cam, environment=Environment.procedural("sky"), lights=[self.light],
                     objects=pool_objects(self.surface, self.depth, self.size, self.center, water))

    def options(self, area=None, map_size=0) -> dict:
        """The render options this facade stands for (``map_size=0``: the map is the frame)."""
        opts = {"caustics": self.method, "caustics_grid": self.grid, "caustics_area": area or self.area,
                "caustics_seed": self.seed, "caustics_map_size": map_size}
        if self.photons is not None:
            opts["caustics_photons"] = self.photons
        return opts

    def plan(self):
        """The caustics passes :meth:`render` runs (the floor's, from the pool scene's plan)."""
        from ..planner import plan as make_plan
        return [p for p in make_plan(self.scene(), **self.options()).passes if p.name.startswith("caustics")]

    def _map(self, width, height, time, area=None):
        """The floor's caustic map (H, W, 4) float32 through the one road: RGB irradiance, and in
        alpha the sheets that cover each pixel centre (mesh method, point-sampled)."""
        from ..planner import plan as make_plan
        from ..renderer import default_renderer
        width = count_in("width", width, 1, 4096, "pixels")
        height = count_in("height", height, 1, 4096, "pixels")
        if isinstance(time, bool) or not isinstance(time, numbers.Real) or not math.isfinite(time):
            raise ValueError(f"WaterCaustics time must be a finite number of seconds; got {time!r}")
        plan = make_plan(self.scene(float(time)), **self.options(area))
        return default_renderer(self.ctx).run(plan, width, height, read=FLOOR_MAP)[FLOOR_MAP]

    def render(self, width, height, time=0.0, box=1):
        """Caustic irradiance on the floor patch seen from straight above.

        Parameters
        ----------
        width, height : int, pixels, [1, 4096]
        time : float, default 0.0, seconds
        box : int, default 1, odd
            Box filter applied to the result (1: none); the comparisons use the same box for
            every method.

        Returns
        -------
        ndarray (H, W, 3) float32, linear irradiance (units of ``light.color``), row 0 at z_min.
        """
        if box != 1:
            box_filter(np.zeros((1, 1)), box)        # a bad box size fails before the render
        img = self._map(width, height, time)[..., :3]
        if box != 1:
            img = box_filter(img, box, self.periodic)
        bad = ~np.isfinite(img)
        if bad.any():
            from ..renderer import RenderError
            raise RenderError(f"caustics ({self.method}) produced {int(bad.any(-1).sum())} NaN or inf pixels")
        return np.ascontiguousarray(img, dtype=np.float32)

    def sheet_count(self, width, height, time=0.0):
        """How many refracted sheets of the wave mesh cover each floor pixel's centre (mesh
        method only, always point-sampled): 1 where the light is not folded, 3, 5, ... inside
        a caustic's fold.

        Returns
        -------
        ndarray (H, W) float32.
        """
        if self.method != "mesh":
            raise ValueError(f"sheet_count needs method='mesh'; this WaterCaustics uses {self.method!r}")
        return self._map(width, height, time, "derivatives")[..., 3].copy()

    def transmitted_flux(self, time=0.0, samples=512):
        """Power entering the water over the patch, ``E0 A mean((1 - F)(-l . N~))``, by float64
        quadrature on a ``samples`` x ``samples`` grid (spectrally accurate when periodic).

        With sigma = 0 and a periodic surface this is exactly what reaches the floor.

        Returns
        -------
        ndarray (3,) float64.
        """
        n = count_in("samples", samples, 2, 8192, "quadrature points per side")
        x0, z0, L = self.patch
        u = (np.arange(n) + 0.5) / n * L
        x, z = np.meshgrid(x0 + u, z0 + u)
        _, gx, gz = wave_state(x, z, time, self.surface.waves, height=False)
        w = caustic_weight(np.asarray(self.light.direction), water_normal_from_gradient(gx, gz), self.ior, 0.0, 0.0)
        return w.mean(axis=(0, 1)) * np.asarray(self.light.color) * L * L

    def floor_image(self, width, height, camera=None, time=0.0, albedo=None, ambient=0.15, map_size=128, box=1,
                    samples=2, filtered=True):
        """The floor as a camera under water sees it: a tiled (or given) albedo lit by the
        caustics and an ambient term, attenuated by the water between floor and camera.

        ``L = albedo / pi (E + ambient E0) exp(-sigma d)`` (``samples`` x ``samples`` per pixel), with E
        the caustic map (:meth:`render` at ``map_size``, sampled bilinearly, wrapped when
        periodic) and d the distance along the view ray. The view ray is not refracted (the camera is under water);
        rays that miss the floor patch see the water's ambient colour.

        Parameters
        ----------
        width, height : int, pixels, [1, 4096]
        camera : glfx.Camera, optional
            Must be under the water and above the floor; default a diver's view of the patch.
        time : float, default 0.0, seconds
        albedo : (h, w, 3) float array in [0, 1], optional
            Linear floor albedo over the patch (row 0 at z_min); default pool tiles.
        ambient : float, default 0.15, >= 0
            Sky light reaching the floor, as a fraction of E0.
        map_size : int, default 128, [2, 2048]
            Pixels per side of the caustic map.
        box : int, default 1, odd
            Box filter of the caustic map.
        samples : int, default 2, [1, 16]
            Samples per pixel side.
        filtered : bool, default True
            Filter over each sample's footprint on the floor (from the screen-space derivatives
            of the floor coordinates, like GLSL's fwidth): the default tiles' grout lines box
            filtered (:func:`glfx.caustics.pool.grout_coverage`), the caustic map trilinear
            (:func:`glfx.caustics.pool.patch_mipmapped`, anisotropic); toward the horizon, where a pixel covers
            many tiles, both fade to their average instead of shimmering. False point samples
            them (the reference of ``tests/test_caustics.py``, at 12 x 12 samples).

        Returns
        -------
        ndarray (H, W, 3) float32, linear radiance, row 0 at the top.
        """
        from ..scene import Camera
        x0, z0, L = self.patch
        cam = camera or Camera(eye=(self.center[0], -self.depth + 0.45 * L, self.center[1] + 0.8 * L),
                               target=(self.center[0], -self.depth, self.center[1] - 0.1 * L), fov_y=55.0)
        if not isinstance(cam, Camera):
            raise TypeError(f"floor_image camera must be a glfx.Camera; got {type(cam).__name__}")
        if not -self.depth < cam.eye[1] < -self.surface.max_height():
            raise ValueError(f"floor_image camera eye y = {cam.eye[1]:.4g} must be under the water (below "
                             f"{-self.surface.max_height():.4g}) and above the floor ({-self.depth:.4g})")
        if not (isinstance(ambient, numbers.Real) and math.isfinite(ambient) and ambient >= 0):
            raise ValueError(f"floor_image ambient must be a finite number >= 0; got {ambient!r}")
        E = _f64(self.render(count_in("map_size", map_size, 2, 2048, "pixels"), map_size, time, box))
        w, h = count_in("width", width, 1, 4096, "pixels"), count_in("height", height, 1, 4096, "pixels")
        n = count_in("samples", samples, 1, 16, "samples per pixel side")
        d = cam.rays(n * w, n * h)
        eye = np.asarray(cam.eye)
        t_plane = (-self.depth - eye[1]) / np.minimum(d[..., 1], -1e-12)    # finite: far past the horizon
        t = np.where(d[..., 1] < 0, t_plane, np.inf)
        p = eye + np.where(np.isfinite(t), t, 0.0)[..., None] * d
        u, v = (p[..., 0] - x0) / L, (p[..., 2] - z0) / L
        hit = np.isfinite(t) & (self.periodic | ((u >= 0) & (u < 1) & (v >= 0) & (v < 1)))
        footprint = 0.0
        if filtered:          # |d/dx| + |d/dy| per sample (fwidth), from the plane through every ray
            q = eye + t_plane[..., None] * d
            qu, qv = (q[..., 0] - x0) / L, (q[..., 2] - z0) / L
            # (d/dx, d/dy) per sample, in units of the samples' spacing (dFdx, dFdy)
            du = np.stack([np.gradient(qu, axis=1), np.gradient(qu, axis=0)], -1)
            dv = np.stack([np.gradient(qv, axis=1), np.gradient(qv, axis=0)], -1)
            footprint = np.stack([np.abs(du).sum(-1), np.abs(dv).sum(-1)], -1)        # fwidth
            E_at = patch_mipmapped(E, u, v, du, dv)          # the caustic map, mipmapped and anisotropic
        else:
            E_at = patch_bilinear(E, u, v)
        light = E_at + ambient * np.asarray(self.light.color)
        if albedo is not None:
            base = patch_bilinear(floor_albedo(albedo), u, v)
        else:
            base = pool_tiles(u, v, footprint=footprint)
        radiance = base / np.pi * light * np.exp(-np.minimum(self.sigma * np.where(hit, t, 0.0)[..., None], 80.0))
        water = ambient * np.asarray(self.light.color) * np.array([0.05, 0.16, 0.2]) / np.pi
        img = np.where(hit[..., None], radiance, water)
        return img.reshape(h, n, w, n, 3).mean(axis=(1, 3)).astype(np.float32)


FLOOR_MAP = "caustics[1]"
"""The resource the facade reads: the caustic map of its scene's floor (object 1)."""
