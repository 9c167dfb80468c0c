"""Bad input is a clear ValueError or TypeError that says what and why: never a crash, a black
image or NaN."""
import warnings

import numpy as np
import pytest
import trimesh

import glfx
from glfx import meshes


def tri(vertices, faces):
    return trimesh.Trimesh(np.asarray(vertices, float), np.asarray(faces), process=False)


# ----------------------------------------------------------------------------- meshes

@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_vertices(bad):
    m = meshes.box()
    v = m.vertices.copy()
    v[3, 1] = bad
    with pytest.raises(ValueError, match="NaN or inf"):
        glfx.Object(tri(v, m.faces), glfx.Glass())


def test_empty_mesh():
    with pytest.raises(ValueError, match="mesh is empty"):
        glfx.Object(trimesh.Trimesh(), glfx.Glass())


def test_not_a_mesh():
    with pytest.raises(TypeError, match="trimesh.Trimesh"):
        glfx.Object(np.zeros((3, 3)), glfx.Glass())


def test_face_indices_out_of_range():
    with pytest.raises(ValueError, match="outside"):
        glfx.Object(tri([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 5]]), glfx.Glass())


def test_zero_area_faces_are_dropped_with_a_warning(gl):
    m = meshes.box()
    v = np.vstack([m.vertices, [[2.0, 2.0, 2.0]]])
    f = np.vstack([m.faces, [[0, 0, 1], [8, 8, 8]]])          # two degenerate faces
    with pytest.warns(UserWarning, match="dropped 2 zero-area face"):
        obj = glfx.Object(tri(v, f), glfx.Diffuse())
    assert len(obj.mesh.faces) == 12
    img = glfx.render(glfx.Scene(objects=[obj]), 32, 32)
    assert np.isfinite(img).all()


def test_only_zero_area_faces():
    with pytest.raises(ValueError, match="zero area"):
        glfx.Object(tri([[0, 0, 0], [1, 1, 1], [2, 2, 2]], [[0, 1, 2]]), glfx.Glass())


def test_object_material_and_transform():
    with pytest.raises(TypeError, match="material must be a glfx material"):
        glfx.Object(meshes.box(), "glass")
    with pytest.raises(ValueError, match="singular"):
        glfx.Object(meshes.box(), glfx.Glass(), np.diag([1.0, 0.0, 1.0, 1.0]))
    with pytest.raises(ValueError, match="finite 4x4"):
        glfx.Object(meshes.box(), glfx.Glass(), np.eye(3))


def test_scene_types():
    with pytest.raises(TypeError, match="objects must be glfx.Object"):
        glfx.Scene(objects=[meshes.box()])
    with pytest.raises(TypeError, match="camera must be a glfx.Camera"):
        glfx.Scene(camera=(0, 0, 4))


# ----------------------------------------------------------------------------- camera

def test_eye_equals_target():
    with pytest.raises(ValueError, match="same point"):
        glfx.Camera(eye=(1, 2, 3), target=(1, 2, 3))


@pytest.mark.parametrize("up", [(0, 0, 1), (0, 0, -3), (0, 0, 0)])
def test_up_parallel_to_view_or_zero(up):
    with pytest.raises(ValueError, match="parallel|zero vector"):
        glfx.Camera(eye=(0, 0, 4), target=(0, 0, 0), up=up)


@pytest.mark.parametrize("fov", [0.0, 180.0, -10.0, 270.0, np.nan, np.inf])
def test_fov_outside_0_180(fov):
    with pytest.raises(ValueError, match=r"fov_y must be in \(0, 180\)"):
        glfx.Camera(fov_y=fov)


def test_camera_vectors_must_be_three_finite_numbers():
    with pytest.raises(ValueError, match="3 numbers"):
        glfx.Camera(eye=(0, 4))
    with pytest.raises(ValueError, match="finite"):
        glfx.Camera(target=(0, np.nan, 0))


# ----------------------------------------------------------------------------- environments

@pytest.mark.parametrize("shape", [(8, 16), (8, 16, 2), (8, 16, 5), (2, 8, 16, 3)])
def test_latlong_wrong_shape(shape):
    with pytest.raises(ValueError, match="expected shape"):
        glfx.Environment.latlong(np.ones(shape, np.float32))


@pytest.mark.parametrize("dtype", [np.uint8, np.int32, np.bool_, np.complex64, object])
def test_environment_wrong_dtype(dtype):
    with pytest.raises(ValueError, match="dtype"):
        glfx.Environment.latlong(np.ones((8, 16, 3), dtype))


def test_environment_nan_and_negative():
    a = np.ones((8, 16, 3), np.float32)
    a[2, 3, 1] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite"):
        glfx.Environment.latlong(a)
    a[2, 3, 1] = -0.5
    with pytest.raises(ValueError, match="negative"):
        glfx.Environment.latlong(a)


def test_cube_and_sphere_map_shapes():
    with pytest.raises(ValueError, match="6 square faces"):
        glfx.Environment.cube(np.ones((5, 8, 8, 3), np.float32))
    with pytest.raises(ValueError, match="6 square faces"):
        glfx.Environment.cube(np.ones((6, 8, 4, 3), np.float32))
    with pytest.raises(ValueError, match="must be square"):
        glfx.Environment.sphere(np.ones((8, 12, 3), np.float32))


def test_unknown_procedural_environment():
    with pytest.raises(ValueError, match="unknown procedural environment 'mars'"):
        glfx.Environment.procedural("mars")


# ----------------------------------------------------------------------------- materials

@pytest.mark.parametrize("ior", [0.0, -1.5, np.nan, np.inf, "1.5x"])
def test_ior_must_be_positive_and_finite(ior):
    with pytest.raises(ValueError, match="ior|glass"):
        glfx.Glass(ior=ior)


def test_zero_dimensional_array_ior_is_a_scalar():
    assert glfx.Glass(ior=np.array(1.5)).ior_d == 1.5
    assert glfx.Glass(ior=np.array("bk7")).glass == "bk7"
    with pytest.raises(ValueError, match="finite and > 0"):
        glfx.Glass(ior=np.array(-1.0))


def test_ior_triples_and_catalogue_names():
    with pytest.raises(ValueError, match="ior component"):
        glfx.Glass(ior=(1.5, 0.0, 1.5))
    with pytest.raises(ValueError, match="3 values"):
        glfx.Glass(ior=(1.5, 1.6))
    with pytest.raises(ValueError, match="bk7"):
        glfx.Glass(ior="unobtainium")          # the message lists the known glasses


def test_absorption_parameters():
    with pytest.raises(ValueError, match="<= 1"):
        glfx.Glass(absorption_color=(1.2, 0.5, 0.5))
    with pytest.raises(ValueError, match="absorption_depth"):
        glfx.Glass(absorption_color=(0.5, 0.5, 0.5), absorption_depth=0.0)
    with pytest.warns(UserWarning, match="clamped"):
        g = glfx.Glass(absorption_color=(0.0, 0.5, 0.5))
    assert np.isfinite(g.sigma()).all()


def test_opaque_colours():
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        glfx.Mirror((1.5, 1.0, 1.0))
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        glfx.Diffuse((0.5, -0.1, 0.5))


# ----------------------------------------------------------------------------- image size

@pytest.mark.parametrize("w,h", [(0, 32), (32, -1), (32.5, 32), ("64", 64), (True, 32)])
def test_width_and_height_must_be_positive_integers(gl, w, h):
    with pytest.raises(ValueError, match="width|height"):
        glfx.render(glfx.Scene(), w, h)


def test_size_beyond_the_gl_maximum(gl):
    limit = gl.info["GL_MAX_TEXTURE_SIZE"]
    with pytest.raises(ValueError, match="exceeds this GL's maximum"):
        glfx.render(glfx.Scene(), limit + 1, 8)


def test_options_are_checked_before_any_gl_work(gl):
    with pytest.raises(ValueError, match="unknown render option"):
        glfx.render(glfx.Scene(), 8, 8, refractoin="single")


def test_valid_inputs_give_finite_non_black_images(gl):
    """The counterpart of every case above: the same kinds of input, valid, render fine."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = glfx.Scene(camera=glfx.Camera(eye=(0, 0, 3), fov_y=179.0),
                       environment=glfx.Environment.latlong(np.full((8, 16, 3), 0.25, np.float32)),
                       objects=[glfx.Object(meshes.sphere(0.5, 2), glfx.Glass(ior=1e-3 + 1.0))])
        img = glfx.render(s, 16, 16)
    assert np.isfinite(img).all() and img.min() > 0
