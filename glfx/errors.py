"""glfx's error types. Every one says what went wrong and why, in words a student can act on."""


class GlfxError(Exception):
    """Base class of glfx's own errors."""


class ContextError(GlfxError, RuntimeError):
    """No OpenGL context could be made, or it lacks a capability a lesson needs."""


class ShaderError(GlfxError):
    """A GLSL program failed to compile or link.

    Attributes
    ----------
    chunk : str or None
        Chunk file (relative to ``shaders/``, or the override's path) that holds the first error.
    line : int or None
        1-based line in that chunk.
    source_line : str or None
        The offending line of GLSL, quoted.
    log : str
        The driver's full log, with line numbers mapped back to chunk files.
    """

    def __init__(self, message, *, chunk=None, line=None, source_line=None, log=""):
        super().__init__(message)
        self.chunk = chunk
        self.line = line
        self.source_line = source_line
        self.log = log


class IncludeError(ShaderError):
    """An ``#include`` names a missing chunk, or chunks include each other in a cycle."""


class LimitError(GlfxError, ValueError):
    """A scene or an option asks for more than this OpenGL driver offers.

    Attributes
    ----------
    limit : str
        The GL limit exceeded, e.g. ``"GL_MAX_SHADER_STORAGE_BLOCK_SIZE"``.
    needed, available : int
        What was asked for and what the driver reports.
    """

    def __init__(self, message, *, limit=None, needed=None, available=None):
        super().__init__(message)
        self.limit = limit
        self.needed = needed
        self.available = available
