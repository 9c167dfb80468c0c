"""glfx.metrics: SSIM with the CONVENTIONS settings, PSNR, tone maps, and the image assertion."""
import imageio.v3 as iio
import numpy as np
import pytest
from skimage.metrics import structural_similarity

from glfx import metrics


@pytest.fixture
def image(rng):
    y, x = np.mgrid[0:64, 0:64] / 64.0
    base = np.stack([x, y, 0.5 + 0.5 * np.sin(8 * x) * np.cos(6 * y)], -1)
    return (0.8 * base + 0.05 * rng.random((64, 64, 3))).astype(np.float32)


def test_ssim_of_identical_images_is_one(image):
    assert metrics.ssim(image, image) == pytest.approx(1.0, abs=1e-12)
    assert metrics.psnr(image, image) == float("inf")
    assert metrics.max_abs(image, image) == 0.0 and metrics.rmse(image, image) == 0.0


def test_ssim_decreases_as_noise_grows(image, rng):
    values = [metrics.ssim(image + s * rng.normal(size=image.shape).astype(np.float32), image)
              for s in (0.01, 0.03, 0.1, 0.3)]
    assert all(a > b for a, b in zip(values, values[1:])), values
    assert values[0] > 0.9 and values[-1] < 0.5


def test_ssim_uses_the_conventions_settings(image, rng):
    noisy = np.clip(image + 0.05 * rng.normal(size=image.shape), 0, None).astype(np.float32)
    want = structural_similarity(metrics.tonemap(noisy).astype(np.float64), metrics.tonemap(image).astype(np.float64),
                                 channel_axis=-1, data_range=1.0,
                                 gaussian_weights=True, sigma=1.5, use_sample_covariance=False)
    assert metrics.ssim(noisy, image) == pytest.approx(want, abs=1e-9)


def test_psnr_of_a_known_error():
    a = np.zeros((8, 8, 3), np.float32)
    b = np.full((8, 8, 3), 0.1, np.float32)             # sRGB of 0.1 linear is 0.3492
    assert metrics.psnr(a, b) == pytest.approx(20 * np.log10(1 / 0.349190), abs=1e-3)


def test_tonemap_clip_is_srgb_of_the_clamped_exposed_value():
    x = np.array([[[0.0, 0.0031308, 0.18], [0.5, 1.0, 4.0]]], np.float32)
    t = metrics.tonemap(x)
    np.testing.assert_allclose(t[0, 0], [0.0, 0.04045, 0.46135], atol=1e-4)
    np.testing.assert_allclose(t[0, 1], [0.73536, 1.0, 1.0], atol=1e-4)
    # one stop of exposure doubles the linear value first
    np.testing.assert_allclose(metrics.tonemap(x, exposure=1.0)[0, 0, 2], metrics.tonemap(2 * x)[0, 0, 2], atol=1e-6)
    assert t.dtype == np.float32 and t.min() >= 0 and t.max() <= 1


def test_tonemap_reinhard_compresses_without_clipping():
    x = np.array([[[1.0, 3.0, 100.0]]], np.float32)
    t = metrics.tonemap(x, operator="reinhard")
    np.testing.assert_allclose(t, metrics.srgb_encode(x / (1 + x)), atol=1e-6)
    assert np.all(np.diff(t[0, 0]) > 0) and t.max() < 1.0


def test_unknown_operator_and_shape_mismatch_are_errors(image):
    with pytest.raises(ValueError, match="unknown tone-map operator"):
        metrics.tonemap(image, operator="filmic")
    with pytest.raises(ValueError, match="differ in shape"):
        metrics.ssim(image, image[:32])


def test_save_png_is_tone_mapped_8_bit_srgb(tmp_path):
    img = np.full((4, 5, 3), 0.18, np.float32)
    p = metrics.save_png(tmp_path / "a" / "b.png", img)
    px = iio.imread(p)
    assert px.shape == (4, 5, 3) and px.dtype == np.uint8
    assert np.all(px == round(0.46135 * 255))


def test_assert_image_close_passes_and_reports(image):
    got = metrics.assert_image_close(image, image, ssim_min=0.999, max_abs=0.0, rmse_max=0.0)
    assert got["ssim"] == pytest.approx(1.0) and got["max_abs"] == 0.0


def test_assert_image_close_writes_three_pngs_on_failure(image, tmp_path):
    wrong = image.copy()
    wrong[20:40, 20:40] = 0.0
    with pytest.raises(metrics.ImageMismatch) as ei:
        metrics.assert_image_close(wrong, image, ssim_min=0.99, name="square", out_dir=tmp_path)
    err = ei.value
    assert "SSIM" in str(err) and str(tmp_path) in str(err)
    names = sorted(p.name for p in err.paths)
    assert names == ["square_actual.png", "square_diff.png", "square_expected.png"]
    for p in err.paths:
        assert iio.imread(p).shape == (64, 64, 3)
    diff = iio.imread(tmp_path / "square_diff.png")
    assert diff[30, 30].sum() > diff[5, 5].sum()          # the diff shows where they differ
    assert isinstance(err, AssertionError)


def test_assert_image_close_rejects_nan(image, tmp_path):
    bad = image.copy()
    bad[0, 0, 0] = np.nan
    with pytest.raises(metrics.ImageMismatch, match="non-finite"):
        metrics.assert_image_close(bad, image, out_dir=tmp_path)


def test_png_shows_nan_pixels_in_magenta_not_black(tmp_path):
    img = np.full((4, 4, 3), 0.5, np.float32)
    img[1, 2] = np.nan
    px = iio.imread(metrics.save_png(tmp_path / "n.png", img))
    assert tuple(px[1, 2]) == (255, 0, 255)
    assert tuple(px[0, 0]) == (188, 188, 188)


def test_ssim_works_on_images_smaller_than_the_window(rng):
    a = rng.random((6, 9, 3)).astype(np.float32)
    assert metrics.ssim(a, a) == pytest.approx(1.0)
    assert metrics.ssim(a, 1 - a) < 0.5
