"""Render a glfx scene with Mitsuba 3, in a child process: :class:`Session`, :func:`sweep`, :func:`render`.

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
from .install import MIN_LLVM, PIP_HINT, VARIANT, PeerUnavailable, cache_dir, cache_dirs, child_env, find_libllvm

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
    from .. import envmap as envmaps, glsl

    def fn(d):
        return glsl.evaluate(f"env_{name}", d=np.asarray(d, np.float32)).astype(np.float64)
    probe = texel_directions(64).reshape(-1, 3)
    exact = envmaps.PROCEDURAL_FUNCS[name](probe)
    if np.max(np.abs(fn(probe) - exact) / np.maximum(1.0, exact)) > 1e-3:    # float32: ~1e-4 at steep edges
        raise ValueError("the GLSL environment differs from its float64 twin")
    return fn


def environment_file(env, camera, height: int = ENV_HEIGHT, progress=None) -> Path:
    """Path of the environment baked for Mitsuba (``.npy``, cached in ``<cache>/peers/env``)."""
    name = f"{_env_key(env, camera)}-{int(height)}.npy"
    for d in cache_dirs():
        if (d / "peers" / "env" / name).exists():
            return d / "peers" / "env" / name
    path = cache_dir() / "peers" / "env" / name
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
    from ..materials import Translucent
    objs = scene.objects
    return "lights" if objs and scene.lights and all(isinstance(o.material, Translucent) for o in objs) else "all"


class Session:
    """A Mitsuba worker process holding one scene, rendering on request.

    ``with Session(scene, 320, 240) as s: img, ms = s.render(64, seed=1)``. The scene is
    converted and loaded once (``load_ms``) and the kernels compiled by a 1-spp warm-up
    (``compile_ms``); each :meth:`render` is then timed by the worker around the sampling and
    the read-back only. Between renders the parent may time other work (glfx's frames), so
    both are measured under the same load. Parameters as in :func:`sweep`.
    """

    def __init__(self, scene, width: int, height: int, *, pixel: str = "centre", lighting: str = "auto",
                 lights: str = "auto", env_height: int = ENV_HEIGHT, max_depth=None, warmup: bool = True,
                 progress=None):
        if pixel not in PIXEL_MODES:
            raise ValueError(f"pixel must be one of {PIXEL_MODES}; got {pixel!r}")
        self.light = _lighting(scene, lighting)
        if self.light == "lights" and pixel != "centre":
            raise ValueError("lighting='lights' puts the background back at pixel centres: use pixel='centre'")
        self.lib = check_available()
        self.scene, self.width, self.height = scene, int(width), int(height)
        self.progress = progress
        env_path = environment_file(scene.environment, scene.camera, env_height, progress) if self.light == "all" else None
        self._tmp = tempfile.TemporaryDirectory(prefix="glfx-peers-")
        self.folder = Path(self._tmp.name)
        job = {"scene": scene, "width": self.width, "height": self.height,
               "env_map": str(env_path) if env_path else None, "lighting": self.light, "lights": lights,
               "max_depth": max_depth,
               "pixel": pixel, "warmup": warmup}
        with open(self.folder / "job.pkl", "wb") as f:
            pickle.dump(job, f)
        self._err = open(self.folder / "stderr.txt", "w+")
        self._count = 0
        self.proc = subprocess.Popen([sys.executable, "-m", "glfx.peers.worker", str(self.folder / "job.pkl"),
                                      str(self.folder)], env=child_env(self.lib), stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=self._err, text=True, bufsize=1)
        self._answer()                                      # {"ready": true}
        info = dict(np.load(self.folder / "info.npz", allow_pickle=False))
        self.coverage = info["coverage"]
        self.load_ms, self.compile_ms = float(info["load_ms"]), float(info["compile_ms"])
        self.channels = int(info["channels"])
        self.versions = [str(v) for v in info["versions"]]
        self._background = None
        if self.light == "lights":
            from ..envmap import evaluate
            bg = evaluate(scene.environment, scene.camera.rays(self.width, self.height),
                          view=scene.camera.view_matrix()).astype(np.float32)
            self._background = (1.0 - self.coverage)[..., None] * bg    # the environment, where no object is

    def _answer(self) -> dict:
        import json
        while True:
            line = self.proc.stdout.readline()
            if not line:
                self._failed()
            if line.startswith("GLFX "):
                return json.loads(line[5:])

    def _failed(self):
        rc = self.proc.wait()
        self._err.seek(0)
        tail = "\n".join(self._err.read().strip().splitlines()[-8:])
        why = (f" (killed by signal {-rc}: drjit aborts this way with libLLVM < {MIN_LLVM}, "
               "or the machine ran out of memory)" if rc < 0 else "")
        self.close()
        raise RuntimeError(f"the Mitsuba worker failed with exit status {rc}{why}; libLLVM {self.lib}\n{tail}")

    def render(self, spp: int, seed: int = 1):
        """``(image, ms)``: ``spp`` samples per pixel with random sequence ``seed``; (H, W, 3)
        float32 linear radiance and the worker's wall time in milliseconds."""
        import json
        if int(spp) < 1:
            raise ValueError(f"spp must be >= 1; got {spp}")
        out = self.folder / f"{self._count}.npy"
        self._count += 1
        try:
            self.proc.stdin.write(json.dumps({"spp": int(spp), "seed": int(seed), "out": str(out)}) + "\n")
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError):
            self._failed()
        ms = float(self._answer()["ms"])
        img = np.load(out)
        out.unlink()
        if self._background is not None:
            img = img * self.coverage[..., None] + self._background
        if self.progress:
            self.progress(f"[peers] Mitsuba {spp} spp (seed {seed}): {ms:.0f} ms")
        return img, ms

    def close(self):
        if getattr(self, "proc", None) is not None and self.proc.poll() is None:
            try:
                self.proc.stdin.write('{"quit": true}\n')
                self.proc.stdin.close()
                self.proc.wait(timeout=30)
            except (BrokenPipeError, OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        if getattr(self, "_err", None) is not None and not self._err.closed:
            self._err.close()
        if getattr(self, "_tmp", None) is not None:
            self._tmp.cleanup()
            self._tmp = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def sweep(scene, width: int, height: int, spp, seeds=None, *, pixel: str = "centre", lighting: str = "auto",
          lights: str = "auto", env_height: int = ENV_HEIGHT, max_depth=None, warmup: bool = True, progress=None,
          time_limit_s: float | None = None) -> MitsubaRun:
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
    lights : {"auto", "directional", "disc"}, default "auto"
        How a ``Light`` becomes a Mitsuba emitter (:func:`glfx.peers.convert.to_mitsuba`).
    env_height : int, default 3072
        Rows of the environment map baked for Mitsuba.
    max_depth : int, optional
        Mitsuba's longest path (see :func:`glfx.peers.convert.to_mitsuba`).
    warmup : bool, default True
        Render 1 spp first (kernel compilation), untimed.
    progress : callable, optional
        Called with progress lines (e.g. ``print``).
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
    images, ms = [], []
    with Session(scene, width, height, pixel=pixel, lighting=lighting, lights=lights, env_height=env_height,
                 max_depth=max_depth, warmup=warmup, progress=progress) as s:
        for n, k in zip(spp, seeds):
            if time_limit_s is not None and ms and max(ms) > 1e3 * time_limit_s:
                break                                   # spp increase: the rest would cost more
            img, t = s.render(n, k)
            images.append(img)
            ms.append(t)
        return MitsubaRun(images=np.stack(images), ms=np.asarray(ms), spp=spp[:len(images)], seeds=seeds[:len(images)],
                          load_ms=s.load_ms, compile_ms=s.compile_ms, coverage=s.coverage, channels=s.channels,
                          versions=s.versions)


def render(scene, width: int = 320, height: int = 240, spp: int = 64, seed: int = 1, **kwargs) -> np.ndarray:
    """One Mitsuba render of a glfx scene: (H, W, 3) float32 linear, row 0 at the top.

    Parameters are those of :func:`sweep` (``pixel``, ``lighting``, ``env_height``,
    ``max_depth``); ``spp`` samples per pixel, ``seed`` its random sequence.
    """
    return sweep(scene, width, height, [spp], [seed], warmup=False, **kwargs).images[0]
