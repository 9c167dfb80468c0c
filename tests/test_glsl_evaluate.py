"""glfx.glsl.evaluate: broadcasting, vector arguments, batching, integer and bool types, errors."""
import numpy as np
import pytest

from glfx import glsl, optics, shaderlib

pytestmark = pytest.mark.usefixtures("gl")


@pytest.fixture
def int_chunks(tmp_path, monkeypatch):
    """A private shader root holding functions of int and bool arguments."""
    (tmp_path / "test").mkdir()
    (tmp_path / "test" / "ints.glsl").write_text(
        "int add_ints(int a, int b) { return a + b * 10; }\n"
        "float pick(bool c, float a, float b) { return c ? a : b; }\n"
        "ivec2 swap_ints(ivec2 v) { return v.yx; }\n"
        "bool is_positive(float x) { return x > 0.0; }\n")
    monkeypatch.setattr(shaderlib, "SHADER_ROOT", tmp_path)
    return tmp_path


def test_scalar_broadcasting_matches_the_twin():
    c = np.linspace(0, 1, 7)[:, None]          # (7, 1)
    n2 = np.array([[1.2, 1.5, 2.4, 0.9]])      # (1, 4)
    got = glsl.evaluate("fresnel_exact", cos_i=c, n1=1.0, n2=n2)
    assert got.shape == (7, 4) and got.dtype == np.float32
    want = optics.fresnel_exact(np.broadcast_to(c, (7, 4)), 1.0, np.broadcast_to(n2, (7, 4)))
    np.testing.assert_allclose(got, want, atol=2e-6)


def test_zero_dimensional_inputs_give_a_scalar_result():
    got = glsl.evaluate("fresnel_exact", cos_i=1.0, n1=1.0, n2=1.5)
    assert got.shape == ()
    assert abs(float(got) - 0.04) < 1e-6


def test_vector_arguments_broadcast_against_a_shared_normal(rng):
    I = rng.normal(size=(50, 3))
    I /= np.linalg.norm(I, axis=-1, keepdims=True)
    I[:, 1] = -np.abs(I[:, 1])                 # toward a +Y facing surface
    I /= np.linalg.norm(I, axis=-1, keepdims=True)
    N = np.array([0.0, 1.0, 0.0])
    got = glsl.evaluate("refract", I=I, N=N, eta=1 / 1.5)
    assert got.shape == (50, 3)
    np.testing.assert_allclose(got, optics.refract(I, N, 1 / 1.5), atol=5e-6)


def test_lengths_beyond_one_batch_are_split(monkeypatch):
    monkeypatch.setattr(glsl, "BATCH", 1000)
    c = np.linspace(0, 1, 2500)
    n2 = np.linspace(1.1, 2.0, 2500)
    got = glsl.evaluate("fresnel_schlick", cos_i=c, n1=1.0, n2=n2)
    assert got.shape == (2500,)
    np.testing.assert_allclose(got, optics.fresnel_schlick(c, 1.0, n2), atol=2e-6)
    # every batch was written: no zeros or stale values where batches meet
    monkeypatch.setattr(glsl, "BATCH", 1 << 20)
    np.testing.assert_array_equal(got, glsl.evaluate("fresnel_schlick", cos_i=c, n1=1.0, n2=n2))


def test_int_bool_and_ivec_arguments(int_chunks):
    a = np.arange(5)
    got = glsl.evaluate("add_ints", a=a, b=np.array([3]))
    assert got.dtype == np.int32
    np.testing.assert_array_equal(got, a + 30)
    np.testing.assert_array_equal(glsl.evaluate("pick", c=np.array([True, False, True]), a=1.0, b=-2.0),
                                  [1.0, -2.0, 1.0])
    np.testing.assert_array_equal(glsl.evaluate("swap_ints", v=np.array([[1, 2], [3, 4]])), [[2, 1], [4, 3]])
    np.testing.assert_array_equal(glsl.evaluate("is_positive", x=np.array([-1.0, 0.0, 2.0])), [0, 0, 1])


def test_unknown_function_is_a_clear_error():
    with pytest.raises(KeyError, match="no GLSL function named 'fresnel_exactly'"):
        glsl.evaluate("fresnel_exactly", cos_i=1.0, n1=1.0, n2=1.5)


def test_missing_and_unexpected_arguments_are_named():
    with pytest.raises(TypeError, match=r"missing \['n2'\]"):
        glsl.evaluate("fresnel_exact", cos_i=1.0, n1=1.0)
    with pytest.raises(TypeError, match=r"unexpected \['eta'\]"):
        glsl.evaluate("fresnel_exact", cos_i=1.0, n1=1.0, n2=1.5, eta=1.0)


def test_wrong_vector_size_is_a_clear_error():
    with pytest.raises(ValueError, match="I is a vec3, so its last axis must be 3"):
        glsl.evaluate("refract", I=np.zeros((4, 2)), N=np.array([0.0, 1.0, 0.0]), eta=1.0)


def test_shapes_that_do_not_broadcast_are_an_error():
    with pytest.raises(ValueError):
        glsl.evaluate("fresnel_exact", cos_i=np.zeros(3), n1=1.0, n2=np.ones(4))
