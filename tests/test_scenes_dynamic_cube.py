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


def _invisible_ball_on_a_table(ior=1.0):
    """A glass ball of index 1 (eta = 1: it bends nothing and reflects nothing) just above a
    checker table box: the right image is the table seen directly, wherever the ball is."""
    from glfx.scenes import mesh, translate
    table = glfx.Object(mesh("box", size=(3.0, 0.1, 3.0)), glfx.Diffuse((0.85, 0.8, 0.72), checker=(0.1, 0.1, 0.1),
                                                                        checker_size=0.25),
                        translate(0.0, -0.65, 0.0), name="table")
    ball = glfx.Object(mesh("sphere", radius=0.5, subdivisions=4), glfx.Glass(ior=ior), translate(0.0, 0.0, 0.0),
                       name="index-1 ball")
    cam = glfx.Camera(eye=(0.0, 1.6, 2.2), target=(0.0, -0.4, 0.0), fov_y=40.0)
    return glfx.Scene(camera=cam, objects=[ball, table]), glfx.Scene(camera=cam, objects=[table])


@pytest.mark.parametrize("mode", ["single", "two-interface", "layered"])
def test_parallax_corrected_cube_sees_the_table_where_the_ray_meets_it(gl, mode):
    """eta = 1: the ball's cube map, read from its centre (cube_parallax="off"), shows the table
    where a ray from the centre would meet it, the checker displaced by up to the ball's radius;
    read against the table's box from the point the ray leaves, it shows the table as seen
    directly (to the cube map's resolution). Error over the ball's pixels, mean |difference| of
    the displayed (tone-mapped) image."""
    from glfx.live import encode
    with_ball, without = _invisible_ball_on_a_table()
    w, h = 96, 72
    truth = encode.to_rgb8(glfx.render(without, w, h)).astype(np.float64)
    off = encode.to_rgb8(glfx.render(with_ball, w, h, refraction=mode, cube_parallax="off")).astype(np.float64)
    on = encode.to_rgb8(glfx.render(with_ball, w, h, refraction=mode)).astype(np.float64)
    plan = glfx.plan(with_ball, refraction=mode)
    assert plan.find("dynamic_cube")[0].params["faces"][1].name == "surface[1]@cube"
    assert "parallax-corrected against the 1 opaque box" in plan.explain()
    ball = np.abs(off - truth).max(-1) > 0.0
    ball |= np.abs(on - truth).max(-1) > 0.0
    assert ball.sum() > 0.1 * w * h, "the ball covers too few pixels to judge"
    e_off = np.abs(off - truth)[ball].mean()
    e_on = np.abs(on - truth)[ball].mean()
    assert e_off > 20.0, f"{mode}: the uncorrected cube should misplace the checker (mean error {e_off:.1f}/255)"
    print(f"{mode}: corrected {e_on:.1f}/255, uncorrected {e_off:.1f}/255")
    assert e_on < 0.35 * e_off, f"{mode}: corrected {e_on:.1f}/255 against uncorrected {e_off:.1f}/255"


def test_a_flat_mirror_shows_the_box_as_the_mirrored_camera_sees_it(gl):
    """A flat mirror (a thin Mirror slab) beside a diffuse box: what the mirror shows at a pixel is
    what the camera reflected in the mirror's plane sees at the mirrored column (the box is
    Lambertian, the environment depends on direction only). The mirror's cube map read from its
    surface point against the box (cube_parallax="boxes") matches it; read from the cube's centre
    ("off"), the box is displaced."""
    from dataclasses import replace

    from glfx.live import encode
    from glfx.scenes import mesh, translate
    face = -0.975                                       # the mirror's front face, the plane x = face
    mirror = glfx.Object(mesh("box", size=(0.05, 2.4, 2.4)), glfx.Mirror((1.0, 1.0, 1.0)), translate(-1.0, 0.0, 0.0),
                         name="flat mirror")
    box = glfx.Object(mesh("box", size=0.6), glfx.Diffuse((0.7, 0.3, 0.2)),
                      translate(-0.35, -0.2, 0.2), name="diffuse box")
    cam = glfx.Camera(eye=(1.2, 0.4, 2.6), target=(-0.8, 0.0, 0.0), fov_y=45.0)
    scene = glfx.Scene(camera=cam, objects=[mirror, box])
    flip = lambda p: (2 * face - p[0], p[1], p[2])     # noqa: E731
    mirrored = glfx.Scene(camera=glfx.Camera(eye=flip(cam.eye), target=flip(cam.target), fov_y=45.0), objects=[box])
    w, h = 96, 72
    truth = encode.to_rgb8(glfx.render(mirrored, w, h))[:, ::-1].astype(np.float64)
    black = replace(scene, objects=[replace(mirror, material=glfx.Mirror((0.0, 0.0, 0.0))), box])
    where = encode.to_rgb8(glfx.render(black, w, h)).max(-1) == 0
    assert where.mean() > 0.25, "the mirror covers too little of the frame"
    empty = encode.to_rgb8(glfx.render(replace(mirrored, objects=[]), w, h))[:, ::-1].astype(np.float64)
    where &= np.abs(truth - empty).max(-1) > 0        # where the mirror shows the box
    assert where.sum() > 0.02 * w * h, "the box's reflection covers too little of the frame"
    on = encode.to_rgb8(glfx.render(scene, w, h)).astype(np.float64)
    off = encode.to_rgb8(glfx.render(scene, w, h, cube_parallax="off")).astype(np.float64)
    e_on, e_off = np.abs(on - truth)[where].mean(), np.abs(off - truth)[where].mean()
    print(f"flat mirror: corrected {e_on:.1f}/255, uncorrected {e_off:.1f}/255")
    assert e_off > 20.0, f"the uncorrected mirror should displace the box (mean error {e_off:.1f}/255)"
    assert e_on < 0.4 * e_off, f"corrected {e_on:.1f}/255 against uncorrected {e_off:.1f}/255"
