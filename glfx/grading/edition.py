"""The student edition: lessons and renders that use a student's assignment files.

Set ``GLFX_STUDENT_DIR`` to a folder that holds the student files (``<dir>/<name>/<file>``, as
``glfx assignment export`` lays them out, or ``<dir>/<file>`` side by side), and every glfx
program compiled in that process uses them in place of glfx's chunks: the lesson notebooks
then render with the student's own code. :func:`use` does the same from Python;
:func:`apply_from_env` is what glfx's entry points call.

``glfx assignment edition OUT`` (:func:`build`) writes a copy of the glfx package to install as
a separate *student edition* that holds no answer:

- each assigned chunk is the scaffold (or the student's file, ``--from DIR``) followed by the
  chunk's support code without comments (:func:`glfx.grading.compose.support`): no reference
  function, no formula comment, and the slide's variants one edit from the answer redefined in
  terms of the assigned functions (``Assignment.derived``);
- the float64 twin of every assigned (or derived) function evaluates the GLSL function of the
  edition instead (:func:`glsl_twin`), so lessons and figures still run, on the student's code;
  private helpers used only by withheld twins go too;
- other functions that hold an answer (``Assignment.withhold``: the s and p reflectances, the
  corrected sin/tan form...) are withheld in GLSL (their chunk stops with ``#error``) and in
  Python (the twin raises, saying why);
- the known mistakes' code (``glfx/grading/mistakes.py``) is left out: their outputs over the
  public tests ship with the expected results (``glfx/data/expected/<name>/``), computed here
  by the full glfx, so ``glfx assignment export`` and ``glfx check`` work in the edition and
  give exactly the scores the grader gives for the visible tests.
"""
from __future__ import annotations

import ast
import inspect
import os
import warnings
from pathlib import Path

import numpy as np

from .. import shaderlib
from . import compose, registry, source

ENV = "GLFX_STUDENT_DIR"
MARKER = "STUDENT_EDITION"


def student_files(folder) -> dict:
    """``{assignment name: path}`` of the student files found in ``folder``."""
    folder = Path(folder)
    found = {}
    for a in registry.ASSIGNMENTS.values():
        for p in (folder / a.name / a.student_file, folder / a.student_file):
            if p.is_file() and not p.is_symlink():
                found[a.name] = p
                break
    return found


def compositions(folder) -> list:
    """The composed chunk of every student file in ``folder`` (read and checked as a submission is)."""
    out = []
    for name, path in student_files(folder).items():
        a = registry.get(name)
        out.append(compose.compose(a, source.load_file(a, path, str(path), forbid=a.settings().forbid)))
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
        When ``folder`` holds no student file of any assignment, or one cannot be used.
    """
    comps = compositions(folder)
    if not comps:
        known = ", ".join(f"{a.name}/{a.student_file}" for a in registry.ASSIGNMENTS.values())
        raise ValueError(f"{folder}: no assignment file found (looked for {known})")
    for c in comps:
        c.install()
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


# ----------------------------------------------------------------------------- in the edition

def glsl_twin(name: str, args, kwargs):
    """What a withheld float64 twin does in a student edition: evaluate the GLSL function
    ``name`` of the edition (the student's) over the same arguments, returned as float64."""
    from .. import glsl
    sig = glsl.signature(name)
    names = [p for _, p in sig.params]
    if len(args) > len(names):
        raise TypeError(f"{name}() takes {len(names)} arguments ({', '.join(names)}); got {len(args)}")
    arrays = dict(zip(names, args))
    arrays.update(kwargs)
    return np.asarray(glsl.evaluate(name, **arrays), np.float64)


def _owner(name: str):
    """``(assignment, kind)`` of a function the edition withholds: kind is ``assigned``, ``derived``
    or ``withheld``; None for every other function."""
    for a in registry.ASSIGNMENTS.values():
        if name in a.functions:
            return a, "assigned"
        if name in a.derived:
            return a, "derived"
        if name in a.withhold:
            return a, "withheld"
    return None


def _stub(name, kind, a) -> str:
    if kind == "helper":
        return (f"def {name}(*args, **kwargs):\n    raise NotImplementedError(\"{name} is withheld from the student "
                f"edition: only withheld functions used it\")\n")
    if kind == "withheld":
        return (f"def {name}(*args, **kwargs):\n    \"\"\"Withheld from the student edition: it holds the answer of "
                f"the {a.name!r} assignment.\"\"\"\n    raise NotImplementedError(\"{name} is withheld from the student "
                f"edition: it holds the answer of the {a.name!r} assignment\")\n")
    return (f"def {name}(*args, **kwargs):\n    \"\"\"Withheld from the student edition (the {a.name!r} assignment): "
            f"evaluates this edition's GLSL\n    {name} (yours) over the same arguments, as float64.\"\"\"\n"
            f"    from glfx.grading.edition import glsl_twin\n    return glsl_twin({name!r}, args, kwargs)\n")


def _withheld_helpers(tree, withheld: set) -> set:
    """Private top-level functions of a module that only withheld functions (or such helpers) use."""
    defs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    users: dict = {name: set() for name in defs if name.startswith("_")}
    for node in tree.body:
        owner = node.name if isinstance(node, ast.FunctionDef) else "<module>"
        for sub in ast.walk(node):
            if isinstance(sub, ast.Name) and sub.id in users and sub.id != owner:
                users[sub.id].add(owner)
    out, changed = set(), True
    while changed:
        changed = False
        for h, who in users.items():
            if h not in out and who and who <= (withheld | out):
                out.add(h)
                changed = True
    return out


def _rewrite_module(path: Path, names: dict) -> None:
    """Replace the top-level functions ``names`` ({name: (assignment, kind)}) of module ``path`` by stubs."""
    text = path.read_text()
    tree = ast.parse(text)
    helpers = _withheld_helpers(tree, set(names))
    lines = text.split("\n")
    spans = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and (node.name in names or node.name in helpers):
            a, kind = names.get(node.name, (None, "helper"))
            start = min([node.lineno] + [d.lineno for d in node.decorator_list]) - 1
            spans.append((start, node.end_lineno, _stub(node.name, kind, a)))
    for start, end, stub in sorted(spans, reverse=True):
        lines[start:end] = stub.rstrip("\n").split("\n")
    path.write_text("\n".join(lines))


def _twins_to_rewrite() -> dict:
    """``{module file: {function: (assignment, kind)}}`` of every twin the edition replaces."""
    out: dict = {}
    for a in registry.ASSIGNMENTS.values():
        for names, kind in ((a.functions, "assigned"), (tuple(a.derived), "derived"), (a.withhold, "withheld")):
            for name in names:
                try:
                    fn = registry.twin(name)
                except LookupError:
                    continue
                fn = inspect.unwrap(fn)
                out.setdefault(Path(inspect.getsourcefile(fn)).resolve(), {})[fn.__name__] = (a, kind)
    return out


def withheld_chunks() -> dict:
    """``{chunk: assignment}`` of the chunks that hold a withheld GLSL function."""
    funcs = shaderlib.functions()
    out = {}
    for a in registry.ASSIGNMENTS.values():
        for name in a.withhold:
            if name in funcs and funcs[name].chunk != a.chunk:
                out[funcs[name].chunk] = a
    return out


def _withheld_chunk_text(chunk: str, a) -> str:
    sigs = compose.signatures(compose.chunk_source(chunk))
    zero = {"float": "0.0", "vec2": "vec2(0.0)", "vec3": "vec3(0.0)", "vec4": "vec4(0.0)"}
    stubs = "".join(f"{sig} {{ return {zero.get(sig.split()[0], '0')}; }}\n" for sig in sigs.values())
    return (f"#error \"{chunk} is withheld from the student edition: it holds the answer of the {a.name} "
            f"assignment\"\n{stubs}")


def build(out_dir, folder=None, *, sandbox=None) -> Path:
    """Write a student edition of glfx to ``out_dir`` (see the module docstring); returns it.

    Parameters
    ----------
    out_dir : path
        Where the copy goes; install it with ``pip install OUT_DIR``.
    folder : path, optional
        Student files to use as the assigned chunks (default: the scaffolds).
    sandbox : Sandbox, optional
        Renders the public scene tests' expected images (glfx's own chunks, here).
    """
    from . import references, spec
    from .gradescope import copy_package
    from .sandbox import Sandbox
    if references.STUDENT_EDITION:
        raise RuntimeError("this glfx is already a student edition: build one from the regular glfx")
    out = copy_package(Path(out_dir))
    pkg = out / "glfx"
    here = Path(__file__).resolve().parent.parent
    sandbox = sandbox or Sandbox()
    for a in registry.ASSIGNMENTS.values():       # expected results of the public tests, by the full glfx
        cases = spec.load(a.public_tests)
        references.build(a, cases, pkg / "data" / "expected" / a.name, sandbox,
                         reuse=references.cache_root() / a.name)
    students = student_files(folder) if folder else {}
    for a in registry.ASSIGNMENTS.values():
        if a.name in students:
            text = source.load_file(a, students[a.name], forbid=a.settings().forbid).text
        else:
            text = shaderlib.normalise_source(a.scaffold.read_text())
        body = text.rstrip("\n") + "\n\n// glfx's support code for this chunk (not part of the assignment)\n"
        (pkg / "shaders" / a.chunk).write_text(body + compose.support(a))
    for chunk, a in withheld_chunks().items():
        (pkg / "shaders" / chunk).write_text(_withheld_chunk_text(chunk, a))
    for path, names in _twins_to_rewrite().items():
        _rewrite_module(pkg / path.relative_to(here), names)
    (pkg / "grading" / "mistakes.py").write_text(
        '"""Withheld from the student edition: the known mistakes are one edit from the answers. Their outputs\n'
        'over the public tests ship with the expected results (glfx/data/expected), which is all hints need."""\n')
    (pkg / "data").mkdir(exist_ok=True)
    (pkg / "data" / MARKER).write_text("The assigned chunks of this copy are students' files: never grade with it.\n")
    return out
