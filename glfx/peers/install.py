"""What a Mitsuba 3 peer needs, whether it is here, and how to get it (``glfx peers setup``).

Mitsuba 3 (``pip install "glfx[peers]"``) runs on the CPU through drjit's LLVM backend
(variant ``llvm_ad_rgb``), which loads ``libLLVM`` at run time and needs version 16 or newer:
Debian 12 ships 14 and 15 by default, and drjit aborts the process with either. Debian 12's
``bookworm`` archive also carries ``libllvm19``; :func:`setup` downloads that package with
``apt-get download`` (no root needed) and unpacks it with ``dpkg-deb -x`` into glfx's cache
folder, where :func:`find_libllvm` finds it and the worker process is started with
``DRJIT_LIBLLVM_PATH`` pointing at it.

Nothing here imports Mitsuba: probing it would load drjit into glfx's process. Every probe runs
``python -c`` in a child process, as the renders do (:mod:`glfx.peers.worker`).
"""
from __future__ import annotations

import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

VARIANT = "llvm_ad_rgb"
"""The Mitsuba variant the peer renders with: RGB, CPU (drjit's LLVM backend)."""
MIN_LLVM = 16
"""Oldest libLLVM major version drjit's LLVM backend runs with (14 and 15 abort it)."""
APT_PACKAGES = ("libllvm19", "libllvm18", "libllvm17", "libllvm16")
"""Debian packages tried by :func:`setup`, newest first."""
PIP_HINT = 'pip install "glfx[peers]"     (or: pip install "mitsuba>=3.6")'


class PeerUnavailable(RuntimeError):
    """A peer renderer cannot run here; the message says what is missing and how to get it."""


def default_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/glfx``, else ``~/.cache/glfx``."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "glfx"


def cache_dir() -> Path:
    """glfx's cache folder (written to): ``$GLFX_CACHE``, else :func:`default_cache_dir`."""
    from ..diskcache import root
    return root()


def cache_dirs() -> list:
    """Folders searched for cached files: :func:`cache_dir`, then the default one (a libLLVM
    fetched there serves a process whose ``$GLFX_CACHE`` points elsewhere)."""
    return list(dict.fromkeys([cache_dir(), default_cache_dir()]))


def _llvm_major(path: str):
    """Major version from a libLLVM file name (``libLLVM.so.19.1``, ``libLLVM-17.so``), or None."""
    name = os.path.basename(os.path.realpath(path)) + " " + os.path.basename(path)
    m = re.search(r"libLLVM[-.]?(?:so\.)?(\d+)", name)
    return int(m.group(1)) if m else None


def _candidates():
    """(path, where) of every libLLVM this machine has, best first."""
    out = []
    env = os.environ.get("DRJIT_LIBLLVM_PATH")
    if env:
        out.append((env, "DRJIT_LIBLLVM_PATH"))
    for d in cache_dirs():
        for p in sorted(glob.glob(str(d / "llvm" / "**" / "libLLVM*.so*"), recursive=True), reverse=True):
            out.append((p, "glfx cache"))
    for p in sorted(glob.glob("/usr/lib/llvm-*/lib/libLLVM*.so*") + glob.glob("/usr/lib/*/libLLVM*.so*") +
                    glob.glob("/usr/lib64/libLLVM*.so*") + glob.glob("/usr/local/lib/libLLVM*.so*"), reverse=True):
        out.append((p, "system"))
    return out


def find_libllvm():
    """The newest usable libLLVM (major >= :data:`MIN_LLVM`), as ``(path, major)``, or ``(None, found)``.

    Returns
    -------
    (str, int) or (None, list of (str, int))
        A path and its major version, or ``None`` and the too-old (or unversioned) ones seen.
    """
    seen = []
    best = None
    for path, where in _candidates():
        if not os.path.isfile(path):
            continue
        major = _llvm_major(path)
        if where == "DRJIT_LIBLLVM_PATH" and major is None:
            return path, -1                       # the user said so; trust it
        if major is not None and major >= MIN_LLVM:
            if best is None or major > best[1] or where == "DRJIT_LIBLLVM_PATH":
                best = (path, major)
                if where == "DRJIT_LIBLLVM_PATH":
                    break
        else:
            seen.append((path, major))
    return best if best else (None, seen)


def missing_libraries(lib: str) -> list:
    """Shared libraries ``lib`` depends on that the loader cannot find (``ldd``'s "not found")."""
    if not shutil.which("ldd"):
        return []
    try:
        out = subprocess.run(["ldd", lib], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return []
    return [ln.split("=>")[0].strip() for ln in out.splitlines() if "not found" in ln]


def child_env(libllvm: str | None = None) -> dict:
    """Environment of a Mitsuba child process: ``DRJIT_LIBLLVM_PATH`` set, glfx importable."""
    env = dict(os.environ)
    if libllvm is None:
        libllvm, _ = find_libllvm()
    if libllvm:
        env["DRJIT_LIBLLVM_PATH"] = libllvm
    root = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


_PROBE = """
import json, sys
out = {}
try:
    import mitsuba as mi
    out["mitsuba"] = mi.__version__
    import drjit as dr
    out["drjit"] = dr.__version__
    out["variants"] = list(mi.variants())
    mi.set_variant(sys.argv[1])
    s = mi.load_dict({"type": "scene", "integrator": {"type": "path"}, "sensor": {"type": "perspective", "film": {"type": "hdrfilm",
                      "width": 4, "height": 4}}, "e": {"type": "constant"}})
    import numpy as np
    out["ok"] = abs(float(np.mean(np.array(mi.render(s, spp=1)))) - 1.0) < 1e-3
except ImportError as e:
    out["import_error"] = str(e)
except Exception as e:
    out["error"] = f"{type(e).__name__}: {e}"
print("GLFX_PROBE " + json.dumps(out))
"""


def probe(timeout: float = 180.0) -> dict:
    """Run Mitsuba once in a child process (a 4x4 image of a constant environment).

    Returns
    -------
    dict
        ``ok`` (bool), ``mitsuba`` and ``drjit`` versions when importable, ``libllvm``, and
        ``problem``: what is missing and how to get it (empty when ``ok``).
    """
    lib, info = find_libllvm()
    out = {"ok": False, "libllvm": lib, "python": sys.executable}
    try:
        r = subprocess.run([sys.executable, "-c", _PROBE, VARIANT], capture_output=True, text=True,
                           timeout=timeout, env=child_env(lib))
    except subprocess.TimeoutExpired:
        out["problem"] = f"a 4x4 Mitsuba render did not finish in {timeout:.0f} s"
        return out
    line = next((ln for ln in r.stdout.splitlines() if ln.startswith("GLFX_PROBE ")), None)
    res = json.loads(line[len("GLFX_PROBE "):]) if line else {}
    out.update({k: v for k, v in res.items() if k in ("mitsuba", "drjit", "variants")})
    if "import_error" in res:
        out["problem"] = (f"Mitsuba 3 is not installed in this Python ({sys.executable}): "
                          f"{res['import_error']}.\n  Install it: {PIP_HINT}")
    elif lib is None:
        old = ", ".join(f"{p} ({'version ' + str(v) if v else 'unknown version'})" for p, v in info[:3]) or "none"
        old += f" and {len(info) - 3} more" if len(info) > 3 else ""
        out["problem"] = (f"Mitsuba's {VARIANT} variant needs libLLVM >= {MIN_LLVM}; found: {old}.\n"
                          "  Get one: glfx peers setup   (downloads Debian's libllvm19 into "
                          f"{cache_dir() / 'llvm'}, no root needed)\n"
                          "  or: sudo apt-get install libllvm19, or set DRJIT_LIBLLVM_PATH to a libLLVM.so >= 16")
    elif res.get("ok"):
        out["ok"] = True
        out["problem"] = ""
    else:
        tail = (res.get("error") or r.stderr.strip().splitlines()[-1:] or [f"exit status {r.returncode}"])
        detail = tail if isinstance(tail, str) else tail[0]
        miss = missing_libraries(lib)
        out["problem"] = (f"Mitsuba could not render with libLLVM {lib}: {detail}" +
                          (f"\n  {lib} needs {', '.join(miss)}: sudo apt-get install libllvm19 installs them"
                           if miss else "") +
                          (f"\n  (exit status {r.returncode}: drjit aborts with libLLVM < {MIN_LLVM})"
                           if r.returncode < 0 or r.returncode > 1 else ""))
    return out


def require(timeout: float = 180.0) -> dict:
    """:func:`probe`, raising :class:`PeerUnavailable` with its explanation when Mitsuba cannot run."""
    p = probe(timeout)
    if not p["ok"]:
        raise PeerUnavailable("the Mitsuba 3 peer is not available: " + p["problem"])
    return p


def _run(cmd, cwd=None):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        raise PeerUnavailable(f"`{' '.join(cmd)}` failed (exit {r.returncode}): "
                              f"{(r.stderr or r.stdout).strip()[-600:]}")
    return r.stdout


def _apt_candidate(pkg):
    if not shutil.which("apt-cache"):
        return None
    r = subprocess.run(["apt-cache", "policy", pkg], capture_output=True, text=True)
    m = re.search(r"Candidate:\s*(\S+)", r.stdout)
    return m.group(1) if m and m.group(1) != "(none)" else None


def install_libllvm(progress=print) -> str:
    """Download Debian's newest libllvm (>= 16) with ``apt-get download`` and unpack it into the cache.

    Returns
    -------
    str
        Path of the unpacked ``libLLVM.so.N``.

    Raises
    ------
    PeerUnavailable
        No ``apt-get``/``dpkg-deb`` (not Debian or Ubuntu), or no package >= 16 in the
        configured archives; the message lists the alternatives.
    """
    if not (shutil.which("apt-get") and shutil.which("dpkg-deb")):
        raise PeerUnavailable(
            f"glfx peers setup fetches libLLVM >= {MIN_LLVM} with apt-get and dpkg-deb, which this system lacks. "
            "Install LLVM 16 or newer with your package manager (e.g. `dnf install llvm-libs`, "
            "`brew install llvm`) and set DRJIT_LIBLLVM_PATH to its libLLVM shared library")
    pkg = next((p for p in APT_PACKAGES if _apt_candidate(p)), None)
    if pkg is None:
        raise PeerUnavailable(
            f"none of {', '.join(APT_PACKAGES)} is in this system's apt archives (try `sudo apt-get update`, "
            "or add bookworm-backports / apt.llvm.org), or set DRJIT_LIBLLVM_PATH to a libLLVM >= 16")
    dest = cache_dir() / "llvm"
    with tempfile.TemporaryDirectory() as tmp:
        progress(f"[peers] apt-get download {pkg} ({_apt_candidate(pkg)})")
        os.chmod(tmp, 0o777)                        # apt's sandbox user must be able to write there
        _run(["apt-get", "download", pkg], cwd=tmp)
        deb = next(iter(glob.glob(os.path.join(tmp, "*.deb"))), None)
        if deb is None:
            raise PeerUnavailable(f"apt-get download {pkg} produced no .deb file")
        stage = Path(tmp) / "x"
        _run(["dpkg-deb", "-x", deb, str(stage)])
        libs = sorted(glob.glob(str(stage / "**" / "libLLVM*.so*"), recursive=True))
        if not libs:
            raise PeerUnavailable(f"{os.path.basename(deb)} holds no libLLVM shared library")
        if dest.exists():
            shutil.rmtree(dest)
        shutil.copytree(stage, dest, symlinks=True)
    lib = max(glob.glob(str(dest / "**" / "libLLVM*.so*"), recursive=True), key=lambda p: (_llvm_major(p) or 0, p))
    progress(f"[peers] unpacked {lib}")
    miss = missing_libraries(lib)
    if miss:
        progress(f"[peers] warning: {lib} needs {', '.join(miss)}, which this system lacks: "
                 f"`sudo apt-get install {pkg}` installs them")
    return lib


def setup(progress=print) -> dict:
    """Make the Mitsuba peer runnable: check Mitsuba, fetch libLLVM >= 16 if none is found, probe.

    Mitsuba itself is a Python package (``pip install "glfx[peers]"``); this does not run pip.

    Returns
    -------
    dict
        :func:`probe`'s result after the setup.
    """
    lib, _ = find_libllvm()
    if lib is None:
        install_libllvm(progress)
    else:
        progress(f"[peers] libLLVM: {lib}")
    p = probe()
    progress(f"[peers] Mitsuba {p.get('mitsuba', '(not installed)')}, drjit {p.get('drjit', '-')}: "
             + ("ready" if p["ok"] else "NOT ready\n  " + p["problem"]))
    return p
