"""The GLSL chunk library: recursive ``#include``, defines, line mapping, overrides, program cache.

Chunks live in ``shaders/`` and are named by their path there (``"optics/fresnel.glsl"``).
A program stage is a file that starts with ``#version`` and is mostly a list of
``#include "..."`` lines. Expansion

- resolves includes recursively, each chunk at most once per stage (so diamond includes are
  fine), and raises :class:`~glfx.errors.IncludeError` naming the chain on a cycle;
- inserts ``#define`` lines right after ``#version`` (never by substring replacement);
- records, for every line of the expanded text, the chunk and line it came from, so a driver
  error such as ``0:57(12): error: ...`` is reported as ``optics/fresnel.glsl:9`` with the line
  quoted.

A chunk can be replaced at run time by a file or a string (:func:`override`); assignments use
this to swap in a student's chunk. Programs are cached per context by their expanded sources.
"""
from __future__ import annotations

import contextlib
import hashlib
import os
import re
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

from . import context
from .errors import IncludeError, ShaderError

SHADER_ROOT = Path(__file__).resolve().parent / "shaders"
if not SHADER_ROOT.is_dir():  # running from a checkout where the link was not made
    SHADER_ROOT = Path(__file__).resolve().parent.parent / "shaders"

_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include\b[ \t]*(.*?)[ \t]*$')
_QUOTED = re.compile(r'^"([^"]*)"$')
_DIRECTIVE = re.compile(r"^[ \t]*#[ \t]*([A-Za-z_]\w*)")
_VERSION = re.compile(r"^\s*#\s*version\b")
_IF = re.compile(r"^\s*#\s*if(n?def)?\b")
_ENDIF = re.compile(r"^\s*#\s*endif\b")
_CHUNK_PART = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")
#: Directives a sealed source (a student's file) may never contain: they renumber lines, change
#: the language or talk to the driver (see :func:`override`).
SEALED_FORBIDDEN = ("line", "pragma", "extension", "version")


@dataclass(frozen=True)
class _Override:
    display: str
    text: str
    includes: frozenset | None = None   # None: trusted; else the only chunks it may include


_overrides: dict[str, _Override] = {}  # chunk name -> its replacement


# ----------------------------------------------------------------------------- reading source text

BOM = "\ufeff"
#: Every line break that some editor, tool or ``str.splitlines()`` honours; each becomes ``\n``.
_BREAKS = re.compile("\r\n|[\r\n\v\f\x1c\x1d\x1e\x85\u2028\u2029]")
_ODD = re.compile("[\r\v\f\x1c\x1d\x1e\x85\u2028\u2029]")
_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/|/\*", re.S)


def normalise_source(text: str) -> str:
    r"""The one reading of GLSL source text that every later step sees.

    A leading byte-order mark is dropped; every line break (``\r\n``, ``\r``, vertical tab, form
    feed, the file/group/record separators, NEL, U+2028, U+2029) becomes ``\n``; a backslash just
    before a line break joins the two lines (GLSL 4.20 section 3.1: before comments are removed),
    and a blank line is kept for each line joined, so every later line keeps its number; the text
    ends in ``\n``. The include scanner, the grader's checks and the driver all receive this
    text, so no line break or continuation can mean one thing to one of them and another to the
    next. Idempotent; glfx's own chunks come back unchanged.
    """
    if text.startswith(BOM):
        text = text[1:]
    if _ODD.search(text):
        text = _BREAKS.sub("\n", text)
    if not text.endswith("\n"):
        text += "\n"
    if "\\\n" not in text:
        return text
    out, joined = [], []
    for line in text.split("\n")[:-1]:
        if line.endswith("\\"):
            joined.append(line[:-1])
            continue
        out.append("".join(joined) + line)
        out.extend([""] * len(joined))
        joined = []
    if joined:                                    # a continuation on the last line joins nothing
        out.append("".join(joined))
        out.extend([""] * (len(joined) - 1))
    return "\n".join(out) + "\n"


def mask_comments(text: str) -> tuple[str, int | None]:
    """``text`` with every comment replaced by spaces (line breaks kept, so offsets and line
    numbers stay valid), and the 1-based line of a ``/*`` never closed (else None).

    Comments are found as the GLSL lexer finds them in :func:`normalise_source`'s text: ``//`` to
    the end of the line, ``/* ... */`` across lines, whichever starts first; one inside the
    other is part of it.
    """
    out, last = [], 0
    for m in _COMMENT.finditer(text):
        out.append(text[last:m.start()])
        if m.group(0) == "/*":                    # never closed: a comment to the end of the text
            out.append(re.sub(r"[^\n]", " ", text[m.start():]))
            return "".join(out), text.count("\n", 0, m.start()) + 1
        out.append(re.sub(r"[^\n]", " ", m.group(0)))
        last = m.end()
    out.append(text[last:])
    return "".join(out), None


def check_chunk_name(name: str) -> str:
    """``name`` if it is a canonical chunk name (``"family/file.glsl"`` under ``shaders/``), else an
    :class:`~glfx.errors.IncludeError`. No leading ``/``, no ``.``, ``..`` or empty part, no
    backslash: letters, digits, ``_``, ``-`` and ``.`` only, so each chunk has exactly one name."""
    if not isinstance(name, str) or not all(_CHUNK_PART.fullmatch(p) for p in name.split("/")):
        raise IncludeError(f"{name!r} is not a chunk name: a chunk is named by its path under shaders/, such as "
                           "\"common/constants.glsl\" (no leading /, no ./ or .., only letters, digits, _ - .)",
                           chunk=str(name))
    return name


def chunk_path(name: str) -> Path:
    """The file of chunk ``name``, which must lie under :data:`SHADER_ROOT` once links are resolved."""
    check_chunk_name(name)
    root = SHADER_ROOT.resolve()
    path = (SHADER_ROOT / name).resolve()
    if root not in path.parents:
        raise IncludeError(f"shader chunk {name!r} resolves outside {SHADER_ROOT}", chunk=name)
    if not path.is_file():
        near = [n for n in chunk_names() if Path(n).name == Path(name).name]
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise IncludeError(f"no shader chunk {name!r} under {SHADER_ROOT}{hint}", chunk=name)
    return path


def chunk_names() -> list[str]:
    """All chunk and stage files under ``shaders/``, as include names."""
    exts = {".glsl", ".vert", ".frag", ".geom", ".comp"}
    return sorted(p.relative_to(SHADER_ROOT).as_posix() for p in SHADER_ROOT.rglob("*")
                  if p.suffix in exts and p.is_file())


def source(name: str) -> tuple[str, str]:
    """``(display name, text)`` of chunk ``name``, honouring overrides."""
    if name in _overrides:
        o = _overrides[name]
        return o.display, o.text
    return name, chunk_path(name).read_text()


def sealed(name: str) -> frozenset | None:
    """The chunks the override of ``name`` may include, if it is sealed (see :func:`override`)."""
    o = _overrides.get(name)
    return o.includes if o is not None else None


def override(name: str, replacement, display: str | None = None, *, includes=None) -> None:
    """Replace chunk ``name`` by a file (``pathlib.Path`` or a path string ending in a GLSL
    extension) or by GLSL source text, for every program compiled afterwards.

    ``display`` names the replacement in compile errors (default: the file's path, or
    ``<override of NAME>`` for source text); the grader passes the student's file name when
    it hands in source text composed from that file.

    ``includes`` seals the replacement (a student's file): the chunk names it may ``#include``,
    enforced where includes are resolved. A sealed replacement includes nothing else, never
    ``name`` itself, holds none of the directives in :data:`SEALED_FORBIDDEN`, and reaches the
    driver without its comments, so the driver compiles exactly the text that was checked.
    ``None`` (the default) trusts it as glfx's own chunks are trusted."""
    name = check_chunk_name(name)
    source(name)  # the chunk must exist: a typo must not silently do nothing
    if isinstance(replacement, Path) or (isinstance(replacement, str) and "\n" not in replacement
                                         and Path(replacement).suffix in {".glsl", ".vert", ".frag"}):
        p = Path(replacement)
        if not p.is_file():
            raise FileNotFoundError(f"override for {name!r}: no file {p}")
        display, text = display or str(p), p.read_text()
    else:
        display, text = display or f"<override of {name}>", str(replacement)
    if includes is not None:
        includes = frozenset(check_chunk_name(i) for i in includes)
        if name in includes:
            raise ValueError(f"a sealed override of {name!r} may not include {name!r} itself")
    _overrides[name] = _Override(display, text, includes)


def clear_overrides(name: str | None = None) -> None:
    """Remove the override of ``name``, or all overrides."""
    if name is None:
        _overrides.clear()
    else:
        _overrides.pop(name, None)


@contextlib.contextmanager
def overridden(mapping: dict):
    """Context manager: apply ``{chunk: file or source}`` overrides for the block only."""
    saved = dict(_overrides)
    try:
        for k, v in mapping.items():
            override(k, v)
        yield
    finally:
        _overrides.clear()
        _overrides.update(saved)


# ----------------------------------------------------------------------------- expansion

@dataclass
class Expanded:
    """An expanded stage: its text and, per line (0-based), the ``(chunk, 1-based line)``."""
    text: str
    origin: list = field(default_factory=list)
    chunks: list = field(default_factory=list)

    def locate(self, line: int):
        """Map a 1-based line of the expanded text back to ``(chunk, line, text)``."""
        if 1 <= line <= len(self.origin):
            chunk, ln = self.origin[line - 1]
            return chunk, ln, self.text.splitlines()[line - 1]
        return None, None, None


def format_defines(defines) -> list[str]:
    """``#define`` lines for a mapping; ``True`` gives ``1``, ``False``/``None`` omit the name."""
    out = []
    for k in sorted(defines or {}):
        v = defines[k]
        if v is None or v is False:
            continue
        if not re.fullmatch(r"[A-Za-z_]\w*", k):
            raise ValueError(f"define name {k!r} is not a valid GLSL identifier")
        v = 1 if v is True else v
        if isinstance(v, float):
            v = repr(float(v))
        out.append(f"#define {k} {v}")
    return out


def expand(name: str, defines=None, *, text: str | None = None) -> Expanded:
    """Expand stage ``name`` (or the given ``text``) with its includes and ``defines``."""
    out = Expanded("")
    lines: list[str] = []
    seen: set[str] = set()
    depth = [0]  # preprocessor conditional nesting at the current line

    def emit(s, chunk, ln):
        lines.append(s)
        out.origin.append((chunk, ln))

    def walk(chunk_name, chain, body=None):
        display, src = (chunk_name, body) if body is not None else source(chunk_name)
        allowed = None if body is not None else sealed(chunk_name)
        src = normalise_source(src)
        code, open_at = mask_comments(src)
        out.chunks.append(display)
        if allowed is not None and open_at is not None:
            raise ShaderError(f"{display}:{open_at}: this /* comment is never closed", chunk=display, line=open_at)
        for i, (line, bare) in enumerate(zip(src.split("\n")[:-1], code.split("\n")[:-1]), 1):
            if allowed is not None:           # sealed: the driver gets exactly the text checked here
                line = bare.rstrip()
                d = _DIRECTIVE.match(bare)
                if d and d.group(1) in SEALED_FORBIDDEN:
                    raise ShaderError(f"{display}:{i}: #{d.group(1)} is not allowed in {display}", chunk=display,
                                      line=i, source_line=line.strip())
            m = _INCLUDE.match(bare)
            if m:
                q = _QUOTED.match(m.group(1))
                if q is None and allowed is None:
                    emit(line, display, i)        # not ours to resolve: the driver reports it
                    continue
                inc = q.group(1) if q else m.group(1)
                try:
                    if q is None:
                        raise IncludeError("only #include \"family/file.glsl\" is understood")
                    check_chunk_name(inc)
                    if allowed is not None and inc not in allowed:
                        raise IncludeError(f"{display} may include only "
                                           f"{', '.join(sorted(allowed)) or 'no chunk at all'}")
                except IncludeError as e:
                    raise IncludeError(f"{display}:{i}: #include {m.group(1)} is not allowed: {e}", chunk=display,
                                       line=i, source_line=line.strip()) from None
                if inc in chain:
                    raise IncludeError("include cycle: " + " -> ".join(chain + [inc]),
                                       chunk=display, line=i, source_line=line)
                if inc in seen:
                    emit(f"// (already included: {inc})", display, i)
                    continue
                # an include inside #if may be compiled out, so it is guarded rather than
                # skipped later; only an unconditional inclusion makes later ones redundant
                if depth[0] == 0:
                    seen.add(inc)
                guard = "GLFX_INCLUDED_" + re.sub(r"\W", "_", inc)
                emit(f"#ifndef {guard}", display, i)
                emit(f"#define {guard}", display, i)
                try:
                    walk(inc, chain + [inc])
                except IncludeError as e:
                    if e.chunk == inc and e.line is None:  # not yet located: name the includer
                        raise IncludeError(f"{display}:{i}: {e}", chunk=display, line=i, source_line=line) from None
                    raise
                emit("#endif", display, i)
                continue
            depth[0] += 1 if _IF.match(bare) else -1 if _ENDIF.match(bare) else 0
            emit(line, display, i)
            if _VERSION.match(bare) and len(chain) == 1:
                for d in format_defines(defines):
                    emit(d, "<defines>", 0)

    seen.add(name)
    walk(name, [name], text)
    if not lines or not _VERSION.match(lines[0]):
        raise ShaderError(f"stage {name!r} must start with a #version line", chunk=name, line=1)
    out.text = "\n".join(lines) + "\n"
    return out


# ----------------------------------------------------------------------------- compilation

_LOG_LINE = [re.compile(r"^\s*(\d+):(\d+)\((\d+)\):\s*(.*)$"),   # Mesa:   0:12(5): error: ...
             re.compile(r"^\s*(\d+)\((\d+)\)\s*:\s*(.*)$"),        # NVIDIA: 0(12) : error ...
             re.compile(r"^\s*ERROR:\s*(\d+):(\d+):\s*(.*)$")]     # AMD/ANGLE


def _map_log(log: str, stages: dict[str, Expanded], entries=None):
    """Rewrite driver log lines to name chunk files; return (mapped log, first error info).

    ``entries``, a list, receives ``(chunk, line, message, source line)`` of every located log
    line, so a caller can show some of them without quoting the others."""
    mapped, first = [], None
    current = None
    for raw in log.splitlines():
        s = raw.strip()
        for st in stages:
            if s == st or s == f"{st}_shader":
                current = st
        loc = None
        for rx in _LOG_LINE:
            m = rx.match(raw)
            if m:
                g = m.groups()
                line = int(g[1])
                msg = g[-1]
                loc = (line, msg)
                break
        if loc and current in stages:
            chunk, ln, text = stages[current].locate(loc[0])
            if chunk is not None:
                entry = f"{chunk}:{ln}: {loc[1]}\n    {text.strip()}"
                mapped.append(entry)
                if entries is not None:
                    entries.append((chunk, ln, loc[1], text.strip()))
                if first is None and "error" in loc[1].lower():
                    first = (chunk, ln, text.strip(), loc[1])
                continue
        if s and not set(s) <= {"="}:
            mapped.append(raw)
    return "\n".join(mapped), first


_STAGE_KW = {"vertex": "vertex_shader", "fragment": "fragment_shader", "geometry": "geometry_shader"}


@dataclass(frozen=True)
class ProgramKey:
    digest: str


PROGRAM_CACHE_LIMIT = 64
"""Compiled programs kept per context (least recently used beyond it are released). A slider over
``march_steps`` or ``wavelengths`` compiles a program per value: memory stays bounded."""

_cache: dict[int, "OrderedDict[str, object]"] = {}   # id(ctx) -> {source digest: program}, LRU order
stats = {"compiled": 0, "cache_hits": 0, "evicted": 0}
_evict_hooks: list = []   # fn(ctx, program) before an evicted program is released


def on_evict(fn):
    """Register ``fn(ctx, program)``, called before a cached program is released (so that vertex
    arrays made for it can be dropped). Returns ``fn``."""
    if fn not in _evict_hooks:
        _evict_hooks.append(fn)
    return fn


def _store(ctx, key, prog):
    """Cache ``prog``; release the least recently used programs beyond PROGRAM_CACHE_LIMIT that no
    GL work in progress on ``ctx`` may still hold (none is evicted while its block runs)."""
    per_ctx = _cache.setdefault(id(ctx), OrderedDict())
    per_ctx[key] = prog
    _used[id(prog)] = context.generation(ctx)
    over = len(per_ctx) - PROGRAM_CACHE_LIMIT
    if over <= 0:
        return
    busy = context.generation(ctx)
    for k in list(per_ctx)[:over]:
        old = per_ctx[k]
        if _used.get(id(old)) == busy:          # used by the frame (or evaluate call) now running
            continue
        del per_ctx[k]
        _release_program(ctx, old)


def _release_program(ctx, prog):
    for rk in [rk for rk, v in list(_requests.items()) if v[1] is prog]:   # list(): one step, thread-safe
        del _requests[rk]
    _used.pop(id(prog), None)
    for fn in list(_evict_hooks):
        fn(ctx, prog)
    with contextlib.suppress(Exception):
        prog.release()
    stats["evicted"] += 1


def _lookup(ctx, key):
    per_ctx = _cache.get(id(ctx))
    if per_ctx is None or key not in per_ctx:
        return None
    per_ctx.move_to_end(key)
    prog = per_ctx[key]
    _used[id(prog)] = context.generation(ctx)
    stats["cache_hits"] += 1
    return prog


_used: dict = {}   # id(program) -> context.generation() of its last use


def cached_programs(ctx=None) -> int:
    """How many compiled programs glfx keeps for ``ctx`` (default: the default context)."""
    return len(_cache.get(id(context.get(ctx)), ()))


def build_sources(vertex: str, fragment: str | None = None, geometry: str | None = None,
                  defines=None) -> dict[str, Expanded]:
    """Expand each given stage with the same defines."""
    d = dict(defines or {})
    stages = {"vertex": expand(vertex, {**d, "GLFX_STAGE_VERTEX": True})}
    if fragment:
        stages["fragment"] = expand(fragment, {**d, "GLFX_STAGE_FRAGMENT": True})
    if geometry:
        stages["geometry"] = expand(geometry, {**d, "GLFX_STAGE_GEOMETRY": True})
    return stages


def compile_stages(ctx, stages: dict[str, Expanded], varyings=()):
    """Compile and link already expanded stages, cached per context by their text (LRU)."""
    h = hashlib.sha1()
    for k in sorted(stages):
        h.update(k.encode() + b"\0" + stages[k].text.encode() + b"\0")
    h.update(repr(tuple(varyings)).encode())
    key = h.hexdigest()
    with context.use(ctx):
        prog = _lookup(ctx, key)
        if prog is not None:
            return prog
        kwargs = {_STAGE_KW[k]: v.text for k, v in stages.items()}
        if varyings:
            kwargs["varyings"] = list(varyings)
        try:
            prog = ctx.program(**kwargs)
        except Exception as e:  # moderngl.Error carries the driver log in its text
            raise _shader_error(str(e), stages) from None
        stats["compiled"] += 1
        _store(ctx, key, prog)
        return prog


def program(ctx, vertex: str, fragment: str | None = None, geometry: str | None = None,
            defines=None, varyings=()):
    """Compile (or fetch from the cache) a program made of the named stage files.

    Parameters
    ----------
    ctx : moderngl.Context
    vertex, fragment, geometry : str
        Stage files under ``shaders/`` (``"programs/surface.vert"``); ``fragment`` may be
        ``None`` for transform feedback.
    defines : dict, optional
        Compile-time features and modes, inserted after ``#version``.
    varyings : sequence of str
        Transform-feedback outputs.

    A repeated request skips the expansion too: it is remembered by (stage names, defines,
    overrides) and reused while none of the chunk files it read has changed on disk.
    """
    with context.use(ctx):
        try:
            dkey = tuple(sorted((defines or {}).items()))
            key = (id(ctx), str(SHADER_ROOT), vertex, fragment, geometry, dkey, tuple(varyings),
                   tuple(sorted((k, hash(v)) for k, v in _overrides.items())))
            hash(key)
        except TypeError:  # an unhashable define value: no shortcut
            key = None
        hit = _requests.get(key) if key is not None else None
        if hit is not None and all(_mtime(f) == t for f, t in hit[0]):  # ~2 us per chunk file
            prog = _lookup(ctx, hit[2])
            if prog is hit[1]:
                return prog
        stages = build_sources(vertex, fragment, geometry, defines)
        prog = compile_stages(ctx, stages, varyings)
        if key is not None:
            files = {str(SHADER_ROOT / c) for st in stages.values() for c in st.chunks if c not in _overrides}
            digest = next(k for k, v in list(_cache[id(ctx)].items()) if v is prog)
            _requests[key] = (tuple((f, _mtime(f)) for f in sorted(files) if os.path.isfile(f)), prog, digest)
        return prog


_requests: dict = {}  # program() arguments -> (((chunk file path, mtime), ...), program, digest)


def _mtime(path: str) -> int:
    try:
        return os.stat(path).st_mtime_ns
    except OSError:
        return -1


def compute(ctx, name: str, defines=None):
    """Compile (or fetch from the cache) the compute shader in stage file ``name``.

    A repeated request skips the expansion too, as :func:`program` (about 1.4 ms a frame for the
    layered mode's resolve pass)."""
    try:
        req = (id(ctx), str(SHADER_ROOT), "compute", name, tuple(sorted((defines or {}).items())),
               tuple(sorted((k, hash(v)) for k, v in _overrides.items())))
        hash(req)
    except TypeError:  # an unhashable define value: no shortcut
        req = None
    with context.use(ctx):
        hit = _requests.get(req) if req is not None else None
        if hit is not None and all(_mtime(f) == t for f, t in hit[0]):
            prog = _lookup(ctx, hit[2])
            if prog is hit[1]:
                return prog
        stage = expand(name, defines)
        key = hashlib.sha1(b"compute\0" + stage.text.encode()).hexdigest()
        prog = _lookup(ctx, key)
        if prog is None:
            try:
                prog = ctx.compute_shader(stage.text)
            except Exception as e:  # noqa: BLE001
                raise _shader_error("compute_shader\n" + str(e), {"compute": stage}) from None
            stats["compiled"] += 1
            _store(ctx, key, prog)
        if req is not None:
            files = {str(SHADER_ROOT / c) for c in stage.chunks if c not in _overrides}
            _requests[req] = (tuple((f, _mtime(f)) for f in sorted(files) if os.path.isfile(f)), prog, key)
        return prog


def _shader_error(text: str, stages) -> ShaderError:
    entries: list = []
    log, first = _map_log(text, stages, entries)
    kind = "link" if "link" in text.lower() and first is None else "compile"
    if first:
        chunk, ln, src, msg = first
        head = f"GLSL {kind} error in {chunk}, line {ln}: {msg}\n    {ln} | {src}"
        head += _previous_line_hint(stages, chunk, ln, msg)
        err = ShaderError(head + "\n\nfull log:\n" + log, chunk=chunk, line=ln, source_line=src, log=log)
    else:
        err = ShaderError(f"GLSL {kind} error:\n{log}", log=log)
    err.entries = entries      # (chunk, line, message, source line) of each located log line
    return err


def _previous_line_hint(stages, chunk, ln, msg) -> str:
    """A parser reports a missing ';' on the line AFTER it: quote that line too, with a hint."""
    if "syntax error" not in msg:
        return ""
    for st in stages.values():
        lines = st.text.splitlines()
        for i, (c, l) in enumerate(st.origin):
            if (c, l) != (chunk, ln):
                continue
            j = i - 1
            while j >= 0 and (not lines[j].strip() or lines[j].strip().startswith("//")):
                j -= 1
            if j < 0 or st.origin[j][0] != chunk:
                return ""
            prev = lines[j].split("//")[0].rstrip()
            if prev and not prev.endswith((";", "{", "}", ",", "(")) and not prev.lstrip().startswith("#"):
                return (f"\n    {st.origin[j][1]} | {lines[j].strip()}\n"
                        f"hint: line {st.origin[j][1]} does not end in ';': the parser only notices on the next line")
            return ""
    return ""


def forget(ctx, release: bool = True) -> None:
    """Drop the cached programs of ``ctx``, releasing them unless ``release`` is false (a lost
    context). :func:`glfx.context.close` calls it."""
    for k in [k for k in list(_requests) if k[0] == id(ctx)]:
        _requests.pop(k, None)
    for prog in list(_cache.pop(id(ctx), {}).values()):
        _used.pop(id(prog), None)
        if release:
            with contextlib.suppress(Exception):
                prog.release()


context.on_close(forget)


# ----------------------------------------------------------------------------- function index

_FUNC = re.compile(
    r"^[ \t]*(?P<ret>float|int|uint|bool|vec[234]|ivec[234]|uvec[234]|bvec[234]|mat[234])\s+"
    r"(?P<name>[A-Za-z_]\w*)\s*\((?P<params>[^)]*)\)\s*\{", re.M)


@dataclass(frozen=True)
class FunctionSig:
    """A GLSL function found in a chunk: where it lives, its return type and parameters."""
    name: str
    chunk: str
    ret: str
    params: tuple  # ((type, name), ...)


_functions_cache: dict = {}


def functions() -> dict[str, FunctionSig]:
    """Every top-level function defined in ``shaders/**/*.glsl`` (overrides applied).

    Parsed again only when a chunk file changes (modification time or size) or an override does:
    ``glsl.evaluate`` asks on every call."""
    files = [p for p in SHADER_ROOT.rglob("*.glsl") if p.is_file()]
    stats = [(p.as_posix(), p.stat()) for p in files]
    key = (str(SHADER_ROOT), tuple(sorted((n, st.st_mtime_ns, st.st_size) for n, st in stats)),
           tuple(sorted((k, hash(v)) for k, v in _overrides.items())))
    if key not in _functions_cache:
        _functions_cache.clear()
        _functions_cache[key] = _parse_functions(sorted(p.relative_to(SHADER_ROOT).as_posix() for p in files))
    return dict(_functions_cache[key])


def _parse_functions(names) -> dict[str, FunctionSig]:
    found: dict[str, FunctionSig] = {}
    for name in names:
        _, text = source(name)
        text = re.sub(r"//[^\n]*", "", text)
        text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
        for m in _FUNC.finditer(text):
            params = []
            for p in m.group("params").split(","):
                toks = [t for t in p.replace("\n", " ").split() if t not in ("in", "const", "highp", "mediump", "lowp")]
                if not toks or toks == ["void"]:
                    continue
                if len(toks) != 2 or toks[0] in ("out", "inout"):
                    params = None
                    break
                params.append((toks[0], toks[1]))
            if params is None:
                continue
            found.setdefault(m.group("name"), FunctionSig(m.group("name"), name, m.group("ret"), tuple(params)))
    return found
