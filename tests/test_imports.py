"""The package's import structure: no cycles, nothing running back up, every module imports alone.

The graph is drawn from the source (every ``import`` and ``from ... import`` anywhere in a module,
inside functions too, resolved to modules of glfx), so an import hidden in a function to dodge
a cycle at import time still counts. The package root (``glfx/__init__.py``) is the entry: it
loads the public names lazily and applies the student edition; no module of the library imports
it, and only the entries (the root and the command line) reach the grader.
"""
import ast
import subprocess
import sys
from pathlib import Path

import glfx

ROOT = Path(glfx.__file__).resolve().parent
# Entry points: the package root, the command line, and the desktop viewer (an application that
# opens a student's assignment folder, so it may use the grader's registry).
ENTRIES = {"glfx", "glfx.cli", "glfx.live.window"}


def _modules() -> dict:
    out = {}
    for p in sorted(ROOT.rglob("*.py")):
        rel = p.relative_to(ROOT.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


MODULES = _modules()


def _imports(name, path) -> set:
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name in MODULES}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:
                if f"{mod}.{a.name}" in MODULES:
                    found.add(f"{mod}.{a.name}")
                elif mod in MODULES:
                    found.add(mod)
    return found - {name}


GRAPH = {m: _imports(m, p) for m, p in MODULES.items()}


def _cycles(graph):
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(10000, sys.getrecursionlimit()))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_graph_sees_the_package():
    assert len(MODULES) > 80 and "glfx.shaderlib" in MODULES and "glfx.passes.surface" in MODULES
    assert "glfx.planner" in GRAPH["glfx.passes.surface"]      # relative imports resolve
    assert "glfx.reference.multiple_refraction" in GRAPH["glfx.passes.multiple_refraction"]  # function-level ones too


def test_no_import_cycle_inside_glfx():
    cycles = _cycles(GRAPH)
    detail = "; ".join(" -> ".join(c) for c in cycles)
    assert not cycles, f"import cycle(s) inside glfx: {detail}"


def test_no_module_imports_the_package_root():
    up = sorted(m for m, deps in GRAPH.items() if "glfx" in deps)
    assert not up, f"these modules import the package root (glfx/__init__.py), which runs back up: {up}"


def test_only_the_entries_reach_the_grader():
    reach = sorted(m for m, deps in GRAPH.items()
                   if m not in ENTRIES and not m.startswith("glfx.grading") and any(d.startswith("glfx.grading") for d in deps))
    assert not reach, f"library modules that import glfx.grading: {reach}"
    assert not any(d.startswith("glfx.grading") for d in GRAPH["glfx.shaderlib"])


def test_each_module_imports_alone():
    """In one fresh interpreter, forget every glfx module before importing the next one."""
    code = (
        "import importlib, sys, traceback\n"
        f"names = {sorted(m for m in MODULES if m != 'glfx')!r}\n"
        "bad = []\n"
        "for n in names:\n"
        "    for k in [k for k in sys.modules if k == 'glfx' or k.startswith('glfx.')]:\n"
        "        del sys.modules[k]\n"
        "    try:\n"
        "        importlib.import_module(n)\n"
        "    except Exception:\n"
        "        bad.append(n + ': ' + traceback.format_exc(limit=2).strip().splitlines()[-1])\n"
        "print('\\n'.join(bad))\n"
        "sys.exit(1 if bad else 0)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
                         cwd=str(ROOT.parent))
    assert out.returncode == 0, "modules that fail to import alone:\n" + out.stdout + out.stderr[-2000:]
