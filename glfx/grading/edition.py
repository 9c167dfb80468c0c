"""The student edition: lessons and renders that use a student's assignment files.

Set ``GLFX_STUDENT_DIR`` to a folder that holds the student files (``<dir>/<name>/<file>``, as
``glfx assignment export`` lays them out, or ``<dir>/<file>`` side by side), and every glfx
program compiled in that process uses them in place of glfx's chunks: the lesson notebooks
then render with the student's own code. :func:`use` does the same from Python, and
``glfx assignment edition OUT`` writes a copy of the glfx package whose assigned chunks are the
scaffolds (or a student's files), to install as a separate "student edition".
"""
from __future__ import annotations

import os
import warnings
from pathlib import Path

from .. import shaderlib
from . import compose, registry

ENV = "GLFX_STUDENT_DIR"


def student_files(folder) -> dict:
    """``{assignment name: path}`` of the student files found in ``folder``."""
    folder = Path(folder)
    found = {}
    for a in registry.ASSIGNMENTS.values():
        for p in (folder / a.name / a.student_file, folder / a.student_file):
            if p.is_file():
                found[a.name] = p
                break
    return found


def compositions(folder) -> list:
    """The composed chunk of every student file in ``folder``."""
    out = []
    for name, path in student_files(folder).items():
        a = registry.get(name)
        out.append(compose.compose(a, compose.read_student(path), display=str(path)))
    return out


def use(folder) -> list:
    """Render with the student files in ``folder`` from now on; returns the chunks replaced.

    Parameters
    ----------
    folder : path
        Holds ``<name>/<student file>`` or ``<student file>`` of any of the assignments.
        :func:`glfx.shaderlib.clear_overrides` undoes it.

    Raises
    ------
    ValueError
        When ``folder`` holds no student file of any assignment.
    """
    comps = compositions(folder)
    if not comps:
        known = ", ".join(f"{a.name}/{a.student_file}" for a in registry.ASSIGNMENTS.values())
        raise ValueError(f"{folder}: no assignment file found (looked for {known})")
    for c in comps:
        shaderlib.override(c.chunk, c.text, display=c.display)
    return [c.chunk for c in comps]


def apply_from_env() -> list:
    """Apply ``$GLFX_STUDENT_DIR`` if set; a problem is a warning, never an import error."""
    folder = os.environ.get(ENV)
    if not folder:
        return []
    try:
        return use(folder)
    except (ValueError, OSError) as e:
        warnings.warn(f"{ENV}={folder}: {e}; rendering with glfx's own chunks", RuntimeWarning, stacklevel=2)
        return []


def build(out_dir, folder=None) -> Path:
    """Write a copy of the glfx package to ``out_dir`` whose assigned chunks are the scaffolds,
    or the student files in ``folder``. Install it with ``pip install OUT_DIR``."""
    from .gradescope import copy_package
    out = copy_package(Path(out_dir))
    shaders = out / "glfx" / "shaders"
    comps = compositions(folder) if folder else [
        compose.compose(a, compose.read_student(a.scaffold), display=a.student_file)
        for a in registry.ASSIGNMENTS.values()]
    for c in comps:
        (shaders / c.chunk).write_text(c.text)
    (out / "glfx" / "data").mkdir(exist_ok=True)
    marker = out / "glfx" / "data" / "STUDENT_EDITION"
    marker.write_text("The assigned chunks of this copy are students' files: never grade with it.\n")
    return out
