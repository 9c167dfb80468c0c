"""Frames to bytes for the browser: tone map (CONVENTIONS.md: exposure, clip, sRGB, 8 bits),
then PNG (lossless: a settled frame is exactly what :func:`glfx.metrics.to_uint8` gives) or
JPEG (interactive frames: a fifth of the bytes and of the encode time)."""
from __future__ import annotations

import numpy as np

_LUT = None
_LUT_N = 65536


def to_rgb8(img, exposure: float = 0.0, exact: bool = True) -> np.ndarray:
    """(H, W, 3) uint8 sRGB of a linear image.

    ``exact=True`` is :func:`glfx.metrics.to_uint8`; ``exact=False`` (what the live view sends)
    looks the sRGB curve up in a 65536-entry table: at most one 8-bit level off, and that only
    for values within 1/20 of a level of a rounding boundary; 10-30x faster at 512 x 512.
    """
    if exact:
        from ..metrics import to_uint8
        return to_uint8(img, exposure=exposure)
    global _LUT
    if _LUT is None:
        from ..optics import linear_to_srgb
        x = (np.arange(_LUT_N, dtype=np.float64) + 0.5) / _LUT_N
        _LUT = np.clip(np.round(linear_to_srgb(x) * 255.0), 0, 255).astype(np.uint8)
    a = np.asarray(img, np.float32)
    if exposure:
        a = a * np.float32(2.0 ** exposure)
    idx = np.clip(a * _LUT_N, 0, _LUT_N - 1).astype(np.int32)
    return _LUT[idx]


def png(rgb8: np.ndarray) -> bytes:
    """PNG bytes of an (H, W, 3) uint8 image (fast zlib level)."""
    try:
        import imagecodecs
        return bytes(imagecodecs.png_encode(np.ascontiguousarray(rgb8), level=1))
    except (ImportError, AttributeError, RuntimeError):  # pragma: no cover - imagecodecs is a dependency
        import io
        import imageio.v3 as iio
        buf = io.BytesIO()
        iio.imwrite(buf, rgb8, extension=".png")
        return buf.getvalue()


def jpeg(rgb8: np.ndarray, quality: int = 88) -> bytes:
    """JPEG bytes of an (H, W, 3) uint8 image."""
    try:
        import imagecodecs
        return bytes(imagecodecs.jpeg8_encode(np.ascontiguousarray(rgb8), level=quality))
    except (ImportError, AttributeError, RuntimeError):  # pragma: no cover
        import io
        import imageio.v3 as iio
        buf = io.BytesIO()
        iio.imwrite(buf, rgb8, extension=".jpg", quality=quality)
        return buf.getvalue()


def compose(a8, b8=None, split="", divider=0.5) -> np.ndarray:
    """The picture a split view shows, as one uint8 image (for the saved snapshot).

    ``split="side"``: the two panes side by side; ``"divider"``: the left part of ``a8`` and the
    right part of ``b8`` with a 1-pixel white line at ``divider`` (0..1 of the width)."""
    if b8 is None or not split:
        return a8
    if split == "side":
        gap = np.full((a8.shape[0], 4, 3), 255, np.uint8)
        return np.concatenate([a8, gap, b8], axis=1)
    w = a8.shape[1]
    x = int(round(np.clip(divider, 0.0, 1.0) * w))
    out = a8.copy()
    out[:, x:] = b8[:, x:]
    out[:, max(0, x - 1):x + 1] = 255
    return out
