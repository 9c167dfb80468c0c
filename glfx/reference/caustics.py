"""The float64 photon histogram: the caustics ladder's reference (slides "Caustics", "Water Caustics";
PHYSICS.md section 7).

M x M jittered photons per patch side (over the region whose light can reach the patch) are
refracted through the analytic water surface, attenuated (Fresnel, Beer-Lambert) and binned on
the floor; the irradiance is the binned flux over the bin area. Monte Carlo noise falls as
1 / sqrt(photons per bin). Nothing here touches OpenGL: ``caustics="photons"`` uploads the result
(glfx/passes/caustics.py), and the facade :class:`glfx.caustics.WaterCaustics` reads it back.
"""
from __future__ import annotations

import numpy as np

from ..caustics import caustic_weight, refract_to_floor, water_normal_from_gradient, wave_state


def photon_histogram(pool, width: int, height: int, photons: int = 0, seed: int = 0) -> np.ndarray:
    """Caustic irradiance on ``pool``'s floor patch by float64 photon tracing.

    Parameters
    ----------
    pool : glfx.caustics.Pool
        The surface, the floor, the light and the water.
    width, height : int
        Bins across the patch (x) and along it (z); row 0 at z_min.
    photons : int, default 0
        Photons per patch side (M, so about M^2 rays over the patch); 0: 8 per bin side.
    seed : int, default 0
        The jitter's random seed (the result is deterministic for a seed).

    Returns
    -------
    ndarray (H, W, 3) float64, linear irradiance in the units of the light's colour.
    """
    M = int(photons) or 8 * max(width, height)
    sx, sz, side, cells = pool.source_region(M)
    h = side / cells
    x_min, z_min, L = pool.patch
    ld = np.asarray(pool.light_dir)
    acc = np.zeros((3, height * width))
    rng = np.random.default_rng(seed)
    rows = max(1, (1 << 18) // cells)
    for i0 in range(0, cells, rows):
        i = np.arange(i0, min(cells, i0 + rows))[:, None]
        j = np.arange(cells)[None, :]
        x = (sx + (j + rng.random((len(i), cells))) * h).ravel()
        z = (sz + (i + rng.random((len(i), cells))) * h).ravel()
        y, gx, gz = wave_state(x, z, pool.time, pool.surface.waves)
        N = water_normal_from_gradient(gx, gz)
        S = np.stack([x, y, z], axis=-1)
        X = refract_to_floor(S, N, ld, 1.0 / pool.ior, -pool.depth)
        w = caustic_weight(ld, N, pool.ior, np.asarray(pool.sigma), np.linalg.norm(X - S, axis=-1))
        col = np.floor((X[:, 0] - x_min) / L * width).astype(np.int64)
        row = np.floor((X[:, 2] - z_min) / L * height).astype(np.int64)
        keep = (col >= 0) & (col < width) & (row >= 0) & (row < height)
        idx = row[keep] * width + col[keep]
        for c in range(3):
            acc[c] += np.bincount(idx, weights=w[keep, c], minlength=height * width)
    scale = np.asarray(pool.light_color)[:, None] * (h * h) / (L * L / (width * height))
    return (acc * scale).T.reshape(height, width, 3)
