"""Opaque diffuse objects (issue 13): lit by the environment's SH9 irradiance and the scene's
lights, checker textured, drawn in every mode and seen through glass (dynamic cube, tracer)."""
import math

import numpy as np
import pytest

import glfx
from glfx import envmap_irradiance as lighting, meshes, scenes
from glfx.scenes import translate

N = 48
LIGHT = glfx.Light(direction=(0.3, -1.0, -0.4), color=(1.5, 1.3, 1.0))


def _sphere_hits(cam, n, radius=1.0):
    """Unit-sphere hits of each pixel ray (float64): points (H, W, 3) and a mask."""
    rays, e = cam.rays(n, n), np.asarray(cam.eye, np.float64)
    b = rays @ e
    disc = b * b - (e @ e - radius * radius)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    return e + t[..., None] * rays, disc > 0


def _plane_hits(cam, n, y):
    rays, e = cam.rays(n, n), np.asarray(cam.eye, np.float64)
    t = (y - e[1]) / np.where(rays[..., 1] < 0, rays[..., 1], -1.0)
    return e + t[..., None] * rays, rays[..., 1] < -1e-3


def test_sh9_projects_a_constant_environment_exactly():
    white = glfx.Environment.latlong(np.ones((8, 16, 3), np.float32))
    c = lighting.sh9_coefficients(white)
    assert abs(c[0, 0] - math.pi * math.sqrt(4.0 * math.pi)) < 1e-9 and np.abs(c[1:]).max() < 1e-9
    n = np.array([[0.0, 1.0, 0.0], [0.6, 0.0, -0.8]])
    np.testing.assert_allclose(lighting.sh9_irradiance(n, c), math.pi, rtol=1e-12)


def test_diffuse_sphere_matches_the_float64_shading(gl):
    mat = glfx.Diffuse((0.7, 0.5, 0.3))
    cam = glfx.Camera(eye=(0.0, 0.0, 4.0), fov_y=40.0)
    scene = glfx.Scene(camera=cam, objects=[glfx.Object(meshes.sphere(1.0, subdivisions=5), mat)], lights=[LIGHT])
    img = glfx.render(scene, N, N)
    P, hit = _sphere_hits(cam, N)
    inner = hit & (np.abs(P[..., 2]) > 0.3)        # away from the rim (its pixels are part-covered)
    ref = lighting.diffuse_radiance(mat, P, P, lighting.sh9_coefficients(scene.environment), [LIGHT])
    err = np.abs(img - ref)[inner]
    assert inner.sum() > 300 and err.max() < 4e-3, f"max error {err.max():.2e}"
    # the furnace: a white environment and no light give the albedo exactly
    white = glfx.Scene(camera=cam, environment=glfx.Environment.latlong(np.ones((16, 32, 3), np.float32)),
                       objects=scene.objects)
    np.testing.assert_allclose(glfx.render(white, N, N)[hit], np.broadcast_to(mat.color, (hit.sum(), 3)), atol=2e-5)


def _table(y=-1.0, size=0.5):
    return glfx.Object(meshes.plane(8.0, 0.0), glfx.Diffuse((0.9, 0.85, 0.8), checker=(0.1, 0.1, 0.12),
                                                           checker_size=size), translate(0.0, y, 0.0), name="table")


def test_checker_plane_matches_the_float64_shading(gl):
    cam = glfx.Camera(eye=(0.3, 1.5, 3.0), target=(0.0, -1.0, 0.0), fov_y=50.0)
    table = _table()
    scene = glfx.Scene(camera=cam, objects=[table], lights=[LIGHT])
    img = glfx.render(scene, N, N)
    P, hit = _plane_hits(cam, N, -1.0)
    hit &= (np.abs(P[..., 0]) < 3.9) & (np.abs(P[..., 2]) < 3.9)
    ref = lighting.diffuse_radiance(table.material, P, np.broadcast_to((0.0, 1.0, 0.0), P.shape),
                                    lighting.sh9_coefficients(scene.environment), [LIGHT])
    close = (np.abs(img - ref).max(-1) < 2e-3)[hit]
    assert hit.sum() > 1000 and close.mean() > 0.97, f"{close.mean():.3f} of the plane's pixels agree"
    odd = lighting.checker(P, 0.5)[hit] > 0.5
    assert 0.3 < odd.mean() < 0.7                       # both albedos are on screen


def _ball_on_table(material):
    ball = glfx.Object(meshes.sphere(0.8, subdivisions=4), material, translate(0.0, -0.2, 0.0), name="ball")
    cam = glfx.Camera(eye=(0.0, 0.6, 3.5), target=(0.0, -0.4, 0.0), fov_y=40.0)
    return glfx.Scene(camera=cam, objects=[ball, _table()], lights=[LIGHT])


def test_traced_rays_ending_on_the_table_shade_it_as_the_surface_pass(gl):
    """Glass of index 1 bends nothing and reflects nothing: through it, the tracer's diffuse hits
    (trace_diffuse) must show the table exactly as its own surface pass draws it."""
    scene = _ball_on_table(glfx.Glass(ior=1.0))
    traced = glfx.render(scene, N, N, refraction="traced")
    direct = glfx.render(glfx.Scene(camera=scene.camera, objects=scene.objects[1:], lights=scene.lights), N, N)
    P, on_table = _plane_hits(scene.camera, N, -1.0)
    on_table &= (np.abs(P[..., 0]) < 3.5) & (np.abs(P[..., 2]) < 3.5)     # not the far edge
    close = (np.abs(traced - direct).max(-1) < 3e-3)[on_table]
    assert close.mean() > 0.97, f"{close.mean():.3f}"
    assert np.ptp(direct[on_table][:, 0]) > 0.3          # the checker is there to be seen


def test_real_time_glass_sees_the_table_through_its_cube_map(gl):
    scene = _ball_on_table(glfx.Glass(ior=1.5))
    plan = glfx.plan(scene, refraction="two-interface")
    cube = next(p for p in plan.passes if p.kind == "dynamic_cube")
    assert [q.name for q in cube.params["faces"]] == ["background", "surface[1]@cube"]
    assert "u_sh9" in cube.params["faces"][1].params
    assert "u_sh9" not in plan.passes[-2].params        # glass that traces nothing needs no irradiance
    assert "u_sh9" in glfx.plan(scene, refraction="traced").passes[-2].params
    ref = glfx.render(scene, N, N, refraction="traced")
    seen = {}
    for mode in ("single", "two-interface"):
        on = glfx.render(scene, N, N, refraction=mode, cube_size=64)
        off = glfx.render(scene, N, N, refraction=mode, dynamic_cube="off")
        seen[mode] = (on, off)
    # through the ball the table's dark cells darken the image (the environment alone is brighter)
    glass = np.abs(seen["single"][0] - seen["single"][1]).max(-1) > 0.05
    assert glass.sum() > 40
    for mode, (on, off) in seen.items():
        e_on, e_off = (x[glass].sum(0) / ref[glass].sum(0) for x in (on, off))
        assert np.abs(e_on - 1).max() < np.abs(e_off - 1).max(), (mode, e_on, e_off)


def test_glass_on_table_scene(gl):
    s = scenes.builtin("glass_on_table")
    assert any(isinstance(o.material, glfx.Diffuse) and o.material.checker for o in s.objects)
    assert any(isinstance(o.material, glfx.Glass) for o in s.objects)
    img = glfx.render(s, 32, 24, refraction="two-interface", cube_size=32)
    assert np.isfinite(img).all() and img.max() > 0.1


def test_checker_input_is_checked():
    with pytest.raises(ValueError, match="checker"):
        glfx.Diffuse(checker=(1.2, 0.0, 0.0))
    with pytest.raises(ValueError, match="checker_size"):
        glfx.Diffuse(checker=(0.1, 0.1, 0.1), checker_size=0.0)
    assert glfx.Diffuse(checker=(0.5, 0.5, 0.5)).checker == (128 / 255,) * 3
