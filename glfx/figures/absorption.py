"""Tour figure of lesson 05 (transmittance), Beer-Lambert with a colour at depth: the same colour
reached at a shallow and a deep absorption depth (slide "Basic Transmittance", statement 7).
"""
from __future__ import annotations

import numpy as np

from .. import scenes
from ..materials import Glass
from ..renderer import render
from ..scene import Object, Scene
from ..tour import figure

LESSON = "05_transmittance"


def _with_glass(scene, glass):
    o = scene.objects[0]
    return Scene(camera=scene.camera, environment=scene.environment,
                 objects=[Object(o.mesh, glass, o.transform, o.name)])


@figure(LESSON, "absorption_high_low", title="High and low absorption",
        caption="The amber torus with the same colour reached at depth 0.05 (left, high absorption "
                "coefficient) and at depth 1.5 (right, low): T = color^(d / depth) per channel, "
                "multiplied into the refracted light, with Fresnel reflection on top.", order=10)
def absorption_high_low():
    base = scenes.builtin("torus")
    imgs = [render(_with_glass(base, Glass(ior=1.5, absorption_color="#ffb070", absorption_depth=depth)),
                   128, 128, thickness="additive") for depth in (0.05, 1.5)]
    return np.concatenate(imgs, axis=1)
