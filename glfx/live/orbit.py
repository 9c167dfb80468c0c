"""Orbit, pan and zoom of a :class:`glfx.Camera` (CONVENTIONS.md terms: eye, target, up, fov_y).

The camera turns around its target: dragging changes the azimuth about the camera's ``up``
vector and the elevation above the plane normal to it; panning moves eye and target together
in the image plane; zooming scales the distance from eye to target. The elevation stops short
of the poles (89 degrees) so ``up`` never becomes parallel to the view direction.
"""
from __future__ import annotations

import math

import numpy as np

MAX_ELEVATION = math.radians(89.0)
MIN_DISTANCE = 1e-3


def _unit(v):
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v)


def _frame(up):
    """An orthonormal basis ``(a, up, b)`` with ``a x b = up`` ... chosen so that azimuth 0
    looks along ``-b`` (for up = +Y: a = +X, b = +Z, the default camera sits on +Z)."""
    u = _unit(up)
    ref = np.array([0.0, 0.0, 1.0]) if abs(u[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    b = _unit(ref - u * np.dot(ref, u))
    a = np.cross(u, b)
    return a, u, b


def spherical(camera):
    """``(distance, azimuth, elevation)`` of ``camera.eye`` around ``camera.target`` (radians)."""
    eye, target = np.asarray(camera.eye, float), np.asarray(camera.target, float)
    a, u, b = _frame(camera.up)
    off = eye - target
    r = float(np.linalg.norm(off))
    d = off / r
    elev = math.asin(max(-1.0, min(1.0, float(np.dot(d, u)))))
    az = math.atan2(float(np.dot(d, a)), float(np.dot(d, b)))
    return r, az, elev


def from_spherical(camera, distance, azimuth, elevation, target=None):
    """A camera like ``camera`` placed at ``(distance, azimuth, elevation)`` around ``target``."""
    from ..scene import Camera
    a, u, b = _frame(camera.up)
    elevation = max(-MAX_ELEVATION, min(MAX_ELEVATION, elevation))
    distance = max(MIN_DISTANCE, float(distance))
    t = np.asarray(camera.target if target is None else target, float)
    d = math.cos(elevation) * (math.sin(azimuth) * a + math.cos(azimuth) * b) + math.sin(elevation) * u
    return Camera(eye=tuple(t + distance * d), target=tuple(t), up=tuple(camera.up), fov_y=camera.fov_y)


def orbit(camera, dx, dy, speed=0.01):
    """Turn around the target by a drag of ``(dx, dy)`` pixels (right and down positive).

    Dragging right turns the scene right (the eye moves left around it); dragging down tilts
    the view to look from higher up... the eye rises: ``elevation += dy * speed``.
    """
    r, az, el = spherical(camera)
    return from_spherical(camera, r, az - dx * speed, el + dy * speed)


def pan(camera, dx, dy, height):
    """Move eye and target in the image plane so the point under the cursor follows a drag of
    ``(dx, dy)`` pixels on an image ``height`` pixels tall (exact at the target's depth)."""
    from ..scene import Camera
    right, up_cam, _ = camera.basis()
    r = float(np.linalg.norm(np.asarray(camera.eye, float) - np.asarray(camera.target, float)))
    world_per_px = 2.0 * r * math.tan(math.radians(camera.fov_y) / 2) / max(1, height)
    shift = (-dx * right + dy * up_cam) * world_per_px
    return Camera(eye=tuple(np.asarray(camera.eye) + shift), target=tuple(np.asarray(camera.target) + shift),
                  up=tuple(camera.up), fov_y=camera.fov_y)


def zoom(camera, steps):
    """Scale the distance to the target by ``1.1 ** steps`` (positive steps move away)."""
    r, az, el = spherical(camera)
    return from_spherical(camera, r * 1.1 ** float(steps), az, el)
