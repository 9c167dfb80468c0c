"""A student's file, composed into the chunk it replaces.

The student writes only the assigned functions; the rest of glfx's chunk (dispatchers such as
``fresnel()``, helpers, other functions) is kept. The composed text is the student's file
first, so its lines keep their numbers in compile errors, then the reference chunk with the
student's functions blanked out (line count kept, so its lines map back too).

A student file may include only chunks of glfx's shader library: no absolute paths and no
``..``, so a submission can never pull a grader's file into a compile log.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .. import shaderlib
from ..errors import ShaderError

MAX_BYTES = 64 * 1024
_INCLUDE = re.compile(r'^\s*#\s*include\b(.*)$', re.M)
_QUOTED = re.compile(r'^\s*"([^"]+)"\s*$')
_HEAD = re.compile(r"^[ \t]*(?:highp\s+|mediump\s+|lowp\s+)?[A-Za-z_]\w*\s+([A-Za-z_]\w*)\s*\(([^;{)]*)\)\s*\{", re.M)


class SubmissionError(ValueError):
    """The submitted file cannot be used at all (missing, too large, not text, bad include)."""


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
    """
    chunk: str
    text: str
    display: str
    student_lines: int

    def where(self, line: int) -> tuple[str, int]:
        """``(file, line)`` of a line of the composed text."""
        if line <= self.student_lines:
            return self.display, line
        return f"glfx's {self.chunk}", line - self.student_lines


def _mask_comments(text: str) -> str:
    """``text`` with comments replaced by spaces (newlines kept), so offsets stay valid."""
    def blank(m):
        return re.sub(r"[^\n]", " ", m.group(0))
    return re.sub(r"//[^\n]*|/\*.*?\*/", blank, text, flags=re.S)


def function_spans(text: str) -> dict:
    """``{name: [(start, end), ...]}`` character spans of top-level function definitions."""
    masked = _mask_comments(text)
    spans: dict = {}
    for m in _HEAD.finditer(masked):
        if m.group(1) in ("if", "for", "while", "switch", "return"):
            continue
        depth, i = 0, m.end() - 1
        while i < len(masked):
            depth += {"{": 1, "}": -1}.get(masked[i], 0)
            if depth == 0:
                break
            i += 1
        spans.setdefault(m.group(1), []).append((m.start(), i + 1))
    return spans


def signatures(text: str) -> dict:
    """``{name: "ret name(params)"}`` of the functions defined in ``text`` (whitespace normalised)."""
    masked = _mask_comments(text)
    out = {}
    for m in _HEAD.finditer(masked):
        head = " ".join(masked[m.start():m.end() - 1].split())
        out.setdefault(m.group(1), head)
    return out


def _blank(text: str, spans) -> str:
    chars = list(text)
    for a, b in spans:
        for i in range(a, b):
            if chars[i] != "\n":
                chars[i] = " "
    return "".join(chars)


def check_includes(text: str, display: str) -> None:
    """Allow ``#include "family/file.glsl"`` of glfx chunks only."""
    known = set(shaderlib.chunk_names())
    for m in _INCLUDE.finditer(_mask_comments(text)):
        line = text.count("\n", 0, m.start()) + 1
        q = _QUOTED.match(m.group(1))
        name = q.group(1) if q else m.group(1).strip()
        if not q or name.startswith(("/", "\\")) or ".." in Path(name).parts or name not in known:
            raise SubmissionError(f"{display}:{line}: #include {m.group(1).strip()} is not allowed: a submission may "
                                  "include only glfx's own chunks, by their name under shaders/ "
                                  "(for example #include \"common/constants.glsl\")")


def read_student(path) -> str:
    """The student's file as text, checked for size and encoding."""
    p = Path(path)
    if not p.is_file():
        raise SubmissionError(f"{p.name} is missing: the submission must contain the file {p.name}")
    data = p.read_bytes()
    if len(data) > MAX_BYTES:
        raise SubmissionError(f"{p.name} is {len(data)} bytes; the limit is {MAX_BYTES} bytes")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SubmissionError(f"{p.name} is not UTF-8 text (byte {e.start}); save it as plain text") from None
    if "\0" in text:
        raise SubmissionError(f"{p.name} contains NUL bytes; save it as plain text")
    return text


def _canonical_includes(text: str) -> str:
    """``#include "x"  // comment`` -> ``#include "x"`` (the form glfx's expander resolves)."""
    return re.sub(r'^[ \t]*#[ \t]*include[ \t]*("[^"\n]+")[ \t]*(//[^\n]*|/\*.*?\*/)?[ \t]*$', r"#include \1",
                  text, flags=re.M)


def compose(assignment, student_text: str, display: str) -> Composition:
    """The student's functions in place of glfx's in ``assignment.chunk``.

    Parameters
    ----------
    assignment : Assignment
    student_text : str
        The student's file (see :func:`read_student`).
    display : str
        How compile errors name the file (``"fresnel.glsl"`` or a path).

    Raises
    ------
    SubmissionError
        When the file includes anything but glfx's own chunks.
    """
    check_includes(student_text, display)
    student_text = _canonical_includes(student_text)
    ref = reference_source(assignment.chunk)
    defined = function_spans(student_text)
    remove = [s for name, spans in function_spans(ref).items() if name in defined or name in assignment.functions
              for s in spans]
    body = student_text if student_text.endswith("\n") else student_text + "\n"
    n = body.count("\n")
    return Composition(assignment.chunk, body + _blank(ref, remove), display, n)


def reference_source(chunk: str) -> str:
    """glfx's own text of ``chunk``, ignoring any override (the reference solution)."""
    return (shaderlib.SHADER_ROOT / chunk).read_text()


def missing_functions(assignment, student_text: str) -> list:
    """Assigned functions the student's file does not define, with the expected signature."""
    ref = signatures(reference_source(assignment.chunk))
    have = signatures(student_text)
    return [(f, ref.get(f, f)) for f in assignment.functions if f not in have]


def signature_mismatches(assignment, student_text: str) -> list:
    """``(function, expected, found)`` where the student changed an assigned function's signature."""
    ref = signatures(reference_source(assignment.chunk))
    have = signatures(student_text)

    def norm(s):
        return re.sub(r"\s*([(),])\s*", r"\1", re.sub(r"\b(in|const|highp|mediump|lowp)\s+", "", s))
    return [(f, ref[f], have[f]) for f in assignment.functions
            if f in have and f in ref and norm(have[f]) != norm(ref[f])]


def explain(err: ShaderError, comp: Composition) -> str:
    """A compile error in words a student can act on, naming their file and line."""
    lines = []
    if err.chunk == comp.display and err.line:
        where, ln = comp.where(err.line)
        msg = str(err).splitlines()[0].split(": ", 1)[-1] if ": " in str(err).splitlines()[0] else str(err)
        lines.append(f"{where}:{ln}: {msg}")
        if err.source_line is not None:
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
            lines.append("    (this line of glfx's chunk calls your functions: check their names and "
                         "signatures against the scaffold)")
    elif "Transform feedback varying" in str(err):
        lines.append("the compiler removed your function's result: it never returns a value, as after an "
                     "endless loop such as for (;;) { } with no break or return inside")
    else:
        lines.append(str(err).splitlines()[0])
    log = [ln for ln in (err.log or "").splitlines() if ln.strip()]
    if log:
        lines.append("")
        lines.append("compiler log:")
        lines += _relabel(log[:24], comp)
        if len(log) > 24:
            lines.append(f"    ... ({len(log) - 24} more lines)")
    return "\n".join(lines)


def _line_before(comp, line):
    """``(number, text)`` of the last code line before ``line`` if it lacks a ';' (else None)."""
    text = comp.text.splitlines()
    j = line - 2
    while j >= 0 and (not text[j].strip() or text[j].strip().startswith("//")):
        j -= 1
    if j < 0:
        return None
    code = text[j].split("//")[0].rstrip()
    if not code or code.endswith((";", "{", "}", ",", "(")) or code.lstrip().startswith("#"):
        return None
    return j + 1, text[j]


def _relabel(log, comp):
    out = []
    pat = re.compile(re.escape(comp.display) + r":(\d+):")
    for ln in log:
        m = pat.search(ln)
        if m:
            where, n = comp.where(int(m.group(1)))
            ln = ln[:m.start()] + f"{where}:{n}:" + ln[m.end():]
        out.append(ln)
    return out
