"""How ``sss="traced"`` splits its paths into draws (imported by glfx.renderer, so it imports nothing of glfx)."""
from __future__ import annotations

PATHS_PER_DRAW = 2
"""Most random-walk paths per pixel in one draw of ``sss="traced"``: llvmpipe ends a shader's loops after
65535 iterations in all (a draw of 32 paths lost a fifth of its light, one of 8 wax paths a tenth;
2 and 4 agree with 1), so more paths are more draws."""


def traced_draws(plan) -> list:
    """The draws ``sss="traced"`` accumulates: ``[(plan, paths), ...]``, or ``[]`` for other plans.

    Each draw's surface passes trace at most :data:`PATHS_PER_DRAW` paths per pixel, with seeds
    ``sss_seed * 4096 + draw`` (deterministic; frames of different ``sss_seed`` are independent), and
    the renderer averages the draws weighted by their paths.
    """
    from dataclasses import replace
    if not any("u_sss_samples" in p.params for p in plan.passes):
        return []
    total = max(p.params["u_sss_samples"] for p in plan.passes if "u_sss_samples" in p.params)
    seed = next(p.params["u_sss_seed"] for p in plan.passes if "u_sss_samples" in p.params)
    draws = []
    for k, start in enumerate(range(0, total, PATHS_PER_DRAW)):
        n = min(PATHS_PER_DRAW, total - start)
        passes = [replace(p, params={**p.params, "u_sss_samples": n, "u_sss_seed": seed * 4096 + k})
                  if "u_sss_samples" in p.params else p for p in plan.passes]
        draws.append((plan.with_passes(passes), n))
    return draws
