"""Every lesson notebook runs headlessly from a clean kernel (nbclient, kernel ``python3``).

Each notebook executes with ``lessons/`` as its working folder and a 300 s cell timeout; any
error fails the test with the cell that raised it. The kernel is the ``python3`` spec that
ipykernel (a test dependency) installs into the environment; this interpreter's folder is put
first on PATH so that spec starts this environment's Python.
"""
import os
import sys
from pathlib import Path

import nbformat
import pytest

LESSONS = Path(__file__).resolve().parent.parent / "lessons"
NOTEBOOKS = sorted(LESSONS.glob("*.ipynb"))


def test_lessons_exist():
    assert NOTEBOOKS, f"no lesson notebooks in {LESSONS}"
    names = [p.name for p in NOTEBOOKS]
    assert any(n.startswith("01_") for n in names) and any(n.startswith("02_") for n in names), names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_is_committed_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    stale = [i for i, c in enumerate(nb.cells) if c.cell_type == "code" and (c.outputs or c.execution_count)]
    assert not stale, f"{path.name}: clear the outputs of cells {stale} before committing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(gl, path, monkeypatch):
    from nbclient import NotebookClient
    monkeypatch.setenv("PATH", os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(LESSONS)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, f"{path.name}: {errors[0].ename}: {errors[0].evalue}"
