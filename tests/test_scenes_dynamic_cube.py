"""Dynamic cube maps keep the other objects' absorption (issue 13): a red glass capsule seen
through a clear sphere's cube map stays red, measured against refraction="traced"."""
from dataclasses import replace

import numpy as np
import pytest

import glfx
from glfx import scenes

W, H = 64, 48


@pytest.fixture(scope="module")
def capsule_scene(gl):
    return scenes.builtin("sphere_capsule")


def test_cube_faces_measure_the_absorbing_objects_thickness(capsule_scene):
    plan = glfx.plan(capsule_scene, refraction="two-interface")
    cube = next(p for p in plan.passes if p.name == "dynamic_cube[0]")
    names = [q.name for q in cube.params["faces"]]
    assert names[:2] == ["background", "thickness[1]@cube[0]"] and names[2] == "surface[1]@cube"
    face = cube.params["faces"][2]
    assert face.params["textures"]["u_thickness"] == "thickness[1]"
    assert "thickness[1]" not in cube.reads          # made inside the faces, not by the main view
    assert "thickness[1]@cube[0]" in plan.explain()
    # the clear sphere needs no thickness in the capsule's cube
    cube1 = next(p for p in plan.passes if p.name == "dynamic_cube[1]")
    assert [q.name for q in cube1.params["faces"]] == ["background", "surface[0]@cube"]


def test_glass_seen_through_glass_keeps_its_absorption(capsule_scene):
    """Over the clear sphere's pixels, green and blue energy against the traced reference were
    1.14 and 1.48 (the capsule drawn as clear glass); with its thickness in the faces 0.97 and 1.08
    (64x48, cube faces of 48)."""
    s = capsule_scene
    ref = glfx.render(s, W, H, refraction="traced")
    bg = glfx.render(replace(s, objects=[]), W, H)
    alone = glfx.render(replace(s, objects=s.objects[:1]), W, H, refraction="traced")
    over_sphere = np.abs(alone - bg).max(-1) > 1e-4
    assert over_sphere.sum() > 180
    img = glfx.render(s, W, H, refraction="two-interface", cube_size=48)
    e = img[over_sphere].sum(0) / ref[over_sphere].sum(0)
    assert 0.9 < e[1] < 1.06 and 0.9 < e[2] < 1.2, f"energy r/g/b over the sphere vs traced: {e}"
