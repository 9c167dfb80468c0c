"""benchmarks/gpu_check.py's own logic (the whole script was run on zink over lavapipe; its report
is in the issue-14 notes): environments, image comparison and the report, on small made-up runs."""
import importlib.util
from pathlib import Path

import numpy as np

from glfx import metrics

SPEC = importlib.util.spec_from_file_location("gpu_check", Path(__file__).resolve().parent.parent / "benchmarks" / "gpu_check.py")
gpu_check = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(gpu_check)


def test_the_reference_forces_llvmpipe_and_zink_is_software():
    ref = gpu_check.reference_env({"GALLIUM_DRIVER": "zink", "PATH": "/bin"})
    assert ref["GALLIUM_DRIVER"] == "llvmpipe" and ref["LIBGL_ALWAYS_SOFTWARE"] == "1" and ref["PATH"] == "/bin"
    dev = gpu_check.device_env({"PATH": "/bin"}, {"X": "1"}, zink=True)
    assert dev["GALLIUM_DRIVER"] == "zink" and dev["LIBGL_ALWAYS_SOFTWARE"] == "1" and dev["X"] == "1"
    assert Path(dev["XDG_RUNTIME_DIR"]).is_dir()


def _side(root: Path, img, bench_img):
    (root / "tour").mkdir(parents=True)
    metrics.save_png(root / "tour" / "l__k.png", img)
    d = root / "bench" / "images" / "envmap"
    d.mkdir(parents=True)
    metrics.save_png(d / "00.png", bench_img)
    return {"tour_s": 1.0, "bench_s": 2.0,
            "tour": [{"lesson": "l", "key": "k", "file": "l__k.png", "ms": 10.0, "error": None}],
            "bench": [{"ladder": "envmap", "rung": "latlong 64", "ms": 3.0, "rel_rmse": 0.1}]}


def test_images_are_compared_and_reported_worst_first(tmp_path):
    rng = np.random.default_rng(0)
    img = rng.random((32, 32, 3)).astype(np.float32)
    other = np.clip(img + rng.normal(0, 0.3, img.shape), 0, 1).astype(np.float32)
    dev = _side(tmp_path / "dev", img, other)
    ref = _side(tmp_path / "ref", img, img)
    rows = gpu_check.compare(tmp_path / "dev", tmp_path / "ref", dev, ref)
    by = {r["name"]: r for r in rows}
    assert by["l/k"]["ssim"] == 1.0 and by["envmap/latlong 64"]["ssim"] < 0.9
    result = {"device": {"renderer": "gpu"}, "reference": {"renderer": "llvmpipe"}, "device_env": {},
              "when": "now", "seconds": 3.0, "images": rows,
              "timings": {"device": {"tour_s": 1.0, "bench_s": 2.0}, "reference": {"tour_s": 2.0, "bench_s": 2.0}},
              "suite": {"summary": "10 passed", "exit": 0, "seconds": 5.0, "failed": []}}
    md = gpu_check.report_md(result, 0.98)
    assert "**gpu**" in md and "1 below SSIM 0.98" in md and "10 passed" in md
    assert md.index("envmap/latlong 64") < md.index("figure l/k")     # worst first
