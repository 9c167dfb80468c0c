"""Render a glfx scene with Mitsuba 3, in a child process: :func:`render` and :func:`sweep`.

The scene goes to :mod:`glfx.peers.worker` as a pickle, with the environment baked here once
(Mitsuba's texel directions, :func:`glfx.peers.convert.bake_environment`) and cached on disk,
so a later run does not bake it again. Nothing here imports Mitsuba.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import pickle
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .convert import ENV_HEIGHT, bake_environment, texel_directions
from .install import PIP_HINT, PeerUnavailable, cache_dir, child_env, find_libllvm, MIN_LLVM, VARIANT

PIXEL_MODES = ("centre", "box")
LIGHTING = ("auto", "all", "lights")


@dataclass
class MitsubaRun:
    """What one worker process returned.

    Attributes
    ----------
    images : (N, H, W, 3) float32
        Linear radiance, one image per requested render, row 0 at the top.
    ms : (N,) float64
        Wall time of each render (sampling and read-back; after the warm-up), milliseconds.
    spp, seeds : list of int
    load_ms, compile_ms : float
        Scene conversion and loading; the warm-up render that compiles the kernels.
    coverage : (H, W) float32
        1 where the pixel-centre ray hits an object.
    channels : int
        Mitsuba renders per image (3 for dispersive glass: one per channel's index).
    versions : list of str
        Mitsuba, drjit, the libLLVM used.
    """
    images: np.ndarray
    ms: np.ndarray
    spp: list
    seeds: list
    load_ms: float = 0.0
    compile_ms: float = 0.0
    coverage: np.ndarray = None
    channels: int = 1
    versions: list = field(default_factory=list)


def check_available():
    """Raise :class:`PeerUnavailable` saying what is missing, without starting Mitsuba."""
    if importlib.util.find_spec("mitsuba") is None:
        raise PeerUnavailable(f"the Mitsuba 3 peer is not available: Mitsuba is not installed in this Python "
                              f"({sys.executable}).\n  Install it: {PIP_HINT}\n  then: glfx peers setup")
    lib, _ = find_libllvm()
    if lib is None:
        raise PeerUnavailable(f"the Mitsuba 3 peer is not available: its {VARIANT} variant needs libLLVM >= {MIN_LLVM} "
                              "and none was found.\n  Get one: glfx peers setup   (downloads Debian's libllvm19 "
                              f"into {cache_dir() / 'llvm'})\n  or set DRJIT_LIBLLVM_PATH to a libLLVM.so >= {MIN_LLVM}")
    return lib


# ----------------------------------------------------------------------------- environment cache

def _env_key(env, camera) -> str:
    h = hashlib.sha1(f"{env.kind}:{env.name}".encode())
    if env.data is not None:
        h.update(np.ascontiguousarray(env.data).tobytes())
    if env.kind == "sphere":
        h.update(np.asarray(camera.view_matrix(), np.float64).tobytes())
    return h.hexdigest()[:16]


def _gl_evaluate(name):
    """GPU evaluation of procedural environment ``name`` (its GLSL twin), checked against float64."""
    from .. import envmaps, glsl

    def fn(d):
        return glsl.evaluate(f"env_{name}", d=np.asarray(d, np.float32)).astype(np.float64)
    probe = texel_directions(64).reshape(-1, 3)
    exact = envmaps.PROCEDURAL_FUNCS[name](probe)
    if np.max(np.abs(fn(probe) - exact) / np.maximum(1.0, exact)) > 1e-3:    # float32: ~1e-4 at steep edges
        raise ValueError("the GLSL environment differs from its float64 twin")
    return fn


def environment_file(env, camera, height: int = ENV_HEIGHT, progress=None) -> Path:
    """Path of the environment baked for Mitsuba (``.npy``, cached in ``<cache>/peers/env``)."""
    path = cache_dir() / "peers" / "env" / f"{_env_key(env, camera)}-{int(height)}.npy"
    if path.exists():
        return path
    t0 = time.perf_counter()
    fn = None
    if env.kind == "procedural":
        try:
            fn = _gl_evaluate(env.name)          # ~20x faster than numpy; falls back without GL
        except Exception:
            fn = None
    img = bake_environment(env, height, camera, evaluate=fn)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp.npy")
    np.save(tmp, img)
    os.replace(tmp, path)
    if progress:
        progress(f"[peers] baked the {env.name or env.kind} environment for Mitsuba, {height}x{2 * height}, "
                 f"in {time.perf_counter() - t0:.1f} s: {path}")
    return path


# ----------------------------------------------------------------------------- runs

def _lighting(scene, lighting):
    if lighting not in LIGHTING:
        raise ValueError(f"lighting must be one of {LIGHTING}; got {lighting!r}")
    if lighting != "auto":
        return lighting
    from ..translucent import Translucent
    objs = scene.objects
    return "lights" if objs and scene.lights and all(isinstance(o.material, Translucent) for o in objs) else "all"


def sweep(scene, width: int, height: int, spp, seeds=None, *, pixel: str = "centre", lighting: str = "auto",
          env_height: int = ENV_HEIGHT, max_depth=None, warmup: bool = True, progress=None,
          timeout: float | None = None, time_limit_s: float | None = None) -> MitsubaRun:
    """Render ``scene`` with Mitsuba once per entry of ``spp`` in one child process.

    Parameters
    ----------
    scene : glfx.Scene
    width, height : int
        Pixels.
    spp : int or sequence of int
        Samples per pixel of each render, >= 1.
    seeds : sequence of int, optional
        One per render (default 1, 2, ...); renders with different seeds are independent.
    pixel : {"centre", "box"}, default "centre"
        Every sample at the pixel centre (glfx's camera ray), or Mitsuba's ``mi.render`` with a
        box pixel filter (see :mod:`glfx.peers.worker`).
    lighting : {"auto", "all", "lights"}, default "auto"
        ``"lights"``: only the scene's lights illuminate the objects and the environment is
        seen as the background only (glfx's ``Translucent`` shading); ``"auto"`` chooses it for
        scenes of translucent objects with lights.
    env_height : int, default 3072
        Rows of the environment map baked for Mitsuba.
    max_depth : int, optional
        Mitsuba's longest path (see :func:`glfx.peers.convert.to_mitsuba`).
    warmup : bool, default True
        Render 1 spp first (kernel compilation), untimed.
    progress : callable, optional
        Called with progress lines (e.g. ``print``); the worker's lines go to stderr.
    timeout : float, optional
        Seconds before the child process is stopped.
    time_limit_s : float, optional
        Once a render took longer than this, the later ones are skipped (``spp`` should then
        increase): fewer images come back than were asked for.

    Returns
    -------
    MitsubaRun
    """
    spp = [int(spp)] if np.isscalar(spp) else [int(s) for s in spp]
    if not spp or min(spp) < 1:
        raise ValueError(f"spp must be >= 1; got {spp}")
    seeds = list(range(1, len(spp) + 1)) if seeds is None else [int(s) for s in seeds]
    if len(seeds) != len(spp):
        raise ValueError(f"need one seed per render: {len(spp)} spp values, {len(seeds)} seeds")
    if pixel not in PIXEL_MODES:
        raise ValueError(f"pixel must be one of {PIXEL_MODES}; got {pixel!r}")
    light = _lighting(scene, lighting)
    if light == "lights" and pixel != "centre":
        raise ValueError("lighting='lights' puts the background back at pixel centres: use pixel='centre'")
    lib = check_available()
    env_path = environment_file(scene.environment, scene.camera, env_height, progress) if light == "all" else None
    job = {"scene": scene, "width": int(width), "height": int(height), "env_map": str(env_path) if env_path else None,
           "lighting": light, "max_depth": max_depth, "pixel": pixel, "warmup": warmup,
           "renders": [{"spp": s, "seed": k} for s, k in zip(spp, seeds)], "progress": progress is not None,
           "time_limit_ms": None if time_limit_s is None else 1e3 * float(time_limit_s)}
    with tempfile.TemporaryDirectory(prefix="glfx-peers-") as tmp:
        jp, op = Path(tmp) / "job.pkl", Path(tmp) / "out.npz"
        with open(jp, "wb") as f:
            pickle.dump(job, f)
        try:
            r = subprocess.run([sys.executable, "-m", "glfx.peers.worker", str(jp), str(op)], env=child_env(lib),
                               stdout=subprocess.PIPE, stderr=None if progress else subprocess.PIPE, text=True,
                               timeout=timeout)
        except subprocess.TimeoutExpired:
            raise RuntimeError(f"Mitsuba did not finish {spp} spp at {width}x{height} in {timeout} s") from None
        if r.returncode != 0 or not op.exists():
            tail = "\n".join((r.stderr or "").strip().splitlines()[-8:])
            why = (f" (killed by signal {-r.returncode}: drjit aborts this way with libLLVM < {MIN_LLVM}, "
                   f"or the machine ran out of memory)" if r.returncode < 0 else "")
            raise RuntimeError(f"the Mitsuba worker failed with exit status {r.returncode}{why}; libLLVM {lib}\n{tail}")
        out = dict(np.load(op, allow_pickle=False))
    images = out["images"].astype(np.float32)
    cov = out["coverage"]
    spp, seeds = spp[:len(images)], seeds[:len(images)]
    if light == "lights":
        from ..envmaps import evaluate
        bg = evaluate(scene.environment, scene.camera.rays(width, height),
                      view=scene.camera.view_matrix()).astype(np.float32)
        images = images + (1.0 - cov)[None, ..., None] * bg[None]
    return MitsubaRun(images=images, ms=out["ms"], spp=spp, seeds=seeds, load_ms=float(out["load_ms"]),
                      compile_ms=float(out["compile_ms"]), coverage=cov, channels=int(out["channels"]),
                      versions=[str(v) for v in out["versions"]])


def render(scene, width: int = 320, height: int = 240, spp: int = 64, seed: int = 1, **kwargs) -> np.ndarray:
    """One Mitsuba render of a glfx scene: (H, W, 3) float32 linear, row 0 at the top.

    Parameters are those of :func:`sweep` (``pixel``, ``lighting``, ``env_height``,
    ``max_depth``); ``spp`` samples per pixel, ``seed`` its random sequence.
    """
    return sweep(scene, width, height, [spp], [seed], warmup=False, **kwargs).images[0]
