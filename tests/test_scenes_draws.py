"""Every refraction mode draws the glass under every environment kind, and a program never draws
with a sampler that has no texture of its type (issue 13: two-interface drew nothing under a cube
map, because u_frontfaces sat on unit 0 beside the samplerCube and the driver dropped the draw)."""
from dataclasses import replace

import numpy as np
import pytest

import glfx
from glfx import context, scenes
from glfx.renderer import SamplerError, check_samplers

MODES = ("single", "wyman", "two-interface", "davis-wyman", "traced")
SMALL = {"envmap_size": 64, "cube_size": 32}
ENVS = {"latlong": {"envmap": "latlong", **SMALL}, "cube": {"envmap": "cube", **SMALL},
        "sphere": {"envmap": "sphere", **SMALL}, "dynamic cube": {"envmap": "latlong", "dynamic_cube": "on", **SMALL}}
N = 64


@pytest.fixture(scope="module")
def sphere(gl):
    return scenes.glass_sphere(subdivisions=3)


@pytest.fixture(scope="module")
def backgrounds(sphere):
    empty = replace(sphere, objects=[])
    return {k: glfx.render(empty, N, N, **{o: x for o, x in v.items() if o != "dynamic_cube"})
            for k, v in ENVS.items()}


@pytest.mark.parametrize("env", list(ENVS))
@pytest.mark.parametrize("mode", MODES)
def test_every_mode_draws_the_object_under_every_environment(sphere, backgrounds, mode, env):
    img = glfx.render(sphere, N, N, refraction=mode, **ENVS[env])
    # the sphere covers a disc of radius ~22 px around the centre: its middle must differ from
    # the background behind it (a dropped draw leaves the background exactly)
    diff = np.abs(img - backgrounds[env]).max(-1)[N // 2 - 8:N // 2 + 8, N // 2 - 8:N // 2 + 8]
    assert (diff > 0.02).mean() > 0.8, f"{mode} under {env}: the glass is not drawn ({diff.mean():.4f})"
    # ...and the corners (background only) are the background
    assert np.abs(img - backgrounds[env])[:4, :4].max() < 1e-5


def _program(ctx, fragment):
    return ctx.program(vertex_shader="#version 430 core\nvoid main() { gl_Position = vec4(0.0); }",
                       fragment_shader="#version 430 core\nout vec4 o;\n" + fragment)


def test_sampler_check_names_the_program_and_sampler(gl):
    with context.use(gl):
        prog = _program(gl, "uniform samplerCube u_env; uniform sampler2D u_layer;\n"
                            "void main() { o = texture(u_env, vec3(1.0)) + texture(u_layer, vec2(0.5)); }")
        cube, flat = gl.texture_cube((2, 2), 4, dtype="f4"), gl.texture((2, 2), 4, dtype="f4")
        try:
            cube.use(0)
            prog["u_env"].value = 0          # u_layer left on unit 0 too: the issue-13 bug
            with pytest.raises(SamplerError, match=r"test program.*u_env \(cube\), u_layer \(2D\).*unit 0"):
                check_samplers(prog, "test program")
            flat.use(5)
            prog["u_layer"].value = 5
            check_samplers(prog, "test program")           # both bound: no error
            gone = gl.texture((1, 1), 4)
            gone.use(7)
            gone.release()                                 # deleting it unbinds it: unit 7 has no 2-D texture
            prog["u_layer"].value = 7
            with pytest.raises(SamplerError, match=r"u_layer \(2D\) reads texture unit 7, where no 2D"):
                check_samplers(prog, "test program")
        finally:
            for o in (prog, cube, flat):
                o.release()


def test_unused_sampler_is_not_checked(gl):
    """A sampler the linker removed (declared, never read) cannot invalidate a draw."""
    with context.use(gl):
        prog = _program(gl, "uniform sampler2D u_unused; void main() { o = vec4(1.0); }")
        try:
            check_samplers(prog, "test program")
        finally:
            prog.release()
