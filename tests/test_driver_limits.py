"""Every driver limit a scene or an option can exceed is queried and checked with a message that
names the limit. llvmpipe's limits are generous (GL_MAX_TEXTURE_IMAGE_UNITS 32, 128 MiB storage
blocks, storage buffers in vertex shaders), so these tests lower them to what GL 4.3 guarantees
(or less) through glfx.context.limits, and check the message, or the fallback that keeps the
render correct."""
import numpy as np
import pytest

import glfx
from glfx import context, meshes
from glfx.errors import LimitError
from glfx.renderer import Renderer


@pytest.fixture
def limits(gl, monkeypatch):
    lim = context.limits(gl)

    def set_(name, value):
        monkeypatch.setitem(lim, name, value)
    return set_


def absorbing_torus():
    return glfx.Scene(camera=glfx.Camera(eye=(0, 2.5, 3.5)),
                      objects=[glfx.Object(meshes.torus(0.7, 0.3, 32, 16),
                                           glfx.Glass(ior=1.5, absorption_color=(0.4, 0.6, 0.9)))])


def test_k_buffer_storage_beyond_the_block_size(limits):
    limits("GL_MAX_SHADER_STORAGE_BLOCK_SIZE", 1 << 16)        # 64 KiB: 64x64 pixels x 8 layers is 128 KiB
    with pytest.raises(LimitError, match=r"k-buffer of 64x64 pixels x 8 layers needs 128 KiB|"
                                         r"GL_MAX_SHADER_STORAGE_BLOCK_SIZE") as e:
        Renderer().render(absorbing_torus(), 64, 64, thickness="kbuffer", peel_layers=8)
    assert "GL_MAX_SHADER_STORAGE_BLOCK_SIZE" in str(e.value) and "peel_layers" in str(e.value)
    assert e.value.limit == "GL_MAX_SHADER_STORAGE_BLOCK_SIZE"


def test_tracer_storage_beyond_the_block_size(limits):
    limits("GL_MAX_SHADER_STORAGE_BLOCK_SIZE", 4096)
    with pytest.raises(LimitError, match=r"traced reference's .*GL_MAX_SHADER_STORAGE_BLOCK_SIZE"):
        Renderer().render(glfx.scenes.builtin("sphere"), 16, 16, refraction="traced")


def test_local_thickness_storage_and_work_groups(limits):
    scene = glfx.Scene(lights=[glfx.Light()], objects=[glfx.Object(meshes.sphere(0.97, 3), glfx.Translucent())])
    limits("GL_MAX_SHADER_STORAGE_BLOCK_SIZE", 1024)
    with pytest.raises(LimitError, match="local thickness.*GL_MAX_SHADER_STORAGE_BLOCK_SIZE"):
        Renderer().render(scene, 16, 16, sss="frostbite")
    limits("GL_MAX_SHADER_STORAGE_BLOCK_SIZE", 1 << 27)
    limits("GL_MAX_COMPUTE_WORK_GROUP_COUNT", (4, 4, 4))
    with pytest.raises(LimitError, match="GL_MAX_COMPUTE_WORK_GROUP_COUNT"):
        Renderer().render(scene, 16, 16, sss="frostbite")


def test_more_peel_layers_than_texture_units_resolve_in_chunks(gl, limits):
    scene = absorbing_torus()
    want = Renderer().render(scene, 48, 48, thickness="peel", peel_layers=8)
    limits("GL_MAX_TEXTURE_IMAGE_UNITS", 3)                   # chunks of 2 layers and the walk's state
    got = Renderer().render(scene, 48, 48, thickness="peel", peel_layers=8)
    np.testing.assert_array_equal(got, want)
    from glfx import shaderlib
    chunked = [dict(k[5]) for k in shaderlib._requests if k[3] == "programs/thickness_peel_resolve.frag"]
    assert any(d.get("PEEL_CHUNK_IN") and d.get("PEEL_LAYERS") == 2 for d in chunked)


def test_uniform_arrays_beyond_the_uniform_components(limits):
    limits("GL_MAX_FRAGMENT_UNIFORM_COMPONENTS", 1024)        # the GL 4.3 minimum
    prism = glfx.scenes.builtin("prism")
    with pytest.raises(LimitError, match=r"256 dispersion samples.*GL_MAX_FRAGMENT_UNIFORM_COMPONENTS = 1024.*"
                                         r"fewer wavelengths"):
        glfx.render(prism, 16, 16, dispersion="spectral", wavelengths=256)
    assert np.isfinite(glfx.render(prism, 16, 16, dispersion="spectral", wavelengths=16)).all()
    lights = [glfx.Light(direction=(np.sin(a), -1.0, np.cos(a))) for a in np.linspace(0, 6, 60)]
    wax = glfx.Scene(lights=lights, objects=[glfx.Object(meshes.sphere(1.0, 2), glfx.Translucent())])
    with pytest.raises(LimitError, match=r"60 lights.*GL_MAX_FRAGMENT_UNIFORM_COMPONENTS.*fewer the scene's lights"):
        glfx.render(wax, 16, 16, sss="wrap")


def test_per_vertex_uniforms(limits):
    limits("GL_MAX_VERTEX_UNIFORM_COMPONENTS", 512)
    with pytest.raises(LimitError, match="per-vertex.*GL_MAX_VERTEX_UNIFORM_COMPONENTS"):
        glfx.render(glfx.scenes.builtin("prism"), 16, 16, dispersion="spectral", wavelengths=128, shading="vertex")


def test_no_storage_buffers_in_vertex_shaders_falls_back_to_a_compute_shader(gl, limits, monkeypatch):
    from glfx.passes import multiple_refraction as backfaces
    calls = []
    real = backfaces._compute_normal_distances
    monkeypatch.setattr(backfaces, "_compute_normal_distances", lambda *a: calls.append(1) or real(*a))
    scene = glfx.scenes.builtin("torus")
    want = Renderer().render(scene, 32, 32, refraction="wyman")
    limits("GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS", 0)              # allowed by GL 4.3
    got = Renderer().render(scene, 32, 32, refraction="wyman")
    np.testing.assert_allclose(got, want, atol=1e-5)
    assert calls
    # the two ray casts agree vertex by vertex
    from glfx.renderer import GpuMesh
    with context.use(gl):
        mesh = GpuMesh(gl, scene.objects[0].mesh)
        fallback = backfaces.gpu_normal_distances(gl, mesh)
        limits("GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS", 16)
        vertex = backfaces.gpu_normal_distances(gl, mesh)
        mesh.release()
    assert (vertex > 0).mean() > 0.9
    np.testing.assert_allclose(fallback, vertex, rtol=1e-6, atol=1e-7)


def test_texture_and_viewport_sizes(gl, limits):
    env = glfx.Environment.latlong(np.random.default_rng(0).random((64, 128, 3)).astype(np.float32))
    limits("GL_MAX_TEXTURE_SIZE", 100)
    with pytest.raises(LimitError, match=r"latlong environment map .*128x64.*GL_MAX_TEXTURE_SIZE = 100"):
        Renderer().render(glfx.Scene(environment=env), 16, 16)
    with pytest.raises(LimitError, match=r"exceeds.*GL_MAX_TEXTURE_SIZE = 100"):
        glfx.render(glfx.scenes.builtin("sphere"), 101, 16)
    with pytest.raises(LimitError, match=r"128x64 latlong map \(envmap_size=64\).*GL_MAX_TEXTURE_SIZE"):
        glfx.passes.envmap_bake.make_latlong(glfx.Environment.procedural("sky"), 64)
    wax = glfx.Scene(lights=[glfx.Light(), glfx.Light(direction=(1, -1, 0))],
                     objects=[glfx.Object(meshes.sphere(1.0, 2), glfx.Translucent())])
    with pytest.raises(LimitError, match=r"128x64 render target 'light-depth\[0\]'.*GL_MAX_TEXTURE_SIZE"):
        Renderer().render(wax, 16, 16, sss="depth-map", sss_map_size=64, envmap="procedural")
    limits("GL_MAX_TEXTURE_SIZE", 16384)
    limits("GL_MAX_VIEWPORT_DIMS", (64, 64))
    with pytest.raises(LimitError, match="GL_MAX_VIEWPORT_DIMS = 64"):
        glfx.render(glfx.scenes.builtin("sphere"), 65, 16)
    limits("GL_MAX_CUBE_MAP_TEXTURE_SIZE", 32)
    with pytest.raises(LimitError, match=r"cube map \(cube_size=64\).*GL_MAX_CUBE_MAP_TEXTURE_SIZE = 32"):
        Renderer().render(glfx.scenes.builtin("sphere"), 16, 16, envmap="cube", cube_size=64)


def test_limits_are_read_from_the_driver(gl):
    lim = context.limits(gl)
    assert set(lim) == set(context.LIMITS)
    assert lim["GL_MAX_TEXTURE_SIZE"] == gl.info["GL_MAX_TEXTURE_SIZE"]
    assert lim["GL_MAX_SHADER_STORAGE_BLOCK_SIZE"] == gl.info["GL_MAX_SHADER_STORAGE_BLOCK_SIZE"]
    for k, minimum in context.LIMITS.items():        # the driver offers at least what GL 4.3 guarantees
        got, want = np.atleast_1d(lim[k]), np.atleast_1d(minimum)
        assert np.all(got >= want), (k, got, want)
