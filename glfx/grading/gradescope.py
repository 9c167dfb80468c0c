"""Gradescope: results.json, and the autograder zip that ``glfx grade --package`` builds.

results.json follows Gradescope's specification: ``score``, ``execution_time``, ``output``,
``visibility``, ``stdout_visibility`` and ``tests[]`` with ``name``, ``score``, ``max_score``,
``status`` (passed or failed), ``output``, ``output_format`` and ``visibility`` (visible, hidden,
after_due_date or after_published). It is written atomically, and a placeholder is written
before grading starts, so a valid file exists whatever happens to the grading process.

The zip holds ``setup.sh`` and ``run_autograder`` at its root, glfx's source (the package only:
hidden tests are not part of it) and ``grading/`` with the public and hidden test files and
every expected result, computed here with glfx's own chunks.
"""
from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
import zipfile
from pathlib import Path

from . import references, registry
from .grader import Sources, compile_entry

MAX_OUTPUT = 8000
SETUP_SH = """#!/usr/bin/env bash
# Gradescope runs this once when it builds the autograder image (Ubuntu, as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends python3 python3-venv python3-pip libegl1 libgl1 libegl-mesa0 \\
    libgl1-mesa-dri libglx-mesa0 libgles2
python3 -m venv /opt/glfx
/opt/glfx/bin/pip install --upgrade pip
/opt/glfx/bin/pip install /autograder/source/glfx-src
"""
RUN_AUTOGRADER = """#!/usr/bin/env bash
# Gradescope runs this for every submission; the student's files are in /autograder/submission.
cd /autograder/source
mkdir -p /autograder/results
/opt/glfx/bin/python -m glfx.grading.cli grade /autograder/submission --assignment {name} \\
    --bundle /autograder/source/grading --results /autograder/results/results.json
if [ ! -s /autograder/results/results.json ]; then
  echo '{{"score": 0, "output": "The autograder failed before writing results; tell the lecturer.", "tests": []}}' \\
    > /autograder/results/results.json
fi
"""


def _clip(text: str) -> str:
    return text if len(text) <= MAX_OUTPUT else text[:MAX_OUTPUT] + "\n... (output shortened)"


def results(report) -> dict:
    """The results.json document of a :class:`~glfx.grading.grader.Report`."""
    tests = [compile_entry(report)] + [r.gradescope() for r in report.results]
    for t in tests:
        t["output"] = _clip(t["output"])
        t["score"] = t["score"] if math.isfinite(t["score"]) else 0.0
    return {"score": report.score, "execution_time": round(report.execution_time, 2),
            "output": f"{report.assignment}: {report.score:g} / {report.max_score:g} points",
            "visibility": "visible", "stdout_visibility": "hidden", "tests": tests}


def failure(message: str, assignment: str = "") -> dict:
    """A valid results.json for a grader that could not grade at all (0 points, the reason)."""
    return {"score": 0.0, "execution_time": 0.0, "visibility": "visible", "stdout_visibility": "hidden",
            "output": _clip(f"{assignment}: the autograder could not grade this submission: {message}"),
            "tests": []}


def write(path, data: dict) -> Path:
    """Write results.json atomically (a temporary file renamed over the target)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(data, indent=1, allow_nan=False)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".results-", suffix=".json")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return path


# ----------------------------------------------------------------------------- packaging

def copy_package(dest) -> Path:
    """Copy glfx's source (links followed, caches dropped) and its pyproject into ``dest``."""
    from .registry import source_root
    root = source_root()
    if root is None:
        raise FileNotFoundError("no glfx checkout found to build the bundle from: run from a checkout, "
                                "or set GLFX_SOURCE_ROOT to one (a folder with pyproject.toml and glfx/)")
    dest = Path(dest)
    shutil.copytree(root / "glfx", dest / "glfx", symlinks=False,
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "expected", "check"))
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        if (root / name).is_file():
            shutil.copy(root / name, dest / name)
    return dest


def _write_script(path: Path, text: str):
    path.write_text(text)
    path.chmod(0o755)


def package(assignment, out_dir, sandbox, *, hidden_root=None) -> Path:
    """Build the Gradescope autograder zip of ``assignment`` in ``out_dir``; returns its path.

    Parameters
    ----------
    assignment : Assignment or str
    out_dir : path
        Where ``glfx-<name>-autograder.zip`` is written (created if needed).
    sandbox : Sandbox
        Renders the scene tests' expected images (glfx's own chunks).
    hidden_root : path, optional
        Folder of hidden tests, ``<hidden_root>/<name>/tests.toml`` (default: the checkout's).

    Raises
    ------
    FileNotFoundError
        When the hidden tests cannot be found (a checkout's ``grading/hidden/<name>/tests.toml``,
        ``$GLFX_HIDDEN_TESTS`` or ``hidden_root``).
    """
    a = registry.get(assignment) if isinstance(assignment, str) else assignment
    hidden = a.hidden_tests(hidden_root)
    if hidden is None:
        raise FileNotFoundError(f"no hidden tests for {a.name}: expected grading/hidden/{a.name}/tests.toml in a "
                                "glfx checkout (or set GLFX_HIDDEN_TESTS / --hidden-dir)")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"glfx-{a.name}-") as tmp:
        root = Path(tmp)
        copy_package(root / "glfx-src")
        g = root / "grading"
        g.mkdir()
        shutil.copy(a.public_tests, g / "public.toml")
        shutil.copy(hidden, g / "hidden.toml")
        src = Sources(g / "public.toml", g / "hidden.toml", g / "data")
        references.build(a, src.cases(), src.data, sandbox, reuse=references.cache_root() / a.name)
        (g / "assignment.txt").write_text(a.name + "\n")
        _write_script(root / "setup.sh", SETUP_SH)
        _write_script(root / "run_autograder", RUN_AUTOGRADER.format(name=a.name))
        zpath = out_dir / f"glfx-{a.name}-autograder.zip"
        with zipfile.ZipFile(zpath, "w", zipfile.ZIP_DEFLATED) as z:
            for p in sorted(root.rglob("*")):
                if p.is_file():
                    info = zipfile.ZipInfo.from_file(p, p.relative_to(root).as_posix())
                    with open(p, "rb") as f:
                        z.writestr(info, f.read(), zipfile.ZIP_DEFLATED)
    return zpath
