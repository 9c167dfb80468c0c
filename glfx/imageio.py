"""Image files: linear float32 radiance in and out (CONVENTIONS.md, "Images").

======== ======================================= ====================================================
format   read                                    write
======== ======================================= ====================================================
``.hdr`` Radiance RGBE (``imagecodecs.rgbe``)    RGBE, run-length encoded: about 1% relative error
``.exr`` OpenEXR 3.x (``OpenEXR.File``)          float32 RGB (exact), or half with ``half=True``
``.npy`` numpy, float (H, W), (H, W, 3|4)        float32 (exact)
``.png`` 8- or 16-bit sRGB, decoded to linear    exposure, tone map, sRGB, 8 bits
         (:func:`glfx.metrics.save_png`)
``.jpg`` 8-bit sRGB, decoded to linear           exposure, tone map, sRGB, 8 bits (quality 95, 4:4:4)
======== ======================================= ====================================================

imageio alone cannot read ``.hdr`` or ``.exr`` here; ``imagecodecs`` (RGBE, PNG, JPEG) and
``OpenEXR`` are maintained PyPI packages. Any other extension is a ``ValueError`` (nothing is
written as TIFF by guesswork).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

READERS = (".hdr", ".exr", ".npy", ".png", ".jpg", ".jpeg")
WRITERS = READERS


def _ext(path, known, verb):
    ext = Path(path).suffix.lower()
    if ext not in known:
        raise ValueError(f"cannot {verb} {str(path)!r}: unknown image extension {ext or '(none)'!r}; "
                         f"known: {', '.join(known)}")
    return ext


def _rgb(a, path):
    """(H, W, 3) float32 from (H, W), (H, W, 1), (H, W, 3) or (H, W, 4) (alpha dropped)."""
    a = np.asarray(a)
    if a.ndim == 2:
        a = a[..., None]
    if a.ndim != 3 or a.shape[-1] not in (1, 3, 4):
        raise ValueError(f"{path}: expected an (H, W), (H, W, 3) or (H, W, 4) image; got shape {a.shape}")
    if a.shape[-1] == 1:
        a = np.repeat(a, 3, -1)
    return np.ascontiguousarray(a[..., :3], dtype=np.float32)


# ----------------------------------------------------------------------------- reading

def read_image(path) -> np.ndarray:
    """Read an image file as linear radiance.

    Parameters
    ----------
    path : str or pathlib.Path
        ``.hdr``, ``.exr``, ``.npy``, ``.png``, ``.jpg`` / ``.jpeg``.

    Returns
    -------
    (H, W, 3) float32
        Linear RGB, row 0 at the top. 8- and 16-bit pictures are sRGB-decoded; grey images
        are repeated into three channels; alpha is dropped.

    Raises
    ------
    ValueError
        Unknown extension, a file that is not a valid image of its kind (damaged, empty, another
        format; the message names the file), an unreadable layout, or a ``.npy`` of integers or
        of Python objects (never unpickled).
    FileNotFoundError
        No such file.
    """
    ext = _ext(path, READERS, "read")
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"no image file {str(p)!r}")
    try:
        if ext == ".npy":
            return _read_npy(p)
        if ext == ".exr":
            return _read_exr(p)
        import imagecodecs
        data = p.read_bytes()
        if ext == ".hdr":
            return _rgb(_decode(imagecodecs.rgbe_decode, data, p, "Radiance RGBE (.hdr)"), p)
        img = _decode(imagecodecs.png_decode, data, p, "PNG") if ext == ".png" else \
            _decode(imagecodecs.jpeg8_decode, data, p, "JPEG")
        return _decode_srgb(img, p)
    except UnreadableImage as e:
        raise ValueError(str(e)) from None


class UnreadableImage(Exception):
    """Internal: a decoder failed; re-raised as a ValueError naming the file (not the library)."""


def _decode(fn, data, p, kind):
    if not data:
        raise UnreadableImage(f"{p}: cannot read it: the file is empty (not a valid {kind} file)")
    try:
        return fn(data)
    except Exception as e:  # noqa: BLE001 - imagecodecs raises its own types, ValueError, UnicodeDecodeError
        raise UnreadableImage(f"{p}: cannot read it: not a valid {kind} file, or a damaged one "
                              f"({type(e).__name__}: {str(e).strip()[:120]})") from None


def load_npy(p, what="image"):
    """``numpy.load`` of an untrusted file: never unpickles; a bad file is a ValueError naming it."""
    p = Path(p)
    try:
        a = np.load(p, allow_pickle=False)
    except ValueError as e:
        why = ("it holds Python objects (pickled data), which glfx never loads from a file"
               if "pickle" in str(e) else f"not a valid .npy file, or a damaged one ({str(e).strip()[:120]})")
        raise UnreadableImage(f"{p}: cannot read it as an {what}: {why}") from None
    except (OSError, EOFError) as e:
        raise UnreadableImage(f"{p}: cannot read it as an {what}: not a valid .npy file "
                              f"({type(e).__name__}: {str(e).strip()[:120]})") from None
    if not isinstance(a, np.ndarray):
        raise UnreadableImage(f"{p}: cannot read it as an {what}: a .npz archive, not one array")
    return a


def read_npy(p, what="image"):
    """:func:`load_npy` raising ValueError (for callers outside this module)."""
    try:
        return load_npy(p, what)
    except UnreadableImage as e:
        raise ValueError(str(e)) from None


def _read_npy(p):
    a = load_npy(p)
    if a.dtype.kind != "f":
        raise ValueError(f"{p}: a .npy image holds linear float radiance; got dtype {a.dtype} "
                         "(save 8-bit pictures as .png, which is sRGB-decoded on reading)")
    return _rgb(a, p)


def _read_exr(p):
    import OpenEXR
    try:
        with OpenEXR.File(str(p), separate_channels=True) as f:
            ch = {k: v.pixels for k, v in f.channels().items()}
    except Exception as e:  # noqa: BLE001 - OpenEXR raises RuntimeError for any unreadable file
        raise UnreadableImage(f"{p}: cannot read it: not a valid OpenEXR file, or a damaged one "
                              f"({type(e).__name__}: {str(e).strip()[:120]})") from None
    if all(c in ch for c in "RGB"):
        return _rgb(np.stack([ch["R"], ch["G"], ch["B"]], -1), p)
    if "Y" in ch:
        return _rgb(ch["Y"], p)
    raise ValueError(f"{p}: no R, G, B (or Y) channels; the file has {', '.join(sorted(ch)) or 'none'}")


def _decode_srgb(img, p):
    from .optics import srgb_to_linear
    scale = {np.dtype(np.uint8): 255.0, np.dtype(np.uint16): 65535.0}.get(np.asarray(img).dtype)
    if scale is None:
        raise ValueError(f"{p}: expected 8- or 16-bit samples; got {np.asarray(img).dtype}")
    return _rgb(srgb_to_linear(np.asarray(img, np.float64) / scale), p)


# ----------------------------------------------------------------------------- writing

def _check_linear(img, ext):
    a = np.asarray(img)
    if a.dtype.kind not in "fui":
        raise ValueError(f"image must be numeric; got dtype {a.dtype}")
    a = _rgb(a, "image")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"image has {int(np.sum(~np.isfinite(a)))} NaN or infinite values; refusing to write them")
    if ext == ".hdr" and np.any(a < 0):
        raise ValueError(f"RGBE (.hdr) cannot store negative values (min {a.min():.3g}); use .exr or .npy")
    return a


def write_image(path, img, *, exposure: float = 0.0, operator: str = "clip", half: bool = False) -> Path:
    """Write a linear image.

    Parameters
    ----------
    path : str or pathlib.Path
        ``.hdr``, ``.exr``, ``.npy``, ``.png``, ``.jpg`` / ``.jpeg``; parent folders are made.
    img : (H, W, 3) or (H, W) array
        Linear radiance, row 0 at the top; finite.
    exposure : float, default 0.0
        Stops, for ``.png`` and ``.jpg`` only (display-referred files).
    operator : {"clip", "reinhard"}, default "clip"
        Tone map for ``.png`` and ``.jpg``.
    half : bool, default False
        ``.exr`` only: store half floats (float16) instead of float32.

    Returns
    -------
    pathlib.Path
    """
    ext = _ext(path, WRITERS, "write")
    a = _check_linear(img, ext)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    if ext == ".npy":
        np.save(p, a)
    elif ext == ".exr":
        import OpenEXR
        header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
        with OpenEXR.File(header, {"RGB": a.astype(np.float16) if half else a}) as f:
            f.write(str(p))
    elif ext == ".hdr":
        import imagecodecs
        p.write_bytes(imagecodecs.rgbe_encode(a))
    elif ext == ".png":
        from .metrics import save_png
        save_png(p, a, exposure=exposure, operator=operator)
    else:
        import imagecodecs
        from .metrics import to_uint8
        p.write_bytes(imagecodecs.jpeg8_encode(to_uint8(a, exposure, operator), level=95, subsampling="444"))
    return p
