"""Fresnel and shading-rate ladder, and the float64 twin of the single-interface glass shader.

Rungs (slides "Fresnel Reflectance" and "Refraction Shader"; PHYSICS.md section 3, ladder):
Schlick or exact Fresnel, shaded per vertex (the slide's shader: vectors and weights
interpolated) or per fragment. The reference is :func:`sphere_shader_twin`, the same shader
evaluated in float64 on an analytic sphere with the exact environment, so each rung's error is
its approximation (Fresnel formula, interpolation, tessellation), not the environment map's.
"""
from __future__ import annotations

import numpy as np

from .. import envmap, optics
from ..bench import Rung, ladder
from ..materials import Glass

FRESNEL_TWINS = {"exact": optics.fresnel_exact, "schlick": optics.fresnel_schlick}


def _sphere_hits(camera, width, height, centre, radius):
    """Pixel rays, their first sphere hit, outward normal there and whether the eye is inside."""
    d = camera.rays(width, height)
    o = np.asarray(camera.eye, np.float64) - np.asarray(centre, np.float64)
    b = d @ o
    c = float(o @ o) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.maximum(disc, 0.0))
    inside = c < 0.0
    t = -b + root if inside else -b - root
    hit = (disc >= 0.0) & (t > 0.0)
    P = o + t[..., None] * d
    return d, hit, P / radius, inside


def sphere_shader_twin(camera, width, height, environment, ior=1.5, weights=None, fresnel="exact",
                       centre=(0.0, 0.0, 0.0), radius=1.0, ior_outside=1.0):
    """Float64 twin of ``surface/glass.glsl`` with ``REFRACTION_SINGLE`` on an analytic sphere.

    Per pixel: ``sum_k w_k (R_k env(reflect(I, N)) + (1 - R_k) env(refract(I, N, eta_k)))`` with
    total internal reflection giving ``R_k = 1``; rays that miss see ``env(I)``. A camera inside
    the sphere sees its inside (leaving the glass: the normal is flipped and eta inverted).

    Parameters
    ----------
    camera : glfx.Camera
    width, height : int
        Image size in pixels, >= 1.
    environment : glfx.Environment
        Evaluated exactly (procedural) or by its level-0 bilinear twin (maps).
    ior : float or array_like (K,), default 1.5
        Absolute index of the glass per dispersion sample, > 0.
    weights : array_like (K, 3), optional
        RGB weight of each sample (columns summing to 1); default all ones for one sample.
    fresnel : {"exact", "schlick"}, default "exact"
    centre : (3,) float, default origin
        Sphere centre, world units.
    radius : float, default 1.0
        World units, > 0.
    ior_outside : float, default 1.0
        Index of the surrounding medium, > 0.

    Returns
    -------
    ndarray (H, W, 3) float32, linear RGB, row 0 at the top.
    """
    if fresnel not in FRESNEL_TWINS:
        raise ValueError(f"fresnel must be one of {', '.join(FRESNEL_TWINS)}; got {fresnel!r}")
    if not radius > 0:
        raise ValueError(f"radius must be > 0; got {radius!r}")
    iors = np.atleast_1d(np.asarray(ior, np.float64))
    w = np.ones((1, 3)) if weights is None else np.asarray(weights, np.float64).reshape(-1, 3)
    if len(w) != len(iors):
        raise ValueError(f"{len(iors)} indices but {len(w)} weight rows")
    d, hit, n_out, inside = _sphere_hits(camera, width, height, centre, radius)
    I, N = d[hit], (-n_out if inside else n_out)[hit]
    ci = np.clip(-np.sum(N * I, -1), 0.0, 1.0)
    env = envmap.evaluate
    refl = env(environment, optics.reflect(I, N))
    color = np.zeros_like(I)
    for n_k, w_k in zip(iors, w):
        n1, n2 = (n_k, ior_outside) if inside else (ior_outside, n_k)
        t = optics.refract(I, N, np.full(len(I), n1 / n2))
        total_internal_reflection = ~np.any(t != 0.0, axis=-1)
        R = np.where(total_internal_reflection, 1.0, FRESNEL_TWINS[fresnel](ci, n1, n2))
        trans = env(environment, np.where(total_internal_reflection[:, None], I, t))
        color += w_k * (R[:, None] * refl + (1.0 - R[:, None]) * trans)
    out = env(environment, d)
    out[hit] = color
    return out.astype(np.float32)


def sphere_scene(material, subdivisions=6, environment="studio"):
    """The ladders' scene: a unit glass sphere at the origin seen from (0, 0, 4), fov 40 degrees."""
    from ..scenes import glass_sphere
    return glass_sphere(material, subdivisions=subdivisions, environment=environment)


@ladder("fresnel", title="Fresnel: Schlick against exact (glass sphere)", order=30)
def build(width, height, quick):
    fine, coarse = sphere_scene(Glass(ior=1.5)), sphere_scene(Glass(ior=1.5), subdivisions=3)
    reference = sphere_shader_twin(fine.camera, width, height, fine.environment, 1.5, fresnel="exact")
    note = "reference: float64 twin, exact Fresnel, analytic sphere"
    rates = ("fragment",) if quick else ("vertex", "fragment")
    rungs = [Rung(f"{fr}, per {rate}", fine, {"envmap": "procedural", "fresnel": fr, "shading": rate}, note=note)
             for rate in rates for fr in ("schlick", "exact")]
    if not quick:   # the slide's per-vertex shader needs a fine mesh; per fragment only the outline suffers
        rungs += [Rung(f"exact, per {rate}, coarse mesh (642 vertices)", coarse,
                       {"envmap": "procedural", "shading": rate}, note=note) for rate in ("vertex", "fragment")]
    return reference, rungs
