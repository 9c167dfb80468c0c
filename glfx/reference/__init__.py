"""Exact float64 oracles: camera rays, ray-cast thickness, the glass sphere and a glass ray tracer.

Nothing here touches OpenGL. Tests, the autograder and the benchmark ladders
compare what the GPU renders against these functions (PHYSICS.md sections 5, 6 and 11).
"""

from .rays import camera_basis, camera_rays, fresnel_exact, reflect, refract
from .sphere import (concentric_spheres, descartes_deviation, glass_sphere, sphere_exit_direction, sphere_image,
                     wyman_distance_error)
from .thickness import raycast_layers, raycast_thickness, ray_hits, sphere_chord, thickness_image
from .multiple_refraction import first_hits, trace_glass, trace_media, trace_scene

__all__ = [
    "camera_basis", "camera_rays", "fresnel_exact", "reflect", "refract",
    "concentric_spheres", "descartes_deviation", "glass_sphere", "sphere_exit_direction", "sphere_image",
    "wyman_distance_error",
    "raycast_layers", "raycast_thickness", "ray_hits", "sphere_chord", "thickness_image",
    "first_hits", "trace_glass", "trace_media", "trace_scene",
]
