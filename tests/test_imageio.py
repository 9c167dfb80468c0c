"""glfx.imageio: linear float32 in and out of .hdr, .exr, .npy, .png and .jpg files."""
import numpy as np
import pytest

import glfx
from glfx import imageio as gio
from glfx.optics import linear_to_srgb


@pytest.fixture
def hdr_image(rng):
    """Linear radiance over four decades, as an HDR environment holds (sun ~ 1e3 x shadow)."""
    return (10.0 ** rng.uniform(-2, 3, (12, 20, 3))).astype(np.float32)


def test_npy_round_trip_is_exact(tmp_path, hdr_image):
    p = gio.write_image(tmp_path / "a.npy", hdr_image)
    got = gio.read_image(p)
    assert got.dtype == np.float32 and got.shape == hdr_image.shape
    assert np.array_equal(got, hdr_image)


def test_exr_round_trip_is_exact_in_float32(tmp_path, hdr_image):
    got = gio.read_image(gio.write_image(tmp_path / "a.exr", hdr_image))
    assert got.dtype == np.float32
    assert np.array_equal(got, hdr_image)


def test_exr_half_keeps_three_significant_digits(tmp_path, hdr_image):
    got = gio.read_image(gio.write_image(tmp_path / "h.exr", hdr_image, half=True))
    assert np.allclose(got, hdr_image, rtol=1e-3, atol=0)
    assert not np.array_equal(got, hdr_image)   # it really is half precision


def test_hdr_round_trip_within_rgbe_precision(tmp_path, hdr_image):
    """RGBE shares one 8-bit exponent per pixel: each channel is good to ~1% of the pixel's
    largest channel."""
    got = gio.read_image(gio.write_image(tmp_path / "a.hdr", hdr_image))
    assert got.shape == hdr_image.shape and got.dtype == np.float32
    scale = hdr_image.max(-1, keepdims=True)
    assert np.max(np.abs(got - hdr_image) / scale) < 0.01
    big = hdr_image == scale                    # each pixel's largest channel: 1% relative
    assert np.max(np.abs(got[big] / hdr_image[big] - 1)) < 0.01


def test_hdr_orientation_row_zero_is_top(tmp_path):
    img = np.zeros((4, 6, 3), np.float32) + 0.1
    img[0, :] = [5.0, 0.1, 0.1]   # top row red
    img[:, 0] += [0.0, 0.0, 3.0]  # left column blue
    got = gio.read_image(gio.write_image(tmp_path / "o.hdr", img))
    assert got[0, 3, 0] > 4 and got[3, 3, 0] < 0.2
    assert got[2, 0, 2] > 2.5 and got[2, 5, 2] < 0.2


def test_png_8bit_is_srgb_decoded_to_linear(tmp_path):
    lin = np.linspace(0.0, 1.0, 5 * 7 * 3).reshape(5, 7, 3).astype(np.float32)
    got = gio.read_image(gio.write_image(tmp_path / "a.png", lin))
    # 8-bit sRGB codes: at most half a code value of sRGB error, decoded back to linear
    assert np.max(np.abs(linear_to_srgb(got) - linear_to_srgb(lin))) <= 0.5 / 255 + 1e-6
    assert abs(float(got[2, 3, 1]) - float(lin[2, 3, 1])) < 0.01


def test_png_16bit_is_srgb_decoded(tmp_path):
    import imagecodecs
    code = np.array([[[0, 32768, 65535]]], np.uint16)
    (tmp_path / "b.png").write_bytes(imagecodecs.png_encode(code))
    got = gio.read_image(tmp_path / "b.png")
    assert got.dtype == np.float32 and got.shape == (1, 1, 3)
    assert got[0, 0, 0] == 0.0 and abs(got[0, 0, 2] - 1.0) < 1e-6
    assert abs(got[0, 0, 1] - 0.2140) < 1e-3   # sRGB 0.5 is linear 0.214


def test_png_grey_and_alpha_become_rgb(tmp_path):
    import imagecodecs
    (tmp_path / "g.png").write_bytes(imagecodecs.png_encode(np.full((3, 4), 255, np.uint8)))
    (tmp_path / "a.png").write_bytes(imagecodecs.png_encode(np.full((3, 4, 4), 255, np.uint8)))
    for name in ("g.png", "a.png"):
        got = gio.read_image(tmp_path / name)
        assert got.shape == (3, 4, 3) and np.allclose(got, 1.0)


def test_png_write_applies_exposure_before_tone_mapping(tmp_path):
    img = np.full((2, 2, 3), 0.25, np.float32)
    got = gio.read_image(gio.write_image(tmp_path / "e.png", img, exposure=1.0))
    assert np.allclose(got, 0.5, atol=0.01)


def test_jpg_round_trip_of_a_smooth_image(tmp_path):
    y, x = np.mgrid[0:32, 0:48] / 48.0
    img = np.stack([x, y, 0.5 * (x + y)], -1).astype(np.float32)
    got = gio.read_image(gio.write_image(tmp_path / "a.jpg", img))
    assert got.shape == img.shape
    assert np.max(np.abs(linear_to_srgb(got) - linear_to_srgb(img))) < 8 / 255


@pytest.mark.parametrize("name", ["a.tif", "a.bmp", "noext"])
def test_unknown_extension_is_a_value_error_listing_the_known_ones(tmp_path, name):
    img = np.ones((2, 2, 3), np.float32)
    with pytest.raises(ValueError, match=r"known: \.hdr, \.exr, \.npy, \.png"):
        gio.write_image(tmp_path / name, img)
    assert not (tmp_path / name).exists()       # nothing written as TIFF by guesswork
    with pytest.raises(ValueError, match="unknown image extension"):
        gio.read_image(tmp_path / name)


def test_bad_images_are_refused(tmp_path):
    with pytest.raises(ValueError, match="NaN"):
        gio.write_image(tmp_path / "n.exr", np.full((2, 2, 3), np.nan, np.float32))
    with pytest.raises(ValueError, match="negative"):
        gio.write_image(tmp_path / "m.hdr", -np.ones((2, 2, 3), np.float32))
    with pytest.raises(ValueError, match="shape"):
        gio.write_image(tmp_path / "s.npy", np.ones((2, 2, 2), np.float32))
    np.save(tmp_path / "i.npy", np.ones((2, 2, 3), np.uint8))
    with pytest.raises(ValueError, match="float"):
        gio.read_image(tmp_path / "i.npy")
    with pytest.raises(FileNotFoundError):
        gio.read_image(tmp_path / "missing.hdr")


def test_exr_without_rgb_channels_says_which_it_has(tmp_path):
    import OpenEXR
    with OpenEXR.File({"type": OpenEXR.scanlineimage}, {"Z": np.ones((2, 3), np.float32)}) as f:
        f.write(str(tmp_path / "z.exr"))
    with pytest.raises(ValueError, match="Z"):
        gio.read_image(tmp_path / "z.exr")


def test_environment_load_reads_hdr_and_exr_files(tmp_path, hdr_image):
    gio.write_image(tmp_path / "sky.hdr", hdr_image)
    gio.write_image(tmp_path / "ball.exr", hdr_image[:12, :12])
    env = glfx.Environment.load(tmp_path / "sky.hdr")
    assert env.kind == "latlong" and env.data.shape == (12, 20, 3) and env.name == "sky"
    ball = glfx.Environment.load(tmp_path / "ball.exr", kind="sphere")
    assert ball.kind == "sphere" and np.array_equal(ball.data, hdr_image[:12, :12])
    with pytest.raises(ValueError, match="cube"):
        glfx.Environment.load(tmp_path / "ball.exr", kind="cube")
