"""Image metrics and assertions (CONVENTIONS.md, "Images").

SSIM is computed on tone-mapped, sRGB-encoded float images in [0, 1] with skimage's
``structural_similarity(a, b, channel_axis=-1, data_range=1.0, gaussian_weights=True,
sigma=1.5, use_sample_covariance=False)``. Physics checks compare linear values instead
(:func:`max_abs`, :func:`rmse`).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

OPERATORS = ("clip", "reinhard")


def srgb_encode(x):
    """Linear [0, 1] to sRGB-encoded [0, 1] (IEC 61966-2-1)."""
    from .optics import linear_to_srgb
    return linear_to_srgb(np.clip(np.asarray(x, np.float64), 0.0, 1.0))


def tonemap(img, exposure: float = 0.0, operator: str = "clip") -> np.ndarray:
    """Display-referred sRGB image in [0, 1] (float32) from a linear radiance image.

    Parameters
    ----------
    img : (H, W, 3) array
        Linear, scene-referred RGB.
    exposure : float, default 0.0
        Stops: the image is scaled by ``2**exposure`` first.
    operator : {"clip", "reinhard"}, default "clip"
        ``clip`` clamps to [0, 1]; ``reinhard`` applies L/(1+L) per channel.
    """
    if operator not in OPERATORS:
        raise ValueError(f"unknown tone-map operator {operator!r}; known: {', '.join(OPERATORS)}")
    x = np.asarray(img, np.float64) * (2.0 ** exposure)
    if operator == "reinhard":
        x = np.maximum(x, 0) / (1 + np.maximum(x, 0))
    return srgb_encode(x).astype(np.float32)


def _pair(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        raise ValueError(f"images differ in shape: {a.shape} vs {b.shape}")
    return a, b


SSIM_SETTINGS = dict(channel_axis=-1, data_range=1.0, gaussian_weights=True, sigma=1.5,
                     use_sample_covariance=False)
"""The arguments of ``skimage.metrics.structural_similarity`` fixed by CONVENTIONS.md."""


def _ssim(a, b, exposure, operator, full):
    from skimage.metrics import structural_similarity
    a, b = _pair(a, b)
    # float64: skimage computes in the input's precision, and float32 lets SSIM exceed 1
    ta, tb = (tonemap(x, exposure, operator).astype(np.float64) for x in (a, b))
    extra = {}
    if min(a.shape[:2]) < 11:  # skimage's Gaussian window is 11 px: smaller images get the largest odd one
        extra["win_size"] = max(3, min(a.shape[:2]) - (1 - min(a.shape[:2]) % 2))
    return structural_similarity(ta, tb, full=full, **SSIM_SETTINGS, **extra)


def ssim(a, b, exposure: float = 0.0, operator: str = "clip") -> float:
    """Mean SSIM of two linear images after the same tone mapping.

    Exactly ``skimage.metrics.structural_similarity`` with the CONVENTIONS.md settings
    (:data:`SSIM_SETTINGS`) on the tone-mapped, sRGB-encoded images; images under 11 pixels
    on a side use the largest odd window that fits.

    Parameters
    ----------
    a, b : (H, W, 3) array
        Linear images of the same shape, H, W >= 3.
    exposure : float, default 0.0
        Stops, applied to both before tone mapping.
    operator : {"clip", "reinhard"}, default "clip"
    """
    return float(_ssim(a, b, exposure, operator, full=False))


def ssim_map(a, b, exposure: float = 0.0, operator: str = "clip") -> np.ndarray:
    """Per-pixel SSIM (H, W), averaged over channels (same settings as :func:`ssim`)."""
    _, full = _ssim(a, b, exposure, operator, full=True)
    return full.mean(-1)


def psnr(a, b, exposure: float = 0.0, operator: str = "clip") -> float:
    """PSNR in dB of the tone-mapped images (inf when identical)."""
    a, b = _pair(a, b)
    mse = float(np.mean((tonemap(a, exposure, operator).astype(np.float64) - tonemap(b, exposure, operator)) ** 2))
    return float("inf") if mse == 0 else 10 * np.log10(1.0 / mse)


def max_abs(a, b) -> float:
    """Largest absolute difference of linear values."""
    a, b = _pair(a, b)
    return float(np.max(np.abs(np.asarray(a, np.float64) - b)))


def rmse(a, b) -> float:
    """Root-mean-square difference of linear values."""
    a, b = _pair(a, b)
    return float(np.sqrt(np.mean((np.asarray(a, np.float64) - b) ** 2)))


def relative_rmse(a, b) -> float:
    """RMSE divided by the RMS of ``b`` (the reference)."""
    ref = float(np.sqrt(np.mean(np.asarray(b, np.float64) ** 2)))
    return rmse(a, b) / max(ref, 1e-12)


NAN_COLOUR = (1.0, 0.0, 1.0)
"""Magenta: how a PNG shows NaN or infinite pixels, so they are never silently black."""


def to_uint8(img, exposure: float = 0.0, operator: str = "clip") -> np.ndarray:
    """8-bit sRGB pixels of a linear image; non-finite pixels become :data:`NAN_COLOUR`."""
    a = np.asarray(img)
    t = tonemap(np.nan_to_num(a, nan=0.0, posinf=0.0, neginf=0.0), exposure, operator)
    if a.ndim == 3:
        t[~np.isfinite(a).all(-1)] = NAN_COLOUR
    return np.round(t * 255.0).astype(np.uint8)


def save_png(path, img, exposure: float = 0.0, operator: str = "clip") -> Path:
    """Write a linear image as an 8-bit sRGB PNG (exposure, tone map, encode)."""
    import imageio.v3 as iio
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    a = np.asarray(img)
    if a.ndim == 2:
        a = np.repeat(a[..., None], 3, -1)
    iio.imwrite(path, to_uint8(a, exposure, operator), extension=".png")
    return path


def diff_image(a, b) -> np.ndarray:
    """A false-colour picture of |a - b| (linear), scaled so the largest difference is white."""
    d = np.abs(np.asarray(a, np.float64) - b).max(-1)
    m = d.max()
    d = d / m if m > 0 else d
    return np.stack([d, np.sqrt(d) * 0.6, 1 - d], -1).astype(np.float32) * (d[..., None] > 0)


class ImageMismatch(AssertionError):
    """An image assertion failed; ``paths`` lists the written actual/expected/diff images."""

    def __init__(self, message, paths=()):
        super().__init__(message)
        self.paths = list(paths)


def assert_image_close(actual, expected, *, ssim_min=None, max_abs=None, rmse_max=None,
                       name="image", out_dir=None, exposure=0.0, operator="clip"):
    """Assert two linear images agree; on failure write actual, expected and diff images.

    Parameters
    ----------
    ssim_min : float, optional
        Lowest acceptable SSIM (tone-mapped, CONVENTIONS settings).
    max_abs, rmse_max : float, optional
        Largest acceptable linear difference / RMS difference.
    name : str
        Stem of the written files.
    out_dir : path, optional
        Where to write them (default: ``$GLFX_TEST_ARTIFACTS`` or ``./glfx-failures``).

    Returns
    -------
    dict
        The measured ``ssim``, ``max_abs`` and ``rmse``.
    """
    import os
    a, b = _pair(actual, expected)
    got = {"ssim": ssim(a, b, exposure, operator), "max_abs": globals()["max_abs"](a, b), "rmse": rmse(a, b)}
    fails = []
    if ssim_min is not None and not got["ssim"] >= ssim_min:
        fails.append(f"SSIM {got['ssim']:.4f} < {ssim_min}")
    if max_abs is not None and not got["max_abs"] <= max_abs:
        fails.append(f"max |diff| {got['max_abs']:.3g} > {max_abs}")
    if rmse_max is not None and not got["rmse"] <= rmse_max:
        fails.append(f"RMSE {got['rmse']:.3g} > {rmse_max}")
    if not np.all(np.isfinite(a)):
        fails.append(f"{int(np.sum(~np.isfinite(a)))} non-finite values in the actual image")
    if fails:
        d = Path(out_dir or os.environ.get("GLFX_TEST_ARTIFACTS") or "glfx-failures")
        paths = [save_png(d / f"{name}_actual.png", a, exposure, operator),
                 save_png(d / f"{name}_expected.png", b, exposure, operator),
                 save_png(d / f"{name}_diff.png", diff_image(a, b))]
        np.save(d / f"{name}_actual.npy", a)
        raise ImageMismatch(f"{name}: " + "; ".join(fails) + f" (images in {d})", paths)
    return got


def energy_ratio(a, b) -> np.ndarray:
    """Per channel, the image's total over the reference's: ``sum(a) / sum(b)`` (3,), float64; nan where b sums to 0."""
    sa = np.asarray(a, np.float64).reshape(-1, np.shape(a)[-1]).sum(0)
    sb = np.asarray(b, np.float64).reshape(-1, np.shape(b)[-1]).sum(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sb > 0, sa / np.where(sb > 0, sb, 1.0), np.nan)
