"""GPU resources are cached between renders, and a changed scene invalidates only what changed.

Counts come from ``glfx.shaderlib.stats`` (programs compiled) and the renderer's
``GpuCache.stats["missed"]`` (GL objects built, per kind of key).
"""
import numpy as np
import pytest

import glfx
from glfx import shaderlib
from glfx.renderer import Renderer

W = H = 48


@pytest.fixture(scope="module")
def own_ctx(gl):
    """A context of this module's own, so program counts do not depend on other tests."""
    from glfx import context
    ctx = context.create()
    yield ctx
    shaderlib.forget(ctx)
    ctx.release()


@pytest.fixture
def r(own_ctx):
    """A fresh renderer (its own GPU cache)."""
    rend = Renderer(own_ctx)
    yield rend
    with glfx.context.use(own_ctx):
        rend.cache.clear()


def counts(r):
    return dict(compiled=shaderlib.stats["compiled"], missed=dict(r.cache.stats["missed"]))


def delta(r, before):
    now = counts(r)
    missed = {k: v - before["missed"].get(k, 0) for k, v in now["missed"].items()
              if v != before["missed"].get(k, 0)}
    return now["compiled"] - before["compiled"], missed


def scene(env=None, mesh=None, material=None, camera=None):
    return glfx.Scene(camera=camera or glfx.Camera(),
                      environment=env or ENV,
                      objects=[glfx.Object(mesh or MESH, material or glfx.Glass(ior=1.5))])


ENV = glfx.Environment.latlong(np.random.default_rng(3).random((32, 64, 3)).astype(np.float32))
MESH = glfx.meshes.sphere(1.0, 3)


def test_same_scene_again_builds_and_compiles_nothing(r):
    s = scene()
    first = r.render(s, W, H)
    before = counts(r)
    again = r.render(s, W, H)
    assert delta(r, before) == (0, {})
    np.testing.assert_array_equal(first, again)


def test_new_camera_rebuilds_nothing(r):
    r.render(scene(), W, H)
    before = counts(r)
    r.render(scene(camera=glfx.Camera(eye=(1.0, 0.5, 3.5))), W, H)
    assert delta(r, before) == (0, {})


def test_new_ior_changes_uniforms_only(r):
    a = r.render(scene(), W, H)
    before = counts(r)
    b = r.render(scene(material=glfx.Glass(ior=1.9)), W, H)
    assert delta(r, before) == (0, {})
    assert np.abs(a - b).max() > 0.01             # and the image did change


def test_new_option_compiles_only_the_surface_program(r):
    r.render(scene(), W, H)
    before = counts(r)
    r.render(scene(), W, H, fresnel="schlick")
    compiled, missed = delta(r, before)
    assert compiled == 1
    assert set(missed) <= {"fullscreen-vao"} or not missed
    assert "mesh" not in missed and "env-src" not in missed


def test_new_mesh_uploads_only_that_mesh(r):
    r.render(scene(), W, H)
    before = counts(r)
    r.render(scene(mesh=glfx.meshes.torus(0.7, 0.3, 32, 16)), W, H)
    assert delta(r, before) == (0, {"mesh": 1})


def test_new_environment_uploads_only_that_map(r):
    r.render(scene(), W, H)
    before = counts(r)
    env2 = glfx.Environment.latlong(np.full((32, 64, 3), 0.3, np.float32))
    r.render(scene(env=env2), W, H)
    assert delta(r, before) == (0, {"env-src": 1})


def test_new_size_makes_only_new_targets(r):
    r.render(scene(), W, H)
    before = counts(r)
    r.render(scene(), W + 16, H)
    compiled, missed = delta(r, before)
    assert compiled == 0 and set(missed) == {"target"}


def test_editing_a_mesh_in_place_is_noticed(r):
    m = glfx.meshes.sphere(1.0, 2)
    s = scene(mesh=m)
    a = r.render(s, W, H)
    m.vertices = m.vertices * 0.5                  # trimesh re-hashes edited geometry
    before = counts(r)
    b = r.render(s, W, H)
    assert delta(r, before)[1] == {"mesh": 1}
    assert np.abs(a - b).max() > 0.01


def test_a_freed_mesh_id_cannot_return_stale_buffers(r):
    """Two different meshes with the same vertex and face counts never share GPU buffers."""
    images = []
    for radius in (1.0, 0.5):
        images.append(r.render(scene(mesh=glfx.meshes.sphere(radius, 2)), W, H))
    assert np.abs(images[0] - images[1]).max() > 0.01


def test_the_cache_is_trimmed_between_frames_not_during_them(r):
    r.cache.limit = 2
    img = r.render(glfx.scenes.builtin("wine_glass"), W, H)   # uses more than 2 entries in one frame
    assert np.isfinite(img).all() and img.mean() > 0
    assert len(r.cache.items) <= 2


def test_shader_expansion_is_skipped_on_a_repeat_request(own_ctx):
    before = dict(shaderlib.stats)
    p1 = shaderlib.program(own_ctx, "programs/fullscreen.vert", "programs/background.frag",
                           defines={"ENVMAP_TYPE_LATLONG": True})
    p2 = shaderlib.program(own_ctx, "programs/fullscreen.vert", "programs/background.frag",
                           defines={"ENVMAP_TYPE_LATLONG": True})
    assert p1 is p2 and shaderlib.stats["cache_hits"] > before["cache_hits"]


def test_a_mipmapped_target_keeps_every_draw(gl):
    """Mesa reallocates a texture's storage the first time it builds mipmaps; a framebuffer made
    before that drew into the old storage, so every later draw was lost (a caustic map showed
    the first frame's light forever). ``target(mipmaps=True)`` allocates the chain first."""
    from glfx.renderer import Frame
    r = Renderer()
    scene = glfx.scenes.glass_sphere()
    from glfx import context
    with context.use(r.ctx):
        frame = Frame(r, scene, glfx.plan(scene), 8, 8)
        t = frame.target("probe", depth=False, mipmaps=True)
        for value in (1.0, 2.0, 3.0):
            t["fbo"].use()
            t["fbo"].clear(value, 0.0, 0.0, 0.0)
            t["tex"].build_mipmaps()
            assert np.frombuffer(t["tex"].read(), "f4")[0] == value
            assert np.frombuffer(t["tex"].read(level=2), "f4")[0] == value     # the chain follows
