"""Deterministic arrays kept on disk between runs (a traced truth, a random walk's table).

The folder is ``$GLFX_CACHE``, else ``$XDG_CACHE_HOME/glfx`` (default ``~/.cache/glfx``). A file is
written to a temporary name and renamed, so a concurrent reader never sees half of it; one that
does not read back as the expected shape and dtype, with finite values, is computed again; a
read-only home only means computing every time.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np


def root() -> Path:
    """glfx's cache folder (not created here)."""
    if os.environ.get("GLFX_CACHE"):
        return Path(os.environ["GLFX_CACHE"]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "glfx"


def cached_array(folder: str, key: str, shape, dtype, build) -> np.ndarray:
    """``folder/key.npy`` under :func:`root` if it holds a finite array of ``shape`` and ``dtype``,
    else ``build()`` (saved there for the next run)."""
    path = root() / folder / f"{key}.npy"
    if path.is_file():
        try:
            a = np.load(path, allow_pickle=False)
            if a.shape == tuple(shape) and a.dtype == np.dtype(dtype) and np.isfinite(a).all():
                return a
        except (OSError, ValueError):
            pass
    a = build()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npy")
        np.save(tmp, a)
        os.replace(tmp, path)
    except OSError:
        pass
    return a
