"""The issue-13 built-in scenes: media nested with ``inside`` (wine in a glass, ice in water, a
bubble in a paperweight) and opaque tables; each plans, renders finite and draws its objects."""
from dataclasses import replace

import numpy as np
import pytest

import glfx
from glfx import meshes, scenes

NESTED = {"glass_of_wine": ("wine", "wine glass", 1.5), "ice_in_water": ("ice cube 0", "water", 1.333),
          "paperweight": ("bubble", "paperweight", 1.5)}


@pytest.mark.parametrize("name", list(NESTED))
def test_nested_scene_declares_its_media(name):
    s = scenes.builtin(name)
    inner, outer, n_out = NESTED[name]
    names = [o.name for o in s.objects]
    i, j = names.index(inner), names.index(outer)
    assert s.container(i) == j and s.outside_ior(i) == pytest.approx(n_out, abs=2e-3)
    assert s.container(j) is None and s.outside_ior(j) == 1.0
    assert any(isinstance(o.material, glfx.Diffuse) and o.material.checker for o in s.objects)


@pytest.mark.parametrize("name", list(NESTED))
def test_nested_scene_renders_in_real_time_and_traced(name, gl):
    s = scenes.builtin(name)
    bg = glfx.render(replace(s, objects=[]), 32, 24)
    for mode in ("two-interface", "traced"):
        img = glfx.render(s, 32, 24, refraction=mode, cube_size=16)
        assert np.isfinite(img).all() and (np.abs(img - bg).max(-1) > 0.02).mean() > 0.2, mode


def test_wine_mesh_fills_the_bowl_into_its_wall():
    w, g = meshes.wine(fill=0.6), meshes.wine_glass()
    assert w.is_watertight and w.volume > 0
    lo, hi = w.bounds
    assert hi[0] < g.bounds[1][0] and lo[1] > 0.0 and hi[1] < 1.0     # within the bowl, below the rim
    with pytest.raises(ValueError, match="fill"):
        meshes.wine(fill=1.0)


def test_object_bounds_follow_edits():
    """Object.bounds is remembered, and follows a new transform and an in-place edit of the mesh."""
    def exact(o):
        v = o.world_vertices()
        return v.min(0), v.max(0)

    obj = glfx.Object(glfx.meshes.sphere(0.5, 2).copy(), glfx.Glass())      # a copy: edited below
    for edit in (lambda: None, lambda: setattr(obj, "transform", np.diag([2.0, 1.0, 1.0, 1.0]) @ obj.transform),
                 lambda: obj.mesh.vertices.__setitem__(0, obj.mesh.vertices[0] + 3.0)):
        edit()
        got = obj.bounds()
        assert all(np.array_equal(a, b) for a, b in zip(got, exact(obj)))
        got[0][:] = 99.0                                   # a caller's copy: the remembered box is kept
        assert all(np.array_equal(a, b) for a, b in zip(obj.bounds(), exact(obj)))
