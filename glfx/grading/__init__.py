"""Assignments, students' local checks and the headless Gradescope autograder.

An assignment asks a student to write the GLSL functions of one glfx chunk (the lat-long
lookup, the corrected Bec97 refraction, Fresnel, Beer-Lambert, two-pass thickness, wrap
lighting, refraction onto a pool floor). glfx's own chunk is the reference solution. The
student's file is read once and checked (:mod:`.source`), composed against the scaffold's
declarations and the chunk's comment-free support code (:mod:`.compose`), installed as a sealed
override whose includes are allow-listed where they resolve, and each test runs in a child
process whose memory is sized from the platform's (:mod:`.sandbox`, :mod:`.runner`) beside
stand-ins for the other assignments. Scores come from error bands per row (function tests
through :func:`glfx.glsl.evaluate`, bands derived from correct formulations by
:mod:`.calibrate`) and SSIM bands (scenes).

Modules: :mod:`.registry` (the assignments), :mod:`.spec` (test files), :mod:`.source` (the
student's file), :mod:`.compose` (student file into the chunk; stand-ins), :mod:`.sandbox` and
:mod:`.runner` (child processes), :mod:`.scoring`, :mod:`.references` (expected results),
:mod:`.calibrate` (bands from correct work), :mod:`.grader` (check and grade), :mod:`.report`
(images, HTML), :mod:`.gradescope` (results.json, the zip), :mod:`.batch`, :mod:`.edition` (the
student edition; lessons rendered with a student's files), :mod:`.cli`.

Public tests ship with the scaffold in ``lessons/assignments/<name>/``; hidden tests (and the
family of correct formulations) live in ``grading/hidden/<name>/`` at the top of the
repository, outside the package, and reach only the bundle that ``glfx grade --package`` builds.
"""
from __future__ import annotations

from .registry import ASSIGNMENTS, Assignment, get

__all__ = ["ASSIGNMENTS", "Assignment", "get"]
