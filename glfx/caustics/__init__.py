"""Water caustics on a pool floor (slides "Caustics" and "Water Caustics"; PHYSICS.md section 7).

Sunlight refracted by a wavy water surface concentrates into bright lines on the floor. A scene
asks for caustics with a :class:`Water` object and an object ``inside`` it (the floor), lit by a
light; the option ``caustics`` picks one of three ways of computing the caustic irradiance
E(x, z) on the floor's square patch, seen from straight above (orthographic):

========= ====================================== ===========================================
method    what it computes                        what it assumes
========= ====================================== ===========================================
gsc       Guardado & Sanchez-Crespo (GPU Gems 1,  sun at the zenith; light travels straight
          ch. 2): per floor vertex, a vertical    down (no horizontal travel); no focusing
          ray up to the wave, refracted in        Jacobian; no energy conservation. An
          reverse; its angle to the vertical      aesthetic approximation: brightness means
          looks up a sun texture (disc + halo)    "this floor point sees the sun", not flux.
mesh      the physically based forward mesh:      the light is a distant directional sun of
          refract the light at each grid vertex,  zero size (cusps are clamped at the
          hit the floor, E = E0 (1 - F) (A0/A1)   etendue limit of a 0.53 degree sun); no
          exp(-sigma len), blended additively;    self-shadowing between waves; cusps are
          A0/A1 from a geometry shader's triangle resolved only to the grid's projected
          areas, each pixel taking the exact      cell size; with "derivatives", cusp
          area of the triangle inside it, or      slivers are point-sampled (noisy)
          from screen-space derivatives
photons   the float64 reference: M^2 rays through the same as mesh, with Monte Carlo noise
          the analytic surface, binned on the     ~ 1/sqrt(photons per bin)
          floor, normalised by ray density
========= ====================================== ===========================================

Geometry: the water surface is ``y = h(x, z, t)`` around y = 0 (:class:`WaterSurface`, a sum of
sines), the floor is the plane ``y = -depth``, and the patch is ``[cx - L/2, cx + L/2] x
[cz - L/2, cz + L/2]``. Image column j sees ``x = x_min + (j + 0.5) L / W`` and row i sees
``z = z_min + (i + 0.5) L / H`` (row 0 at z_min: a camera above looking down with up = -Z).

Irradiance: a light of irradiance E0 (``Light.color``) travelling along ``l`` puts the flux
``E0 (-l . N~) dA0`` on the water above a horizontal cell dA0, where ``N~ = (-h_x, 1, -h_z)``
(``-l . N~ = cos(theta_i) dS / dA0``; it is exactly 1 for a sun at the zenith). A fraction
``1 - F(theta_i)`` enters, travels a path ``len`` to the floor and lands on an area dA1, so

    E(x1) = E0 (1 - F) (A0 / A1) exp(-sigma len),   A0 = (-l . N~) dA0,

the slide formula with A0 the beam cross-section caught by the source cell. On a periodic
patch with sigma = 0 the floor receives ``sum E A_bin = E0 A mean((1 - F)(-l . N~))``, which
is ``E0 A mean(1 - F)`` for a sun at the zenith. Light entering water cannot undergo total
internal reflection (eta = 1/1.333 < 1); GSC's reverse ray (water to air, eta = 1.333) can.

This package gathers the slide's float64 twins and the analytic surface (:mod:`.waves`: each
GLSL function under ``shaders/caustics/`` has a twin of the same name and argument order, tested
through :mod:`glfx.twin_specs.caustics`), the material and the problem an executor solves
(:mod:`.pool`: :class:`Water`, :class:`Pool`), and the facade :class:`WaterCaustics` that renders
a caustic map through the planner (:mod:`.facade`). The effect and the GPU passes are glfx/passes/caustics.py; the float64 photon
histogram is :func:`glfx.reference.caustics.photon_histogram`. The wave parameters are compile-time
constants of the programs (:meth:`WaterSurface.defines`); time is a uniform.
"""
from __future__ import annotations

from .facade import FLOOR_MAP, WaterCaustics
from .pool import MESH_OFFSET, Pool, Water, box_filter, check_light, floor_flux, patch_bilinear, pool_objects, pool_tiles
from .waves import (AREAS, GRAVITY, GSC_NO_SUN, HALO_LEVEL, HALO_RADIUS_DEG, MAX_WAVES, METHODS, N_WATER,
                    SUN_RADIUS_DEG, TWIN_SURFACE, WATER_SIGMA, WaterSurface, area_ratio, caustic_weight,
                    barycentric_weights, etendue_limit, gsc_angle, gsc_sun, refract_to_floor, triangle_area_ratio,
                    triangle_pixel_overlap, water_gradient,
                    water_height, water_normal, water_normal_from_gradient, wave_state)

__all__ = ["WaterSurface", "Water", "Pool", "WaterCaustics", "pool_objects", "wave_state",
           "water_normal_from_gradient", "water_height", "water_gradient", "water_normal",
           "refract_to_floor", "caustic_weight", "area_ratio", "triangle_area_ratio", "triangle_pixel_overlap", "barycentric_weights", "gsc_angle",
           "gsc_sun", "box_filter", "pool_tiles", "floor_flux", "etendue_limit", "N_WATER", "SUN_RADIUS_DEG",
           "HALO_RADIUS_DEG", "HALO_LEVEL", "WATER_SIGMA", "GSC_NO_SUN", "METHODS", "TWIN_SURFACE",
           "AREAS", "GRAVITY", "MAX_WAVES", "MESH_OFFSET", "FLOOR_MAP", "check_light", "patch_bilinear"]
