"""Multiple-refraction ladder: single, Wyman, Oliveira & Brauwers (4 to 64 steps), Davis & Wyman
(k TIR bounces), layered (Umenhoffer, Patow & Szirmay-Kalos 2007: K peeled layers, every interface
marched in image space), traced (depth 2 to 8; depth 4 with path-weight pruning 0.02, 0.1 and 0.2), against
the traced reference at depth 16.

Slide "Multiple Refractions"; PHYSICS.md section 6, ladder. The object is a glass torus seen from
above: not convex, so a ray can leave and re-enter it, and its tube traps light by total internal
reflection, which is what separates the rungs. The environment is evaluated exactly
(``envmap="procedural"``), so each rung's error is its refraction alone; every rung shares the
tessellation with the reference.
"""
from __future__ import annotations

import numpy as np

from ..bench import Rung, ladder

REFERENCE_DEPTH = 16


def torus_scene():
    """A glass torus (n = 1.5, major 0.7, minor 0.3) tilted toward a camera above it, in the studio."""
    import trimesh

    from .. import meshes
    from ..materials import Glass
    from ..scene import Camera, Environment, Object, Scene
    tilt = trimesh.transformations.rotation_matrix(np.radians(20.0), [1.0, 0.0, 0.0])
    return Scene(camera=Camera(eye=(0.0, 1.5, 3.5), fov_y=35.0), environment=Environment.procedural("studio"),
                 objects=[Object(meshes.torus(), Glass(ior=1.5), transform=tilt)])


@ladder("refraction", title="Multiple refractions: the refraction modes against the tracer", order=60)
def build(width, height, quick, scene=None):
    """Reference: traced to depth 16; rungs: every refraction mode. ``scene``: another scene to
    measure (default: the glass torus), e.g. ``glfx bench refraction --scene knot``, or
    ``--scene sphere_capsule`` for two glass objects, one seen through the other (issue 13's goal:
    the best real-time rung at SSIM >= 0.95 in a tenth of the traced mode's time, 320x240)."""
    from ..renderer import render
    scene = torus_scene() if scene is None else scene
    base = {"envmap": "procedural"}
    reference = render(scene, width, height, refraction="traced", trace_depth=REFERENCE_DEPTH, **base)
    steps = (4, 64) if quick else (4, 8, 16, 32, 64)
    bounces = (2,) if quick else (0, 1, 2, 4)
    depths = (4,) if quick else (2, 4, 8)
    note = f"reference: traced, depth {REFERENCE_DEPTH}"
    rungs = [Rung("single interface", scene, {**base, "refraction": "single"}, note=note),
             Rung("Wyman 2005", scene, {**base, "refraction": "wyman"}, note=note)]
    rungs += [Rung(f"Oliveira & Brauwers, {n} steps", scene,
                   {**base, "refraction": "two-interface", "march_steps": n}, note=note) for n in steps]
    rungs += [Rung(f"Davis & Wyman, k = {k}", scene,
                   {**base, "refraction": "davis-wyman", "tir_bounces": k}, note=note) for k in bounces]
    layered = ((8, 2.0, 8),) if quick else ((2, 8.0, 2), (4, 8.0, 4), (4, 4.0, 4), (4, 4.0, 8), (8, 2.0, 8), (8, 1.0, 8))
    rungs += [Rung(f"layered (Umenhoffer et al.), {k} layers, {px:g} px steps"
                   + (f", {d} interfaces" if d != 8 else ""), scene,
                   {**base, "refraction": "layered", "layered_layers": k, "layered_pixels": px, "layered_depth": d},
                   note=note)
              for k, px, d in layered]
    rungs += [Rung(f"traced, depth {d}", scene, {**base, "refraction": "traced", "trace_depth": d}, note=note)
              for d in depths]
    rungs += [Rung(f"traced, depth 4, pruned {p}", scene,       # error <= trace_prune * max radiance
                   {**base, "refraction": "traced", "trace_depth": 4, "trace_prune": p}, note=note)
              for p in ((0.2,) if quick else (0.02, 0.1, 0.2))]
    if not quick:       # the reference's own cost, to set beside a peer's
        rungs.append(Rung(f"traced, depth {REFERENCE_DEPTH}", scene,
                          {**base, "refraction": "traced", "trace_depth": REFERENCE_DEPTH}, note=note, reference=True))
    return reference, rungs
