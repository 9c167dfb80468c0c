"""``glfx view SCENE_OR_LESSON --window``: the live view in a desktop window, for the lecture room.

The window is made with `glfw <https://www.glfw.org>`_ (pyGLFW: actively released, a thin ctypes
binding whose wheels carry the GLFW library; moderngl-window adds a framework this viewer does
not need). Frames come from the same :class:`glfx.live.session.LiveSession` as the notebook
widget, rendered on glfx's headless EGL context, and are drawn into the window with the plan,
the frame time and the keys on a panel below the picture.

Keys: left/right (or 1-9) step through the lesson's rungs, C toggles the split view with the
next rung, R resets the camera, Q or Escape closes. Mouse: drag to orbit, right-drag (or shift)
to pan, the wheel zooms.

Hot reload: with an assignment folder (``glfx view my_refract --window``) the student's chunk
replaces glfx's (as ``glfx check`` composes it) and is read again whenever it is saved; a
compile error is shown in the window with the file and line, and the last good frame stays.
Each settled frame is reported on stdout as one ``frame {json}`` line (what the tests read).
"""
from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import encode
from .session import LiveSession

PANEL = 132          # pixels of text below the picture
MIN_WIDTH = 640      # the panel's text needs this much
KEYS = "left/right, 1-9: rung   C: split   R: reset camera   drag: orbit   right-drag: pan   wheel: zoom   Q: quit"


@dataclass
class Target:
    """What a view shows: the source, its rungs, start options, and a student chunk to watch."""
    source: object
    title: str
    rungs: tuple
    options: dict
    student: "Student | None" = None


class Student:
    """A student's assignment file composed into the chunk it replaces, re-read on save."""

    def __init__(self, assignment, path: Path):
        self.assignment = assignment
        self.path = Path(path)
        self.mtime = None
        self.error = None

    def changed(self) -> bool:
        try:
            m = self.path.stat().st_mtime_ns
        except OSError:
            m = -1
        if m != self.mtime:
            self.mtime = m
            return True
        return False

    def load(self):
        """Compose and install the override; the error text, or None."""
        from .. import shaderlib
        from ..grading import compose as cp, source
        try:
            student = source.load_file(self.assignment, self.path, str(self.path),
                                       forbid=self.assignment.settings().forbid)
            comp = cp.compose(self.assignment, student)
        except ValueError as e:        # SubmissionError is a ValueError
            self.error = str(e)
            return self.error
        shaderlib.override(self.assignment.chunk, comp.text, display=str(self.path))
        self.comp = comp
        self.error = None
        return None

    def explain(self, err) -> str:
        from ..grading import compose as cp
        comp = getattr(self, "comp", None)
        return cp.explain(err, comp) if comp is not None else str(err)


def resolve(spec: str, options=None) -> Target:
    """A lesson name (``02_refraction``), an assignment folder, a scene file or a built-in scene."""
    from . import lessons
    options = dict(options or {})
    p = Path(spec)
    if p.is_dir():
        from ..grading import registry
        from ..grading.cli import infer_assignment
        a = registry.get(infer_assignment(p))
        les = lessons.for_assignment(a.name)
        return Target(les.build(), f"{les.name}: {les.title} (your {a.student_file})", les.rungs,
                      {**les.options, **options}, Student(a, p / a.student_file))
    try:
        les = lessons.lesson(spec)
    except ValueError:
        les = None
    if les is not None:
        return Target(les.build(), f"{les.name}: {les.title}", les.rungs, {**les.options, **options})
    from ..scenefile import resolve as load_scene
    scene, file_opts, label = load_scene(spec)
    rungs = lessons.LESSONS["06_multiple_refractions"].rungs if any(
        getattr(o.material, "transmissive", False) for o in scene.objects) else lessons.LESSONS[
        "01_environment_maps"].rungs
    return Target(scene, label, rungs, {**file_opts, **options})


class Viewer:
    """The window and its loop (see the module docstring)."""

    def __init__(self, target: Target, width=512, height=512, budget_ms=40.0, out=sys.stdout):
        import glfw
        self.glfw = glfw
        self.t = target
        self.out = out
        self.rung = 0
        self.split = False
        base = dict(target.options)
        if target.rungs:
            base.update(target.rungs[0][1])
        self.session = LiveSession(target.source, width=width, height=height, budget_ms=budget_ms, **base)
        self.error = None
        self.last_input = None
        self.refine = []
        self.dirty = "full"
        if not glfw.init():
            raise RuntimeError("glfw could not start: no display (set DISPLAY, or run under xvfb-run)")
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.RESIZABLE, False)
        self.size = (max(width, MIN_WIDTH), height + PANEL)
        self.win = glfw.create_window(*self.size, f"glfx view: {target.title}", None, None)
        if not self.win:
            glfw.terminate()
            raise RuntimeError("glfw could not open a window with an OpenGL 3.3 core context")
        glfw.make_context_current(self.win)
        glfw.swap_interval(0)
        import moderngl
        self.gl = moderngl.create_context()
        self.prog = self.gl.program(vertex_shader="""#version 330
            in vec2 p; out vec2 uv; void main() { uv = vec2(p.x * 0.5 + 0.5, 0.5 - p.y * 0.5);
            gl_Position = vec4(p, 0.0, 1.0); }""", fragment_shader="""#version 330
            uniform sampler2D img; in vec2 uv; out vec4 c; void main() { c = vec4(texture(img, uv).rgb, 1.0); }""")
        quad = self.gl.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], "f4").tobytes())
        self.vao = self.gl.vertex_array(self.prog, [(quad, "2f", "p")])
        self.tex = None
        self.drag = None
        self.cursor = None
        glfw.set_key_callback(self.win, self._key)
        glfw.set_mouse_button_callback(self.win, self._button)
        glfw.set_cursor_pos_callback(self.win, self._move)
        glfw.set_scroll_callback(self.win, self._scroll)
        self.font = _font(13)
        if target.student is not None:
            target.student.changed()
            self.error = target.student.load()

    # ---- input
    def _key(self, win, key, scancode, action, mods):
        g = self.glfw
        if action not in (g.PRESS, g.REPEAT):
            return
        n = len(self.t.rungs)
        if key in (g.KEY_ESCAPE, g.KEY_Q):
            g.set_window_should_close(win, True)
        elif key in (g.KEY_RIGHT, g.KEY_PAGE_DOWN, g.KEY_N) and n:
            self.set_rung((self.rung + 1) % n)
        elif key in (g.KEY_LEFT, g.KEY_PAGE_UP, g.KEY_P) and n:
            self.set_rung((self.rung - 1) % n)
        elif g.KEY_1 <= key <= g.KEY_9 and key - g.KEY_1 < n:
            self.set_rung(key - g.KEY_1)
        elif key == g.KEY_C and n > 1:
            self.split = not self.split
            self.set_rung(self.rung)
        elif key == g.KEY_R:
            self.session.reset_camera()
            self.dirty = "full"

    def set_rung(self, i):
        n = len(self.t.rungs)
        self.rung = i
        opts = {**self.t.options, **self.t.rungs[i][1]}
        from ..planner import OPTIONS
        defaults = {k: OPTIONS[k].default for k in self.session.options if k in OPTIONS}
        try:
            self.session.set_options(**{**defaults, **opts} if defaults else opts)
            self.session.set_compare(dict(self.t.rungs[(i + 1) % n][1]) if self.split and n > 1 else None)
        except ValueError as e:
            self.error = str(e)
        self.dirty = "full"

    def _button(self, win, button, action, mods):
        g = self.glfw
        if action == g.PRESS:
            self.drag = "pan" if button == g.MOUSE_BUTTON_RIGHT or mods & g.MOD_SHIFT else "orbit"
            self.cursor = g.get_cursor_pos(win)
        else:
            self.drag = None
            self.settle_at = time.perf_counter()   # released: refine now

    def _move(self, win, x, y):
        if not self.drag or self.cursor is None:
            return
        dx, dy = x - self.cursor[0], y - self.cursor[1]
        self.cursor = (x, y)
        if self.drag == "orbit":
            self.session.orbit(dx, dy)
        else:
            self.session.pan(dx, dy)
        self._moved()

    def _scroll(self, win, sx, sy):
        self.session.zoom(-sy)
        self._moved()

    def _moved(self):
        self.dirty = "interactive"

    # ---- frames
    def render(self):
        """Render what is due: a frame within the budget after input (``dirty``), then the
        refinement steps once the input has been still for 0.15 s; ``None`` if nothing was."""
        s = self.session
        now = time.perf_counter()
        try:
            if self.dirty is not None:
                f = s.frame("interactive")
                self.refine = s.refine_scales(f.scale)
                self.settle_at = now + (0.15 if self.dirty == "interactive" else 0.0)
                self.dirty = None
            elif self.refine and self.drag is None and now >= getattr(self, "settle_at", 0.0):
                step = self.refine.pop(0)
                if step >= 1.0:
                    self.refine = []
                    f = s.settle() or s.frame("full")
                else:
                    f = s.frame("interactive", scale=step)
            else:
                return None
            if self.t.student is None or self.t.student.error is None:
                self.error = None
        except Exception as e:  # noqa: BLE001 - shown in the window; the last good frame stays
            from ..errors import ShaderError
            self.error = self.t.student.explain(e) if isinstance(e, ShaderError) and self.t.student else \
                f"{type(e).__name__}: {e}"
            self.dirty = None
            self.refine = []
            self.report(None)
            return None
        if f.quality == "full":
            self.report(f)
        return f

    def report(self, f):
        rec = {"seq": self.session.seq, "rung": self.rung, "rung_name": self.t.rungs[self.rung][0] if self.t.rungs
               else "", "options": self.session.options, "compare": self.session.compare,
               "error": self.error, **self.session.source.state()}
        if f is not None:
            rec["ms"] = round(f.ms, 2)
        self.out.write("frame " + json.dumps(rec, default=str) + "\n")
        self.out.flush()

    def picture(self) -> np.ndarray:
        """The window's picture: the frame (both panes side by side when split) and the panel."""
        from PIL import Image, ImageDraw
        s = self.session
        w, h = s.width, s.height
        f = s.last
        img = np.zeros((h + PANEL, max(w, MIN_WIDTH), 3), np.uint8)
        if f is not None:
            a8 = encode.to_rgb8(f.image, exact=False)
            if f.image_b is not None:
                b8 = encode.to_rgb8(f.image_b, exact=False)
                a8 = encode.compose(a8, b8, "divider", 0.5)
            if a8.shape[:2] != (h, w):
                a8 = np.asarray(Image.fromarray(a8).resize((w, h), Image.BILINEAR))
            img[:h, :w] = a8
        pil = Image.fromarray(img)
        d = ImageDraw.Draw(pil)
        y = h + 4
        name = self.t.rungs[self.rung][0] if self.t.rungs else ""
        lines = [f"{self.t.title}", f"rung {self.rung + 1}/{len(self.t.rungs)}: {name}" +
                 (f"  |  right: {self.t.rungs[(self.rung + 1) % len(self.t.rungs)][0]}" if s.compare else "")]
        lines += s.readout_text().splitlines()[:3]
        for ln in lines:
            d.text((6, y), ln[:160], fill=(230, 230, 230), font=self.font)
            y += 17
        d.text((6, h + PANEL - 18), KEYS, fill=(150, 150, 150), font=self.font)
        if self.error:
            import textwrap
            width = max(20, (img.shape[1] - 32) // 7)
            err = [part for ln in self.error.splitlines() for part in (textwrap.wrap(ln, width, subsequent_indent="    ")
                                                                       or [""])][:14]
            box_h = 18 * len(err) + 12
            d.rectangle([8, 8, img.shape[1] - 8, 8 + box_h], fill=(90, 0, 0), outline=(255, 90, 90))
            for i, ln in enumerate(err):
                d.text((16, 14 + 18 * i), ln, fill=(255, 230, 230), font=self.font)
        return np.asarray(pil)

    def draw(self):
        g = self.glfw
        pic = self.picture()
        g.make_context_current(self.win)   # glfx's EGL context was current while it rendered
        hh, ww = pic.shape[:2]
        if self.tex is None or self.tex.size != (ww, hh):
            if self.tex is not None:
                self.tex.release()
            self.tex = self.gl.texture((ww, hh), 3, dtype="f1")
            self.tex.filter = (self.gl.NEAREST, self.gl.NEAREST)
        self.tex.write(np.ascontiguousarray(pic).tobytes())
        fw, fh = g.get_framebuffer_size(self.win)
        self.gl.viewport = (0, 0, fw, fh)
        self.gl.screen.use()
        self.gl.clear(0.0, 0.0, 0.0)
        self.tex.use(0)
        self.vao.render(mode=self.gl.TRIANGLE_STRIP)
        g.swap_buffers(self.win)

    def run(self, max_seconds=None):
        g = self.glfw
        t0 = time.perf_counter()
        last_poll = 0.0
        try:
            while not g.window_should_close(self.win):
                g.poll_events()
                now = time.perf_counter()
                st = self.t.student
                if st is not None and now - last_poll > 0.2:
                    last_poll = now
                    if st.changed():
                        self.error = st.load()
                        self.dirty = "full" if self.error is None else None
                        if self.error:
                            self.report(None)
                f = self.render()
                if f is not None or not getattr(self, "_drawn", False) or self.error != getattr(self, "_shown_error", 0):
                    self.draw()
                    self._drawn, self._shown_error = True, self.error
                if f is None:
                    g.wait_events_timeout(0.05)
                if max_seconds is not None and now - t0 > max_seconds:
                    break
        finally:
            if st := self.t.student:
                from .. import shaderlib
                shaderlib.clear_overrides(st.assignment.chunk)
            g.destroy_window(self.win)
            g.terminate()


def _font(size):
    from PIL import ImageFont
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        return ImageFont.load_default()


def main(spec, *, width=512, height=512, options=None, max_seconds=None) -> int:
    """Open the window (``glfx view SPEC --window``); returns the exit code."""
    try:
        import glfw  # noqa: F401
    except ImportError:
        print("glfx view --window needs glfw: pip install 'glfx[lab]'", file=sys.stderr)
        return 2
    try:
        target = resolve(spec, options)
    except ValueError as e:
        print(f"glfx view: error: {e}", file=sys.stderr)
        return 2
    try:
        v = Viewer(target, width, height)
    except RuntimeError as e:
        print(f"glfx view: {e}", file=sys.stderr)
        return 1
    v.run(max_seconds)
    return 0
