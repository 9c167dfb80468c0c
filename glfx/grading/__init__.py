"""Assignments, students' local checks and the headless Gradescope autograder.

An assignment asks a student to write the GLSL functions of one glfx chunk (the lat-long
lookup, the corrected Bec97 refraction, Fresnel, Beer-Lambert, two-pass thickness). glfx's own
chunk is the reference solution; the student's file is composed into glfx's programs in its
place, each test runs in a child process with its own time and memory limits, and scores come
from error bands (function tests through :func:`glfx.glsl.evaluate`) and SSIM bands (scenes).

Modules: :mod:`.registry` (the assignments), :mod:`.spec` (test files), :mod:`.compose`
(student file into the chunk), :mod:`.sandbox` and :mod:`.runner` (child processes),
:mod:`.scoring`, :mod:`.references` (expected results), :mod:`.grader` (check and grade),
:mod:`.report` (images, HTML), :mod:`.gradescope` (results.json, the zip), :mod:`.batch`,
:mod:`.edition` (lessons rendered with a student's files), :mod:`.cli`.

Public tests ship with the scaffold in ``lessons/assignments/<name>/``; hidden tests live in
``grading/hidden/<name>/`` at the top of the repository, outside the package, and reach only
the bundle that ``glfx grade --package`` builds.
"""
from __future__ import annotations

from .registry import ASSIGNMENTS, Assignment, get

__all__ = ["ASSIGNMENTS", "Assignment", "get"]
