"""Colour handling (PHYSICS.md section 10): the sRGB transfer functions and hex picker colours.
"""
from __future__ import annotations

import re

import numpy as np

from .numerics import f64 as _f64


def srgb_to_linear(c):
    """Decode sRGB-encoded values to linear: ``c/12.92`` below 0.04045, else ``((c+0.055)/1.055)^2.4``.

    Source: IEC 61966-2-1 (colour-science srgb transfer functions); PHYSICS.md section 10.

    Parameters
    ----------
    c : array_like (...), float64, unitless, encoded value, usually [0, 1].

    Returns
    -------
    ndarray (...) float64.
    """
    c = _f64(c)
    hi = ((np.maximum(c, 0.04045) + 0.055) / 1.055) ** 2.4
    return np.where(c <= 0.04045, c / 12.92, hi)


def linear_to_srgb(c):
    """Encode linear values to sRGB: ``12.92 c`` below 0.0031308, else ``1.055 c^(1/2.4) - 0.055``.

    Source: IEC 61966-2-1 (colour-science srgb transfer functions); PHYSICS.md section 10.

    Parameters
    ----------
    c : array_like (...), float64, unitless, linear value, usually [0, 1].

    Returns
    -------
    ndarray (...) float64.
    """
    c = _f64(c)
    hi = 1.055 * np.maximum(c, 0.0031308) ** (1.0 / 2.4) - 0.055
    return np.where(c <= 0.0031308, 12.92 * c, hi)


_HEX = re.compile(r"#?([0-9a-fA-F]{6}|[0-9a-fA-F]{3})")


def hex_to_linear(s):
    """Linear RGB from an sRGB hex colour such as ``"#ffb070"`` (also ``"ffb070"``, ``"#fb7"``).

    Source: CSS colour hex notation, decoded with :func:`srgb_to_linear` (PHYSICS.md section 10).

    Parameters
    ----------
    s : str, ``#rrggbb`` or ``#rgb``, the ``#`` optional, case-insensitive.

    Returns
    -------
    ndarray (3,) float64, linear RGB in [0, 1].
    """
    if not isinstance(s, str):
        raise TypeError(f"hex colour must be a string like '#ffb070', got {type(s).__name__}")
    m = _HEX.fullmatch(s.strip())
    if m is None:
        raise ValueError(f"bad hex colour {s!r}: expected '#rrggbb' or '#rgb' with hex digits")
    digits = m.group(1)
    if len(digits) == 3:
        digits = "".join(ch * 2 for ch in digits)
    rgb = np.array([int(digits[i:i + 2], 16) for i in (0, 2, 4)], dtype=np.float64) / 255.0
    return srgb_to_linear(rgb)
