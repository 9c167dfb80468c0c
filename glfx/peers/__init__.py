"""Peers in the bench: the same glfx scene rendered by another renderer, in its own process.

Mitsuba 3 (``pip install "glfx[peers]"``, then ``glfx peers setup`` for libLLVM >= 16) is the
peer: a path tracer on the same CPU, whose converged image is the truth glfx's rungs are held to
and whose time-to-error curve they are timed against (``glfx bench --peers``).

=============================  =============================================================
name                           what it does
=============================  =============================================================
:func:`to_mitsuba`             the one conversion: glfx Scene -> Mitsuba scene dict
:func:`render`, :func:`sweep`  render with Mitsuba in a child process (pixel-centre rays)
:func:`probe`, :func:`setup`   is Mitsuba runnable here, and make it so
:class:`PeerUnavailable`       raised with what is missing and how to get it
=============================  =============================================================
"""
from __future__ import annotations

from .convert import bake_environment, describe, to_mitsuba
from .install import PeerUnavailable, cache_dir, find_libllvm, probe, require, setup
from .mitsuba import MitsubaRun, Session, check_available, render, sweep

__all__ = ["to_mitsuba", "describe", "bake_environment", "render", "sweep", "Session", "MitsubaRun", "probe", "require",
           "setup", "check_available", "find_libllvm", "cache_dir", "PeerUnavailable"]
