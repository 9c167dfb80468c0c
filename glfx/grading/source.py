"""A student's file: found in the submission, read once, and checked before anything compiles it.

Everything downstream (the composed chunk, the compile step, every test child, the student
edition) sees the text this module returns, read through glfx's one source reader
(:func:`glfx.shaderlib.normalise_source` then :func:`glfx.shaderlib.mask_comments`): the BOM is
dropped, every line break is ``\\n``, continuations are joined, comments are blanked. The checks
below run on exactly that text, and the driver compiles exactly that text, so a line break, a
continuation or a comment cannot mean one thing to the check and another to the compiler.

What a submission may contain outside comments: GLSL code in printable ASCII, ``#define`` and
``#undef`` of its own macros, and ``#include "name"`` of the chunks its assignment allows (the
include is also enforced where it is resolved, :func:`glfx.shaderlib.override`). Everything else
is refused with a message naming the file, the line and the reason: ``#line`` (it renumbers what
the compiler reports), ``#pragma``, ``#extension``, ``#version``, conditional compilation
(``#if``/``#ifdef``/...: it would let a file behave differently in the grader's programs than in
its own checks), ``#error``, unknown directives, token pasting (``##``), a stray backslash, a
``"`` outside an include, a character outside printable ASCII, a ``/*`` never closed, and the
identifiers the lecturer forbids (``[grading] forbid`` in the public test file).

Files are found without following symbolic links, and a link, a folder, a device or a FIFO in
place of the student's file is refused: a submission can never make the grader read a file of
the grader's.
"""
from __future__ import annotations

import os
import re
import stat
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path

from .. import shaderlib

MAX_BYTES = 64 * 1024
RESERVED_MACRO_PREFIXES = ("GL_", "gl_", "__", "GLFX_")
_IDENT = re.compile(r"[A-Za-z_]\w*")
_DIRECTIVE = re.compile(r"^[ \t]*#[ \t]*(\S*)(.*)$")
_QUOTED = re.compile(r'^[ \t]*"([^"]*)"[ \t]*$')
_PRINTABLE = set(chr(c) for c in range(0x20, 0x7f)) | {"\t", "\n"}
_IGNORED_DIRS = {"__MACOSX", ".git", ".svn", ".hg", "__pycache__"}

REFUSED = {
    "line": "#line renumbers the lines the compiler reports",
    "pragma": "#pragma gives orders to the compiler",
    "extension": "#extension changes the language (for example GL_ARB_shading_language_include)",
    "version": "#version belongs to the program that includes your file, not to your file",
    "if": "conditional compilation would let your file behave differently in the grader's programs "
          "than in its own checks",
    "error": "#error stops every compile of your file",
}
for _d in ("ifdef", "ifndef", "elif", "else", "endif"):
    REFUSED[_d] = REFUSED["if"]


class SubmissionError(ValueError):
    """The submitted file cannot be used at all; the message says why, naming the file and line."""


@dataclass(frozen=True)
class StudentFile:
    """A student's file after reading and checking.

    Attributes
    ----------
    display : str
        How messages and compile errors name it (its name inside the submission).
    text : str
        The normalised text (see :func:`glfx.shaderlib.normalise_source`).
    code : str
        ``text`` with comments blanked: what the compiler is given.
    macros : tuple of str
        The names it ``#define``s, undefined again after it (so they reach no other chunk).
    notes : tuple of str
        What the reader noticed but accepted (a file found under another name).
    """
    display: str
    text: str
    code: str
    macros: tuple = ()
    notes: tuple = field(default_factory=tuple)

    @property
    def lines(self) -> int:
        return self.text.count("\n")


# ----------------------------------------------------------------------------- finding

def _walk(root: Path):
    """``(relative posix name, lstat)`` of every entry under ``root``, links never followed."""
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        links = [d for d in dirnames if os.path.islink(os.path.join(dirpath, d))]
        dirnames[:] = sorted(d for d in dirnames if d not in links and d not in _IGNORED_DIRS and not d.startswith("."))
        for name in sorted(filenames + links):
            p = Path(dirpath) / name
            try:
                yield p.relative_to(root).as_posix(), os.lstat(p)
            except OSError:
                continue


def find(assignment, submission_dir) -> tuple[Path, str, str]:
    """The student's file in a submission folder: ``(path, display name, note)``.

    The file named ``assignment.student_file`` (at the top, else the shallowest one below), else
    the only ``.glsl`` file, with a note naming it. Raises :class:`SubmissionError` when there is
    none, when several ``.glsl`` files could be meant, or when the file is a link or not a file.
    """
    root = Path(submission_dir)
    want = assignment.student_file
    if not root.is_dir():
        raise SubmissionError(f"the submission folder {root} does not exist")
    entries = list(_walk(root))
    exact = sorted((rel for rel, _ in entries if Path(rel).name == want), key=lambda r: (r.count("/"), r))
    glsl = [rel for rel, st in entries if rel.endswith(".glsl")]
    pick = exact[0] if exact else (glsl[0] if len(glsl) == 1 else None)
    if pick is None:
        if glsl:
            raise SubmissionError(f"the submission has no {want}, and several .glsl files ({', '.join(glsl[:6])}"
                                  f"{', ...' if len(glsl) > 6 else ''}): submit one file named {want}")
        held = [rel for rel, _ in entries][:6]
        raise SubmissionError(f"{want} is missing: the submission must contain the file {want}"
                              + (f" (it holds {', '.join(held)})" if held else " (it is empty)"))
    st = dict(entries)[pick]
    if stat.S_ISLNK(st.st_mode):
        raise SubmissionError(f"{pick} is a symbolic link: submit the file itself, not a link to it")
    if not stat.S_ISREG(st.st_mode):
        raise SubmissionError(f"{pick} is not a regular file: submit the .glsl file itself")
    note = "" if pick == want else (f"using {pick}" if Path(pick).name == want else
                                     f"no {want} in the submission: grading {pick} instead (name it {want})")
    return root / pick, pick, note


# ----------------------------------------------------------------------------- reading

def read(path, display: str | None = None) -> str:
    """The file's text, decoded as UTF-8 (a leading BOM allowed): size, kind and encoding checked.

    The file is opened without following a link, so a link placed after :func:`find` looked is
    refused too."""
    p = Path(path)
    display = display or p.name
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise SubmissionError(f"{display} is missing: the submission must contain the file {display}") from None
    except OSError as e:
        raise SubmissionError(f"{display} cannot be opened ({e.strerror}): submit the file itself, "
                              "not a link to it") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise SubmissionError(f"{display} is not a regular file: submit the .glsl file itself")
        if st.st_size > MAX_BYTES:
            raise SubmissionError(f"{display} is {st.st_size} bytes; the limit is {MAX_BYTES} bytes")
        with os.fdopen(fd, "rb") as f:
            fd = None
            data = f.read(MAX_BYTES + 1)
    finally:
        if fd is not None:
            os.close(fd)
    if len(data) > MAX_BYTES:
        raise SubmissionError(f"{display} is more than {MAX_BYTES} bytes; the limit is {MAX_BYTES} bytes")
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        raise SubmissionError(f"{display} is saved as UTF-16: save it as UTF-8 (plain text)")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SubmissionError(f"{display} is not UTF-8 text (byte {e.start}); save it as plain text") from None
    if "\0" in text:
        raise SubmissionError(f"{display} contains NUL bytes; save it as plain text")
    return text


# ----------------------------------------------------------------------------- checking

def _char_name(c: str) -> str:
    return f"U+{ord(c):04X} {unicodedata.name(c, 'control character')}"


def _refuse(display, line, what, why):
    raise SubmissionError(f"{display}:{line}: {what} is not allowed in a submission: {why}")


def _directive(display, i, bare, allowed, macros):
    m = _DIRECTIVE.match(bare)
    word, rest = m.group(1), m.group(2)
    name = _IDENT.match(word)
    if not word:
        return                                           # the null directive '#'
    if name is None or name.end() != len(word):
        _refuse(display, i, f"'#{word}'", "it is not a preprocessor directive GLSL knows (a GNU line marker?)")
    word = name.group(0)
    if word == "include":
        q = _QUOTED.match(rest)
        if q is None:
            _refuse(display, i, f"#include {rest.strip()}", "write the chunk's name in quotes, as in "
                    "#include \"common/constants.glsl\" (no macros, no <...>)")
        inc = q.group(1)
        try:
            shaderlib.check_chunk_name(inc)
        except Exception:
            _refuse(display, i, f"#include \"{inc}\"", "name a chunk by its path under glfx's shaders/ folder "
                    "(no /, ./ or .. at the start)")
        if inc not in allowed:
            _refuse(display, i, f"#include \"{inc}\"", "this assignment's file may include only "
                    + (", ".join(f'"{a}"' for a in sorted(allowed)) or "no chunk at all"))
        return
    if word in ("define", "undef"):
        mm = _IDENT.match(rest.strip())
        if mm is None:
            _refuse(display, i, f"#{word}{rest}", "a macro needs a name")
        if mm.group(0).startswith(RESERVED_MACRO_PREFIXES):
            _refuse(display, i, f"the macro name {mm.group(0)}", "names starting with GL_, gl_, __ or GLFX_ "
                    "are reserved for GLSL and glfx")
        if word == "define":
            macros.append(mm.group(0))
        return
    _refuse(display, i, f"#{word}", REFUSED.get(word, "it is not a directive a submission needs"))


def check(text: str, display: str, *, includes=(), forbid=(), notes=()) -> StudentFile:
    """Check a student's file and return what the compiler will be given.

    Parameters
    ----------
    text : str
        The decoded file (see :func:`read`).
    display : str
        Its name in messages.
    includes : collection of str
        The chunks it may ``#include`` (the assignment's allow-list).
    forbid : collection of str
        Identifiers it may not use (built-ins such as ``refract``), as code or inside its macros.
    notes : sequence of str
        Carried into the result.

    Raises
    ------
    SubmissionError
        With the file, the line and the reason for the first problem found.
    """
    text = shaderlib.normalise_source(text)
    if not text.strip():
        raise SubmissionError(f"{display} is empty: write the functions of the scaffold in it")
    code, open_at = shaderlib.mask_comments(text)
    if open_at is not None:
        raise SubmissionError(f"{display}:{open_at}: this /* comment is never closed (add */)")
    if not code.strip():
        raise SubmissionError(f"{display} is empty: it holds only comments; write the functions of the scaffold")
    allowed, forbid, macros = set(includes), set(forbid), []
    for i, bare in enumerate(code.split("\n")[:-1], 1):
        odd = next((c for c in bare if c not in _PRINTABLE), None)
        if odd is not None:
            _refuse(display, i, f"the character {_char_name(odd)}", "outside comments GLSL is plain ASCII")
        if "\\" in bare:
            _refuse(display, i, "a backslash", "GLSL has no use for one outside a line continuation")
        directive = bare.lstrip().startswith("#")
        if directive:
            _directive(display, i, bare, allowed, macros)
        if '"' in bare and not (directive and _DIRECTIVE.match(bare).group(1) == "include"):
            _refuse(display, i, 'a "', "GLSL has no strings; quotes belong to #include only")
        if "##" in bare:
            _refuse(display, i, "token pasting (##)", "it can build names the checks cannot see")
        for m in _IDENT.finditer(bare):
            if m.group(0) in forbid:
                _refuse(display, i, f"{m.group(0)}", "this assignment asks you to write it yourself (the lecturer "
                        f"forbids: {', '.join(sorted(forbid))})")
    return StudentFile(display, text, code, tuple(dict.fromkeys(macros)), tuple(n for n in notes if n))


def load(assignment, submission_dir, *, forbid=()) -> StudentFile:
    """Find, read and check the student's file of ``assignment`` in ``submission_dir``."""
    path, display, note = find(assignment, submission_dir)
    return check(read(path, display), display, includes=assignment.includes, forbid=forbid, notes=(note,))


def load_file(assignment, path, display: str | None = None, *, forbid=()) -> StudentFile:
    """Read and check one file (a scaffold, or a student's file given by its path)."""
    p = Path(path)
    if p.is_symlink():
        raise SubmissionError(f"{display or p.name} is a symbolic link: give the file itself")
    return check(read(p, display), display or p.name, includes=assignment.includes, forbid=forbid)
