"""The Mitsuba side, run as ``python -m glfx.peers.worker JOB FOLDER`` in its own process.

Mitsuba (drjit's LLVM backend, its thread pool, its kernel cache) never enters glfx's process,
and so never meets glfx's EGL context. The parent (:class:`glfx.peers.mitsuba.Session`) writes
``JOB``, a pickle of ``{"scene", "width", "height", "env_map" (path of a baked .npy or None),
"lighting", "lights", "max_depth", "pixel", "warmup"}``; this process converts the scene once
(:func:`glfx.peers.convert.to_mitsuba`, once per colour channel for dispersive glass), then
renders on request (:func:`serve`), so the parent can interleave Mitsuba's renders with glfx's
frames and both are timed under the same load.

Pixel sampling (``pixel``):

* ``"centre"`` (default): every sample of pixel (i, j) starts at the film position
  ``((j + 0.5)/W, (i + 0.5)/H)``, glfx's pixel-centre ray, and goes through Mitsuba's own
  ``sensor.sample_ray`` and ``integrator.sample`` (the path tracer's random choices are all
  that vary), so the image converges to glfx's one-ray-per-pixel-centre reference with no
  anti-aliasing difference at silhouettes.
* ``"box"``: Mitsuba's own ``mi.render`` with the film's box filter: each pixel converges to
  the mean over its square.

Only the sampling and the read-back are timed (``ms``); loading the scene and the first
kernel compilation (a warm-up render) are reported apart, as glfx's bench times frames after
its warm-up.
"""
from __future__ import annotations

import os
import pickle
import sys
import time

import numpy as np

LANES = 1 << 22
"""Most samples (rays) in flight per pass of the pixel-centre renderer."""


def _seed(seed: int, k: int) -> int:
    return (int(seed) * 0x9E3779B1 + 0x632BE5AB * (k + 1)) & 0xFFFFFFFF


def _centre_pass(mi, dr, scene, width, height, n, seed):
    """Mean radiance of ``n`` samples at every pixel centre: (H*W, 3) float64."""
    sensor, integrator = scene.sensors()[0], scene.integrator()
    lanes = width * height * n
    sampler = sensor.sampler().clone()
    sampler.seed(dr.opaque(mi.UInt32, seed), lanes)
    n_o = dr.opaque(mi.UInt32, n)
    idx = dr.arange(mi.UInt32, lanes)
    pix = idx // n_o
    x, y = pix % width, pix // width
    pos = mi.Point2f((mi.Float(x) + 0.5) / width, (mi.Float(y) + 0.5) / height)
    ray, weight = sensor.sample_ray(0.0, sampler.next_1d(), pos, mi.Point2f(0.5, 0.5))
    L, _, _ = integrator.sample(scene, sampler, ray, None)
    L = mi.Color3f(L) * weight
    dr.eval(L)                  # one kernel for the paths; summed in a second (fused, it is 3x slower)
    total = dr.block_sum(L, n)
    return np.stack([np.array(total[c], np.float64) for c in range(3)], -1) / n


def render_centres(mi, dr, scene, width, height, spp, seed, lanes=LANES):
    """``spp`` samples per pixel centre, in passes of at most ``lanes`` rays: (H, W, 3) float32."""
    per = max(1, min(int(spp), lanes // (width * height)))
    acc = np.zeros((width * height, 3))
    done, k = 0, 0
    while done < spp:
        n = min(per, spp - done)
        acc += _centre_pass(mi, dr, scene, width, height, n, _seed(seed, k)) * n
        done += n
        k += 1
    return (acc / spp).reshape(height, width, 3).astype(np.float32)


def render_box(mi, scene, spp, seed):
    """Mitsuba's own ``mi.render`` (box pixel filter): (H, W, 3) float32."""
    return np.array(mi.render(scene, spp=int(spp), seed=int(seed)), np.float32)[..., :3]


def coverage(mi, dr, scene, width, height):
    """1 where the pixel-centre camera ray hits an object, else 0: (H, W) float32."""
    sensor = scene.sensors()[0]
    idx = dr.arange(mi.UInt32, width * height)
    x, y = idx % width, idx // width
    pos = mi.Point2f((mi.Float(x) + 0.5) / width, (mi.Float(y) + 0.5) / height)
    ray, _ = sensor.sample_ray(0.0, 0.5, pos, mi.Point2f(0.5, 0.5))
    hit = scene.ray_intersect(ray).is_valid()
    return np.array(hit, np.float32).reshape(height, width)


def serve(job: dict, folder: str, stdin=sys.stdin, stdout=sys.stdout) -> int:
    """Load the job's scene, warm up, then render on request until told to stop.

    Protocol (one JSON object per line, answers prefixed ``GLFX ``): after loading this
    process writes ``folder/info.npz`` and answers ``{"ready": ...}``; then each request
    ``{"spp": n, "seed": s, "out": path}`` is rendered into ``path`` (``.npy``) and answered
    ``{"ms": wall time}``; ``{"quit": true}`` or the end of the input stops it.
    """
    import json

    import drjit as dr
    import mitsuba as mi

    from .convert import dispersive, environment_dict, light_model, sun_discs, to_mitsuba
    from .install import VARIANT
    mi.set_variant(VARIANT)
    scene, w, h = job["scene"], int(job["width"]), int(job["height"])
    lighting = job.get("lighting", "all")
    channels = (0, 1, 2) if dispersive(scene) else (None,)
    t0 = time.perf_counter()
    env = None                                  # one envmap, shared by the per-channel scenes
    if job.get("env_map"):
        env = mi.load_dict(environment_dict(np.load(job["env_map"], mmap_mode="r")))
    lights = job.get("lights", "auto")
    if lights == "auto":
        lights = light_model(scene, lighting)
    if env is None and lights == "disc":
        env = mi.load_dict(environment_dict(sun_discs(scene.lights)))
    scenes = [mi.load_dict(to_mitsuba(scene, w, h, environment=env, channel=c, lighting=lighting, lights=lights,
                                      max_depth=job.get("max_depth"))) for c in channels]
    load_ms = (time.perf_counter() - t0) * 1e3
    pixel = job.get("pixel", "centre")

    def render(spp, seed):
        parts = []
        for c, sc in zip(channels, scenes):
            img = render_centres(mi, dr, sc, w, h, spp, seed) if pixel == "centre" else render_box(mi, sc, spp, seed)
            parts.append(img if c is None else img[..., c])
        return parts[0] if channels == (None,) else np.stack(parts, -1)

    compile_ms = 0.0
    if job.get("warmup", True):
        t0 = time.perf_counter()
        render(1, 0xFFFF)
        compile_ms = (time.perf_counter() - t0) * 1e3
    np.savez(os.path.join(folder, "info.npz"), coverage=coverage(mi, dr, scenes[0], w, h), load_ms=load_ms,
             compile_ms=compile_ms, channels=len(channels),
             versions=np.asarray([mi.__version__, dr.__version__, os.environ.get("DRJIT_LIBLLVM_PATH", "")]))

    def answer(obj):
        stdout.write("GLFX " + json.dumps(obj) + "\n")
        stdout.flush()
    answer({"ready": True})
    for line in stdin:
        req = json.loads(line)
        if req.get("quit"):
            break
        t0 = time.perf_counter()
        img = render(int(req["spp"]), int(req["seed"]))
        ms = (time.perf_counter() - t0) * 1e3
        np.save(req["out"], img)
        answer({"ms": ms})
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print("usage: python -m glfx.peers.worker JOB.pkl FOLDER   (requests on stdin)", file=sys.stderr)
        return 2
    with open(argv[0], "rb") as f:
        job = pickle.load(f)     # written by glfx.peers.mitsuba in the parent process, never by a user
    return serve(job, argv[1])


if __name__ == "__main__":
    sys.exit(main())
