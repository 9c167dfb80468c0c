"""dynamic_cube="auto" pays for inter-object visibility only where one object can see another
(issue 13): the conservative box test of glfx.visibility, the plan's passes and notes both ways,
and images unchanged where "auto" drops what "on" draws."""
import numpy as np

import glfx
from glfx import metrics, scenes, visibility
from glfx.scenes import mesh, translate

W, H = 64, 48


def _segment_meets_box(p, q, lo, hi):
    """Float64 slab test: does the segment p->q meet the box [lo, hi]?"""
    d = q - p
    t0, t1 = 0.0, 1.0
    for a in range(3):
        if abs(d[a]) < 1e-15:
            if p[a] < lo[a] or p[a] > hi[a]:
                return False
            continue
        u, v = (lo[a] - p[a]) / d[a], (hi[a] - p[a]) / d[a]
        t0, t1 = max(t0, min(u, v)), min(t1, max(u, v))
    return t0 <= t1


def test_a_box_that_hides_meets_every_segment_between_the_two():
    """Where blocks() says hidden, every one of 2000 random segments from a point of A's box to
    a point of B's box passes through the (rotated, sheared) occluder; cases it calls visible
    are counted, so the test is not vacuous."""
    rng = np.random.default_rng(13)
    hidden = 0
    for _ in range(60):
        m = np.eye(4)
        m[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] @ np.diag(rng.uniform(0.5, 2.0, 3))
        m[:3, 3] = rng.normal(size=3) * 0.2
        occ = glfx.Object(mesh("box", size=(3.0, 0.2, 3.0)), glfx.Diffuse((0.5, 0.5, 0.5)), m)
        box = visibility.solid_box(occ)
        assert box is not None
        up = m[:3, :3] @ np.array([0.0, 1.0, 0.0])
        def blob():
            c = m[:3, 3] + up * rng.uniform(-1.5, 1.5) + m[:3, :3] @ np.r_[rng.uniform(-1, 1), 0, rng.uniform(-1, 1)]
            return c + rng.uniform(-0.3, 0.3, (8, 3))
        a, b = blob(), blob()
        if not visibility.blocks(box, a, b):
            continue
        hidden += 1
        inv, lo, hi = box
        wa = a[rng.integers(0, 8, (2000, 8))]                    # random convex combinations of the corners
        wb = b[rng.integers(0, 8, (2000, 8))]
        p = (wa * rng.dirichlet(np.ones(8), 2000)[..., None]).sum(1)
        q = (wb * rng.dirichlet(np.ones(8), 2000)[..., None]).sum(1)
        pl, ql = (x @ inv[:3, :3].T + inv[:3, 3] for x in (p, q))
        assert all(_segment_meets_box(pl[k], ql[k], lo, hi) for k in range(2000))
    assert 5 <= hidden <= 55, f"{hidden} of 60 random pairs hidden: the sample should hold both kinds"


def test_only_opaque_solid_boxes_occlude():
    assert visibility.solid_box(glfx.Object(mesh("box", size=1.0), glfx.Diffuse((0.5, 0.5, 0.5)))) is not None
    assert visibility.solid_box(glfx.Object(mesh("box", size=1.0), glfx.Mirror())) is not None
    assert visibility.solid_box(glfx.Object(mesh("box", size=1.0), glfx.Glass(1.5))) is None       # light passes
    ball = glfx.Object(mesh("sphere", radius=1.0), glfx.Diffuse((0.5, 0.5, 0.5)))
    assert visibility.solid_box(ball) is None                       # not a box: unsure, so it hides nothing


def _wall_scene(wall_material=None, wall_x=0.0):
    """A clear ball in front of an opaque wall and an absorbing ball behind it (camera in front)."""
    wall = glfx.Object(mesh("box", size=(3.0, 2.0, 0.2)), wall_material or glfx.Diffuse((0.6, 0.55, 0.5)),
                       translate(wall_x, 0, -0.5), name="wall")
    front = glfx.Object(mesh("sphere", radius=0.5, subdivisions=3), glfx.Glass(1.5), translate(0, 0, 0.5),
                        name="front ball")
    back = glfx.Object(mesh("sphere", radius=0.5, subdivisions=3), glfx.Glass(1.5, absorption_color=(0.9, 0.2, 0.2)),
                       translate(0.2, 0, -1.5), name="hidden ball")
    return glfx.Scene(camera=glfx.Camera(eye=(0, 0.3, 4)), objects=[front, wall, back])


def _drops(note):
    """A note saying dynamic_cube="auto" left something out."""
    return "no dynamic cube map" in note or "leaves out" in note


def _cubes(plan):
    return {p.object: [q.name for q in p.params["faces"]] for p in plan.find("dynamic_cube")}


def test_objects_that_see_each_other_pay():
    s = scenes.builtin("sphere_capsule")
    plan = glfx.plan(s, refraction="davis-wyman")
    cubes = _cubes(plan)
    assert "surface[1]@cube" in cubes[0] and "surface[0]@cube" in cubes[1]
    assert not any(_drops(n) for n in plan.notes)
    # moving the wall aside lets the balls see each other again: both drawn, both cubes made
    cubes = _cubes(glfx.plan(_wall_scene(wall_x=3.5)))
    assert set(cubes) == {0, 2}                          # the wall is diffuse: no cube of its own
    assert "surface[2]@cube" in cubes[0] and "surface[0]@cube" in cubes[2]


def test_a_hidden_object_costs_nothing_and_the_plan_says_why():
    s = _wall_scene()
    plan = glfx.plan(s)
    cubes = _cubes(plan)
    assert set(cubes) == {0}                              # the hidden ball: the camera cannot see it
    assert cubes[0] == ["background", "surface[1]@cube"]  # the front ball's cube draws the wall, not the ball behind
    assert "thickness[2]@cube[0]" not in plan.explain()
    text = plan.explain()
    assert "object 2 (hidden ball) is hidden from it by object 1 (wall)" in text
    assert "object 2 (hidden ball) gets no dynamic cube map: the camera cannot see it" in text
    # a glass wall hides nothing; "on" draws everything
    assert set(_cubes(glfx.plan(_wall_scene(glfx.Glass(1.5))))) == {0, 1, 2}
    on = _cubes(glfx.plan(s, dynamic_cube="on"))
    assert set(on) == {0} and "surface[2]@cube" in on[0]      # the wall is diffuse, the hidden ball not drawn
    assert not any(_drops(n) for n in glfx.plan(s, dynamic_cube="on").notes)


def test_a_hidden_object_is_not_drawn_nor_layered(gl):
    """An object the camera cannot see gets no pass of its own (its surface would be drawn behind
    the wall), nor a place in refraction="layered"'s layers (the march, which does not see the
    wall, would find it through it): the image equals the scene's without it, and the plan says
    why."""
    s = _wall_scene()
    for mode in ("single", "layered"):
        plan = glfx.plan(s, refraction=mode, cube_size=32)
        names = [p.name for p in plan.passes]
        assert "surface[0]" in names and "surface[1]" in names and "surface[2]" not in names
        assert not any(n.endswith("[2]") for n in names), names
        assert "object 2 (hidden ball) is not drawn: the camera cannot see it (object 1 (wall)" in plan.explain()
        if mode == "layered":
            assert plan.find("glass-layers")[0].params["objects"] == (0,)
        without = glfx.Scene(camera=s.camera, objects=s.objects[:2])
        a = glfx.render(s, W, H, refraction=mode, cube_size=32)
        b = glfx.render(without, W, H, refraction=mode, cube_size=32)
        assert np.abs(a - glfx.render(glfx.Scene(camera=s.camera), W, H)).max() > 0.05    # something is drawn
        assert np.array_equal(a, b), f"{mode}: the hidden ball changed the image"
    # moved out from behind the wall, it is drawn and layered again
    seen = _wall_scene(wall_x=3.5)
    assert "surface[2]" in [p.name for p in glfx.plan(seen).passes]
    assert glfx.plan(seen, refraction="layered").find("glass-layers")[0].params["objects"] == (0, 2)


def test_a_single_object_never_pays():
    s = scenes.builtin("sphere")
    plan = glfx.plan(s)
    assert not plan.find("dynamic_cube") and plan.notes == []
    assert visibility.hidden_by(s, "camera", 0) is None


def test_dropping_what_is_hidden_leaves_the_image_unchanged(gl):
    """What "auto" leaves out lies behind the wall: the image equals "on"'s, pixel for pixel."""
    s = _wall_scene()
    auto = glfx.render(s, W, H, cube_size=32)
    on = glfx.render(s, W, H, cube_size=32, dynamic_cube="on")
    assert np.abs(auto - glfx.render(glfx.Scene(camera=s.camera), W, H)).max() > 0.05    # something is drawn
    assert np.array_equal(auto, on)


def test_an_object_alone_reads_the_environment_as_its_cube_would(gl):
    """A single ball: no cube under "auto", the environment itself instead; the cube of the
    background alone ("on") differs only by its texel filtering, and is no closer to the
    environment evaluated exactly per pixel."""
    s = scenes.builtin("sphere")
    auto = glfx.render(s, W, H)
    on = glfx.render(s, W, H, dynamic_cube="on")
    exact = glfx.render(s, W, H, envmap="procedural")
    assert not np.array_equal(auto, on)                  # "on" really drew a cube
    assert metrics.ssim(auto, on) > 0.95
    assert metrics.ssim(auto, exact) >= metrics.ssim(on, exact)


def test_layered_glass_is_seen_in_the_layers_not_the_cube():
    """refraction="layered" marches through the layers of all glass: a glass object's cube draws
    only what is not layered (the table), and glass alone needs no cube at all."""
    plan = glfx.plan(scenes.builtin("sphere_capsule"), refraction="layered")
    assert not plan.find("dynamic_cube")
    assert any("object 1 (red capsule) is seen through the glass layers" in n for n in plan.notes)
    cubes = _cubes(glfx.plan(scenes.builtin("glass_on_table"), refraction="layered"))
    assert cubes == {0: ["background", "surface[2]@cube"], 1: ["background", "surface[2]@cube"]}
    on = _cubes(glfx.plan(scenes.builtin("glass_on_table"), refraction="layered", dynamic_cube="on"))
    assert "surface[1]@cube" in on[0]


def test_leaving_layered_glass_out_of_the_cube_is_closer_to_traced(gl):
    """The capsule drawn a second time, single-interface, in the sphere's cube is what the
    march's escaping rays met; without it the layered image is closer to traced."""
    s = scenes.builtin("sphere_capsule")
    o = dict(envmap="procedural")
    ref = glfx.render(s, W, H, refraction="traced", **o)
    auto = glfx.render(s, W, H, refraction="layered", **o)
    on = glfx.render(s, W, H, refraction="layered", dynamic_cube="on", **o)
    assert metrics.ssim(auto, ref) > metrics.ssim(on, ref) + 0.01
