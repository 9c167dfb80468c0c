"""A student's file, composed into the chunk it replaces; and the stand-ins for the others.

The student writes only the assigned functions. Whatever else the chunk holds (dispatchers
such as ``fresnel()`` chosen by a define, the slide's variants) is the chunk's *support*: glfx's
chunk read through the one source reader with its comments removed, the assigned functions
blanked out and the functions one edit from the answer (``Assignment.derived``) redefined in
terms of the assigned ones. The composed text is the student's checked code first (comments
removed, so its lines keep their numbers in compile errors), then ``#undef`` of every macro it
defined (so they reach no other chunk), then the support. Nothing of glfx's own definitions of
the assigned functions, nor the formulas in its comments, reaches the process that compiles a
submission; signatures come from the scaffold.

The composition is installed as a *sealed* override (:func:`glfx.shaderlib.override` with
``includes``): the assignment's include allow-list is enforced again where includes are resolved.

:func:`standin` is the chunk of an assignment that is not the one being graded: the scaffold's
signatures with the bodies of ``Assignment.standins`` and the same support.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from .. import shaderlib
from ..errors import ShaderError
from .source import StudentFile, SubmissionError  # noqa: F401  (SubmissionError: public here too)

_HEAD = re.compile(r"^[ \t]*(?:highp\s+|mediump\s+|lowp\s+)?[A-Za-z_]\w*\s+([A-Za-z_]\w*)\s*\(([^;{)]*)\)\s*\{", re.M)
_TOKEN = re.compile(r"[A-Za-z_]\w*|\d+\.?\d*(?:[eE][+-]?\d+)?[fF]?|\.\d+(?:[eE][+-]?\d+)?[fF]?|\S")
_NOT_FUNCTIONS = ("if", "for", "while", "switch", "return")


@dataclass(frozen=True)
class Composition:
    """The composed chunk and how its lines map back.

    Attributes
    ----------
    chunk : str
        The chunk it overrides (``"optics/fresnel.glsl"``).
    text : str
        Composed GLSL source.
    display : str
        The student's file as compile errors name it.
    student_lines : int
        Lines 1..student_lines of ``text`` are the student's file.
    includes : tuple of str
        The chunks it may include (the sealed override's allow-list).
    assignment : str
        The assignment's name (the other assignments' chunks get stand-ins beside it).
    untouched : tuple of str
        Assigned functions whose bodies are still the scaffold's placeholder.
    """
    chunk: str
    text: str
    display: str
    student_lines: int
    includes: tuple = ()
    assignment: str = ""
    untouched: tuple = ()

    def where(self, line: int) -> tuple[str, int]:
        """``(file, line)`` of a line of the composed text."""
        if line <= self.student_lines:
            return self.display, line
        return f"glfx's support code for {self.chunk}", line - self.student_lines

    def install(self) -> None:
        """Apply it as the sealed override of :attr:`chunk`."""
        shaderlib.override(self.chunk, self.text, display=self.display, includes=self.includes)


# ----------------------------------------------------------------------------- reading functions

def code_of(text: str) -> str:
    """``text`` through the one reader: normalised, comments blanked."""
    return shaderlib.mask_comments(shaderlib.normalise_source(text))[0]


def _spans(code: str) -> dict:
    spans: dict = {}
    for m in _HEAD.finditer(code):
        if m.group(1) in _NOT_FUNCTIONS:
            continue
        depth, i = 0, m.end() - 1
        while i < len(code):
            depth += {"{": 1, "}": -1}.get(code[i], 0)
            if depth == 0:
                break
            i += 1
        spans.setdefault(m.group(1), []).append((m.start(), i + 1, m.end()))
    return spans


def function_spans(text: str) -> dict:
    """``{name: [(start, end), ...]}`` character spans of top-level function definitions."""
    return {k: [(a, b) for a, b, _ in v] for k, v in _spans(code_of(text)).items()}


def signatures(text: str) -> dict:
    """``{name: "ret name(params)"}`` of the functions defined in ``text`` (whitespace normalised)."""
    code = code_of(text)
    out = {}
    for m in _HEAD.finditer(code):
        if m.group(1) not in _NOT_FUNCTIONS:
            out.setdefault(m.group(1), " ".join(code[m.start():m.end() - 1].split()))
    return out


def body_tokens(text: str, name: str) -> tuple | None:
    """The tokens of the body of function ``name`` in ``text`` (comments ignored), or None."""
    code = code_of(text)
    sp = _spans(code).get(name)
    if not sp:
        return None
    _, end, body = sp[0]
    return tuple(_TOKEN.findall(code[body:end - 1]))


def _blank(code: str, spans) -> str:
    chars = list(code)
    for a, b in spans:
        for i in range(a, b):
            if chars[i] != "\n":
                chars[i] = " "
    return "".join(chars)


def _compact(code: str) -> str:
    """Blank lines, trailing spaces and repeated ``#include`` lines dropped (the support has no
    line a student must find, and reads the same from glfx's chunk or a student edition's)."""
    out, seen = [], set()
    for ln in code.split("\n"):
        ln = ln.rstrip()
        key = " ".join(ln.split())
        if not ln.strip() or (key.startswith("#include") and key in seen):
            continue
        seen.add(key)
        out.append(ln + "\n")
    return "".join(out)


# ----------------------------------------------------------------------------- the pieces

def chunk_source(chunk: str) -> str:
    """glfx's text of ``chunk`` on disk, ignoring any override."""
    return shaderlib.chunk_path(chunk).read_text()


def reference_source(chunk: str) -> str:
    """glfx's own text of ``chunk`` (the reference solution), ignoring any override.

    Read by the lecturer's side only (expected results, the keys that say they are current);
    nothing composed for a submission contains it."""
    return chunk_source(chunk)


def reference_submission(assignment) -> str:
    """glfx's own answer written as a student would submit it: the reference chunk's includes and
    its assigned functions (comments kept), nothing of the support. Lecturer side only (the
    benchmark, the calibration, the tests)."""
    text = shaderlib.normalise_source(reference_source(assignment.chunk))
    code = shaderlib.mask_comments(text)[0]
    keep = [(a, b) for name, sp in _spans(code).items() if name in assignment.functions for a, b, _ in sp]
    lines = [ln for ln in code.split("\n") if ln.lstrip().startswith("#include")]
    return "".join(ln.strip() + "\n" for ln in lines) + "\n" + "\n\n".join(text[a:b] for a, b in sorted(keep)) + "\n"


def scaffold_signatures(assignment) -> dict:
    """``{function: "ret name(params)"}`` of the assigned functions as the scaffold declares them."""
    return signatures(assignment.scaffold.read_text())


def support(assignment, drop=()) -> str:
    """The chunk's support: what it holds besides the assigned functions, comment-free.

    Parameters
    ----------
    assignment : Assignment
    drop : collection of str
        More functions to leave out (those the student's file defines itself).
    """
    code = code_of(chunk_source(assignment.chunk))
    names = set(assignment.functions) | set(assignment.derived) | set(drop)
    spans = [(a, b) for name, sp in _spans(code).items() if name in names for a, b, _ in sp]
    derived = "".join(text for name, text in assignment.derived.items() if name not in drop)
    return _compact(_blank(code, spans)) + derived


def standin(assignment) -> str:
    """The chunk of ``assignment`` while another assignment is graded: the assigned functions
    with their documented stand-in bodies (``Assignment.standins``), then the support."""
    sigs = scaffold_signatures(assignment)
    heads = [f"{sigs[f]} {{ {assignment.standins[f]} }}\n" for f in assignment.functions]
    return "".join(heads) + support(assignment)


def standins(name: str) -> dict:
    """``{chunk: text}`` of the stand-ins of every assignment except ``name``."""
    from .registry import ASSIGNMENTS
    return {a.chunk: standin(a) for a in ASSIGNMENTS.values() if a.name != name}


def compose(assignment, student: StudentFile) -> Composition:
    """The student's functions in place of glfx's in ``assignment.chunk``.

    Parameters
    ----------
    assignment : Assignment
    student : StudentFile
        The checked file (:func:`glfx.grading.source.load`).
    """
    body = student.code if student.code.endswith("\n") else student.code + "\n"
    n = body.count("\n")
    undef = "".join(f"#undef {m}\n" for m in student.macros)
    defined = set(_spans(student.code))
    scaffold = assignment.scaffold.read_text()
    untouched = tuple(f for f in assignment.functions
                      if f in defined and body_tokens(student.code, f) == body_tokens(scaffold, f))
    text = body + undef + support(assignment, drop=defined)
    return Composition(assignment.chunk, text, student.display, n, tuple(assignment.includes), assignment.name,
                       untouched)


def compose_text(assignment, text: str, display: str, *, forbid=()) -> Composition:
    """:func:`compose` of source text (checked as a submission is)."""
    from .source import check
    return compose(assignment, check(text, display, includes=assignment.includes, forbid=forbid))


def missing_functions(assignment, student_text: str) -> list:
    """Assigned functions the student's file does not define, with the expected signature."""
    ref = scaffold_signatures(assignment)
    have = signatures(student_text)
    return [(f, ref.get(f, f)) for f in assignment.functions if f not in have]


def _types(sig: str) -> str:
    inner = sig[sig.index("(") + 1:sig.rindex(")")]
    params = [re.sub(r"\b(in|const|highp|mediump|lowp)\s+", "", p).split() for p in inner.split(",") if p.strip()]
    return sig.split()[0] + "(" + ",".join(p[0] for p in params if p) + ")"


def signature_mismatches(assignment, student_text: str) -> list:
    """``(function, expected, found)`` where the student changed an assigned function's return or
    parameter types (parameter names may differ: arguments are passed by position)."""
    ref = scaffold_signatures(assignment)
    have = signatures(student_text)
    return [(f, ref[f], have[f]) for f in assignment.functions
            if f in have and f in ref and _types(have[f]) != _types(ref[f])]


# ----------------------------------------------------------------------------- compile errors

def _quote_students(comp, entries):
    """The driver's located log lines: the student's own lines quoted, glfx's only named."""
    out = []
    for chunk, line, msg, text in entries:
        if chunk == comp.display:
            where, ln = comp.where(line)
            out.append(f"{where}:{ln}: {msg}")
            if where == comp.display:
                out.append(f"    {ln} | {text}")
        else:
            out.append(f"{_glfx(chunk)}:{line}: {msg}")
    return out


def _glfx(chunk: str) -> str:
    return chunk if chunk.startswith("glfx's") else f"glfx's {chunk}"


def explain(err: ShaderError, comp: Composition) -> str:
    """A compile error in words a student can act on, naming their file and line.

    Only lines of the student's own file are quoted; a line of glfx's (the support code, another
    chunk of the program) is named by chunk and number, never shown."""
    lines = []
    first = str(err).splitlines()[0] if str(err) else ""
    if err.chunk == comp.display and err.line:
        where, ln = comp.where(err.line)
        msg = first.split(": ", 1)[-1] if ": " in first else first
        msg = re.sub(r"^GLSL (compile|link) error in [^,]+, line \d+: ", "", msg)
        lines.append(f"{where}:{ln}: {msg}")
        if where == comp.display and err.source_line is not None:
            lines.append(f"    {ln} | {err.source_line}")
        if "unexpected" in msg or "syntax error" in msg:
            prev = _line_before(comp, err.line)
            if prev is not None and where == comp.display:
                lines.append(f"    {prev[0]} | {prev[1].strip()}")
                lines.append(f"    (line {prev[0]} does not end in ';': a syntax error is reported at the first "
                             "token that cannot follow, here on the next line)")
            else:
                lines.append("    (a syntax error is reported at the first token that cannot follow; the mistake "
                             "may be at the end of the line before, such as a missing ';')")
        if where != comp.display:
            lines.append("    (this line of glfx's code calls your functions: check their names and "
                         "signatures against the scaffold)")
    elif "unresolved reference" in str(err):
        names = re.findall(r"unresolved reference to function `(\w+)'", str(err))
        lines.append(f"your file does not link: {', '.join(dict.fromkeys(names)) or 'a function'} is declared but "
                     "defined nowhere your file is compiled (only your own functions and the chunks you may include "
                     "exist there: give every function you call a body)")
    elif "Transform feedback varying" in str(err):
        lines.append("the compiler removed your function's result: it never returns a value, as after an "
                     "endless loop such as for (;;) { } with no break or return inside")
    elif err.chunk is not None and err.chunk != comp.display:
        msg = re.sub(r"^GLSL (compile|link) error in [^,]+, line \d+: ", "", first)
        lines.append(f"{_glfx(err.chunk)}, line {err.line}: {msg}")
        lines.append("    (the error is in glfx's code that uses your file: check your functions' names, "
                     "signatures and macros against the scaffold)")
    else:
        lines.append(re.sub(r"\n.*", "", first) or "the GLSL compiler rejected your file")
    entries = getattr(err, "entries", None)
    if entries:
        lines += ["", "compiler log:"] + ["    " + ln for ln in _quote_students(comp, entries[:24])]
        if len(entries) > 24:
            lines.append(f"    ... ({len(entries) - 24} more lines)")
    else:                    # nothing located (a link error): the driver's own words, which quote no source
        raw = [ln.strip() for ln in (err.log or "").splitlines() if re.search(r"error|warning", ln, re.I)]
        if raw:
            lines += ["", "compiler log:"] + ["    " + ln for ln in raw[:12]]
    return "\n".join(lines)


def _line_before(comp, line):
    """``(number, text)`` of the last code line before ``line`` if it lacks a ';' (else None)."""
    text = comp.text.split("\n")
    j = line - 2
    while j >= 0 and not text[j].strip():
        j -= 1
    if j < 0 or j >= comp.student_lines:
        return None
    code = text[j].rstrip()
    if not code or code.endswith((";", "{", "}", ",", "(")) or code.lstrip().startswith("#"):
        return None
    return j + 1, text[j]
