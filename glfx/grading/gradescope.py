"""Gradescope: results.json, and the autograder zip that ``glfx grade --package`` builds.

results.json follows Gradescope's specification (gradescope-autograders.readthedocs.io,
"Autograder Specifications"): ``tests[]`` with ``name``, ``score``, ``max_score``, ``status``
(passed or failed), ``output``, ``output_format`` and ``visibility`` (visible, hidden,
after_due_date or after_published), and at the top ``output``, ``visibility``,
``stdout_visibility`` and ``execution_time``. It is written atomically; a placeholder is
written before grading starts and the visible tests' results before any other test runs, so
a valid file exists whatever happens to the grading process.

Nothing a student sees before the deadline depends on a hidden test. Gradescope hides a
submission's total while any of its tests is hidden ("If test cases are hidden, students will
not be able to see their total score"), so the top-level ``score`` is left out then (the tests
carry the points), and the top-level ``output``, which is always shown, states only the visible
tests' points and how many points the others carry in all. ``execution_time`` is the time up
to the end of the visible tests; the grader's own log (stdout) stays hidden.

The zip holds ``setup.sh`` and ``run_autograder`` at its root, glfx's source (the package only:
hidden tests are not part of it), ``requirements.txt`` (the exact versions of what grading
imports, taken from the environment that built the zip) and ``grading/`` with the public and
hidden test files and every expected result, computed here with glfx's own chunks. setup.sh
installs Mesa's EGL and those requirements, nothing else: glfx runs from its source folder.
"""
from __future__ import annotations

import json
import math
import os
import re
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

from . import references, registry
from .grader import Sources, compile_entry

MAX_OUTPUT = 8000
#: The distributions grading imports (the grader, its fork server, the test children); their
#: runtime requirements are added, with the versions installed where the zip is built.
GRADING_DISTRIBUTIONS = ("numpy", "moderngl", "trimesh", "scikit-image", "tomli")
#: Debian/Ubuntu packages: Python, and Mesa's EGL and llvmpipe (glfx.context.INSTALL_HINT).
APT_PACKAGES = ("python3", "python3-venv", "libegl1", "libgl1", "libegl-mesa0", "libgl1-mesa-dri", "libglx-mesa0",
                "libgles2")
SETUP_SH = """#!/usr/bin/env bash
# Gradescope runs this once when it builds the autograder image (Ubuntu, as root).
# It installs Mesa's EGL and the exact Python packages grading imports (requirements.txt, taken
# from the environment that built this zip); glfx itself runs from glfx-src (no install).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SOURCE="${{AUTOGRADER_SOURCE:-/autograder/source}}"
VENV="${{GLFX_VENV:-/opt/glfx}}"
if [ -z "${{GLFX_SKIP_APT:-}}" ]; then
  apt-get update
  apt-get install -y --no-install-recommends {apt}
fi
python3 -m venv "$VENV"
"$VENV/bin/pip" install --no-cache-dir --no-deps --only-binary=:all: -r "$SOURCE/requirements.txt" || {{
  echo "setup.sh: the pinned requirements do not install here; this zip was built with Python {python}:" \\
       "rebuild it (glfx grade --package) with the Python of the autograder image ($(python3 --version))" >&2
  exit 1
}}
"$VENV/bin/python" -c "import numpy, moderngl, trimesh, skimage"
"""
RUN_AUTOGRADER = """#!/usr/bin/env bash
# Gradescope runs this for every submission; the student's files are in /autograder/submission.
cd /autograder/source
mkdir -p /autograder/results
PYTHONPATH=/autograder/source/glfx-src /opt/glfx/bin/python -m glfx.grading.cli grade /autograder/submission \\
    --assignment {name} --bundle /autograder/source/grading --results /autograder/results/results.json
if [ ! -s /autograder/results/results.json ]; then
  echo '{{"score": 0, "output": "The autograder failed before writing results; tell the lecturer.", "tests": []}}' \\
    > /autograder/results/results.json
fi
"""


def _clip(text: str) -> str:
    return text if len(text) <= MAX_OUTPUT else text[:MAX_OUTPUT] + "\n... (output shortened)"


def results(report) -> dict:
    """The results.json document of a :class:`~glfx.grading.grader.Report`.

    The top-level ``output`` counts the visible tests' points only; with any test not visible
    the top-level ``score`` is omitted (Gradescope sums the tests, and hides that total while
    tests are hidden) and ``execution_time`` stops at the end of the visible tests."""
    tests = [compile_entry(report)] + [r.gradescope() for r in report.results]
    for t in tests:
        t["output"] = _clip(t["output"])
        t["score"] = t["score"] if math.isfinite(t["score"]) else 0.0
    shown = [r for r in report.results if r.visibility == "visible"]
    later = [r for r in report.results if r.visibility != "visible"]
    got, out_of = round(sum(r.score for r in shown), 4), round(sum(r.max_score for r in shown), 4)
    text = f"{report.assignment}: {got:g} / {out_of:g} points in the tests shown now."
    data = {"output": text, "visibility": "visible", "stdout_visibility": "hidden", "tests": tests}
    if later:
        data["output"] += (f" The other {len(later)} tests, worth {sum(r.max_score for r in later):g} points, are "
                           "shown, with your total, after the due date.")
        data["execution_time"] = round(report.visible_time, 2)
    else:
        data["score"] = report.score
        data["execution_time"] = round(report.execution_time, 2)
    return data


def student_view(data: dict, *, after_due_date: bool = False) -> dict:
    """What a student sees of a results.json document before (or after) the due date, following
    Gradescope's visibility rules: the top-level output, the tests they may see, and the total
    only when no test is hidden from them."""
    seen = ("visible", "after_due_date") if after_due_date else ("visible",)
    tests = [t for t in data.get("tests", []) if t.get("visibility", data.get("visibility", "visible")) in seen]
    view = {"output": data.get("output"), "tests": tests}
    if len(tests) == len(data.get("tests", [])):
        view["score"] = data.get("score", sum(t.get("score", 0.0) for t in tests))
    return view


def failure(message: str, assignment: str = "") -> dict:
    """A valid results.json for a grader that could not grade at all (0 points, the reason)."""
    return {"score": 0.0, "execution_time": 0.0, "visibility": "visible", "stdout_visibility": "hidden",
            "output": _clip(f"{assignment}: the autograder could not grade this submission: {message}"),
            "tests": []}


def total_score(data: dict) -> float:
    """The submission's score in a results.json document (its ``score``, else the tests' sum)."""
    return round(data["score"] if "score" in data else sum(t.get("score", 0.0) for t in data.get("tests", [])), 4)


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

def requirements_lock(distributions=GRADING_DISTRIBUTIONS) -> list:
    """``["name==version", ...]`` of ``distributions`` and everything they require at run time
    (extras and packages for other platforms left out), as installed in this environment.
    A distribution not installed here, with no requirement on this Python, is skipped."""
    import importlib.metadata as md
    try:
        from packaging.markers import default_environment
        from packaging.requirements import Requirement
    except ImportError:                                      # pragma: no cover - pip vendors it
        from pip._vendor.packaging.markers import default_environment
        from pip._vendor.packaging.requirements import Requirement
    env = {**default_environment(), "extra": ""}
    found, todo = {}, list(distributions)
    while todo:
        name = todo.pop()
        key = re.sub(r"[-_.]+", "-", name).lower()
        if key in found:
            continue
        try:
            dist = md.distribution(name)
        except md.PackageNotFoundError:
            if name in distributions and (name != "tomli" or sys.version_info < (3, 11)):
                raise RuntimeError(f"grading needs {name}, which is not installed here") from None
            continue
        found[key] = f"{dist.metadata['Name']}=={dist.version}"
        for r in dist.requires or []:
            req = Requirement(r)
            if req.marker is None or req.marker.evaluate(env):
                todo.append(req.name)
    return sorted(found.values(), key=str.lower)


def setup_script() -> str:
    """setup.sh (see :data:`SETUP_SH`)."""
    return SETUP_SH.format(apt=" ".join(APT_PACKAGES), python=".".join(map(str, sys.version_info[:2])))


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
        lock = requirements_lock()
        (root / "requirements.txt").write_text(f"# grading's requirements, from Python {sys.version.split()[0]} "
                                               "where this zip was built\n" + "\n".join(lock) + "\n")
        _write_script(root / "setup.sh", setup_script())
        _write_script(root / "run_autograder", RUN_AUTOGRADER.format(name=a.name))
        zpath = out_dir / f"glfx-{a.name}-autograder.zip"
        with zipfile.ZipFile(zpath, "w", zipfile.ZIP_DEFLATED) as z:
            for p in sorted(root.rglob("*")):
                if p.is_file():
                    info = zipfile.ZipInfo.from_file(p, p.relative_to(root).as_posix())
                    with open(p, "rb") as f:
                        z.writestr(info, f.read(), zipfile.ZIP_DEFLATED)
    return zpath
