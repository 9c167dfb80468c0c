"""Float64 models of dispersion (slide "Dispersion"; PHYSICS.md section 4): Sellmeier, Cauchy, Abbe
numbers, the glTF KHR_materials_dispersion model, and the spectral samples a dispersive glass is
rendered with (CIE matching functions after Wyman, Sloan & Shirley 2013, weights that sum to white).

They run on the CPU when a plan is made (glfx/passes/dispersion.py uploads the per-sample indices and
weights): no chunk has them, so they have no cross-language twin test.
"""
from __future__ import annotations

import numbers

import numpy as np

from .numerics import IOR_WHY as _IOR_WHY, f64 as _f64, finite as _finite, non_negative as _non_negative, positive as _positive


# Fraunhofer lines (nm): d (He), F and C (H).  Schott catalogue values.
LAMBDA_D_NM = 587.5618
LAMBDA_F_NM = 486.1327
LAMBDA_C_NM = 656.2725

def sellmeier_ior(lambda_um, B1, B2, B3, C1, C2, C3):
    """Three-term Sellmeier index ``n^2 = 1 + sum_i B_i l^2 / (l^2 - C_i)``.

    Source: PHYSICS.md section 4 (refractiveindex.info, SCHOTT data sheets).

    Parameters
    ----------
    lambda_um : array_like (...), float64, micrometres (NOT nm), > 0, away from the poles.
    B1, B2, B3 : float, unitless oscillator strengths.
    C1, C2, C3 : float, square micrometres (resonance wavelengths squared), >= 0.

    Returns
    -------
    ndarray (...) float64.

    Raises
    ------
    ValueError
        If a wavelength is not positive, or lies so close to a pole that n^2 <= 0
        or is not finite (usually nm passed instead of um).
    """
    lam = _positive("lambda_um", lambda_um, "a wavelength in micrometres")
    for name, c in (("C1", C1), ("C2", C2), ("C3", C3)):
        _non_negative(name, c, "a squared resonance wavelength in um^2")
    l2 = lam * lam
    with np.errstate(divide="ignore", invalid="ignore"):
        n2 = 1.0 + B1 * l2 / (l2 - C1) + B2 * l2 / (l2 - C2) + B3 * l2 / (l2 - C3)
    if not np.all(np.isfinite(n2)) or np.any(n2 <= 0.0):
        raise ValueError(
            "Sellmeier n^2 is not positive at some wavelength: it lies at or near a pole "
            "(lambda^2 = C_i); is lambda in micrometres?")
    return np.sqrt(n2)


def cauchy_ior(lambda_um, A, B):
    """Two-term Cauchy index ``n = A + B / lambda^2``.

    Source: Cauchy's equation; PHYSICS.md section 4.

    Parameters
    ----------
    lambda_um : array_like (...), float64, micrometres, > 0.
    A : float, unitless, > 0.
    B : float, square micrometres.

    Returns
    -------
    ndarray (...) float64.
    """
    lam = _positive("lambda_um", lambda_um, "a wavelength in micrometres")
    _positive("A", A, "the long-wavelength index")
    B = _finite("B", B, "a dispersion coefficient in um^2")
    return A + B / (lam * lam)


def abbe_number(n_d, n_F, n_C):
    """Abbe number ``V_d = (n_d - 1) / (n_F - n_C)``.

    A dispersionless material (``n_F == n_C``) has ``V_d = inf``, returned as such.

    Source: optowiki.info, Abbe number; PHYSICS.md section 4.

    Parameters
    ----------
    n_d : array_like (...), float64, unitless, index at 587.56 nm, > 0.
    n_F : array_like (...), float64, unitless, index at 486.13 nm, > 0.
    n_C : array_like (...), float64, unitless, index at 656.27 nm, > 0.

    Returns
    -------
    ndarray (...) float64 (positive for normal dispersion, inf if none).
    """
    n_d = _positive("n_d", n_d, _IOR_WHY)
    n_F = _positive("n_F", n_F, _IOR_WHY)
    n_C = _positive("n_C", n_C, _IOR_WHY)
    spread = n_F - n_C
    no_dispersion = spread == 0.0
    return np.where(no_dispersion, np.inf, (n_d - 1.0) / np.where(no_dispersion, 1.0, spread))


def ior_from_abbe(lambda_nm, n_d, abbe):
    """Index at a wavelength from ``n_d`` and the Abbe number (glTF KHR_materials_dispersion).

    ``n(lambda) = max(n_d + (n_d - 1)/V_d (523655 / lambda^2 - 1.5168), 1)``, lambda in nm:
    a two-term Cauchy law through n_d with ``n_F - n_C = (n_d - 1)/V_d``.  The constants
    523655 = 1/(486.13^-2 - 656.27^-2) and 1.5168 ~ 523655/587.56^2 are rounded: at the
    Fraunhofer lines 587.5618, 486.1327, 656.2725 nm the model gives
    ``n(d) - n_d = 3.4e-5 (n_d - 1)/V_d`` (under 1e-6 for real glasses) and recovers V_d
    to a relative 1.6e-5.  ``abbe = inf`` means no dispersion.
    glTF stores ``dispersion = 20 / V_d``; see :func:`abbe_from_gltf_dispersion`.

    Source: Khronos glTF KHR_materials_dispersion, README (2024).

    Parameters
    ----------
    lambda_nm : array_like (...), float64, nanometres, > 0.
    n_d : array_like (...), float64, unitless, index at 587.56 nm, >= 1.
    abbe : array_like (...), float64, unitless, V_d > 0 (inf allowed).

    Returns
    -------
    ndarray (...) float64 >= 1.
    """
    lam = _positive("lambda_nm", lambda_nm, "a wavelength in nanometres")
    n_d = _finite("n_d", n_d, _IOR_WHY)
    if np.any(n_d < 1.0):
        raise ValueError(f"n_d must be >= 1 for this model, got {np.min(n_d)!r}")
    abbe = _f64(abbe)
    if np.any(np.isnan(abbe)) or np.any(abbe <= 0.0):
        raise ValueError("abbe must be > 0 (inf for no dispersion), got a NaN or non-positive value")
    return np.maximum(n_d + (n_d - 1.0) / abbe * (523655.0 / (lam * lam) - 1.5168), 1.0)


def abbe_from_gltf_dispersion(dispersion):
    """Abbe number from glTF's ``dispersion = 20 / V_d`` (0 means no dispersion: inf).

    Source: Khronos glTF KHR_materials_dispersion, README (2024).

    Parameters
    ----------
    dispersion : array_like (...), float64, unitless, >= 0 (realistic range [0, 1]).

    Returns
    -------
    ndarray (...) float64, V_d in (0, inf].
    """
    disp = _non_negative("dispersion", dispersion, "glTF stores 20/V_d")
    none = disp == 0.0
    return np.where(none, np.inf, 20.0 / np.where(none, 1.0, disp))


def _lobe(lam, mu, s1, s2):
    s = np.where(lam < mu, s1, s2)
    x = (lam - mu) / s
    return np.exp(-0.5 * x * x)


def cie_xyz_wyman(lambda_nm):
    """CIE 1931 2-degree colour matching functions, multi-lobe analytic fit.

    Source: Wyman, Sloan & Shirley 2013, JCGT 2(2), multi-lobe fit; PHYSICS.md section 4.

    Parameters
    ----------
    lambda_nm : array_like (...), float64, nanometres (visible: 380-780).

    Returns
    -------
    ndarray (..., 3) float64, (xbar, ybar, zbar).
    """
    lam = _f64(lambda_nm)
    x = (1.056 * _lobe(lam, 599.8, 37.9, 31.0) + 0.362 * _lobe(lam, 442.0, 16.0, 26.7)
         - 0.065 * _lobe(lam, 501.1, 20.4, 26.2))
    y = 0.821 * _lobe(lam, 568.8, 46.9, 40.5) + 0.286 * _lobe(lam, 530.9, 16.3, 31.1)
    z = 1.217 * _lobe(lam, 437.0, 11.8, 36.0) + 0.681 * _lobe(lam, 459.0, 26.0, 13.8)
    return np.stack([x, y, z], axis=-1)


XYZ_TO_SRGB = np.array([[3.2406, -1.5372, -0.4986],
                        [-0.9689, 1.8758, 0.0415],
                        [0.0557, -0.2040, 1.0570]])
"""CIE XYZ to linear sRGB (D65), rows are R, G, B (PHYSICS.md section 4)."""
XYZ_TO_SRGB.setflags(write=False)


def spectral_weights(lambdas_nm):
    """Per-wavelength RGB weights c_i for the spectral dispersion rung, shape (N, 3).

    ``c_i = max(XYZ_TO_SRGB @ cie_xyz_wyman(lambda_i), 0)``, then each channel is
    normalised so that ``sum_i c_i = (1, 1, 1)``: a white environment stays white
    (the neutrality test).  Negative weights are clamped BEFORE normalising: with few
    samples a channel's signed sum can be near zero or negative (N = 2 gives -0.20 in
    red), which would blow the weights up.  A channel with no positive weight at all
    (e.g. red and blue for N = 1) gets the uniform weight 1/N.  The shader accumulates
    ``out += c_i * env(t_i)``.

    Source: design choice of PHYSICS.md section 4 (not a published method).

    Parameters
    ----------
    lambdas_nm : array_like (N,), float64, nanometres, finite and > 0, N >= 1.

    Returns
    -------
    ndarray (N, 3) float64, non-negative, each column sums to 1.
    """
    lam = _positive("lambdas_nm", lambdas_nm, "wavelengths in nanometres")
    if lam.ndim != 1 or lam.size == 0:
        raise ValueError(f"lambdas_nm must be a non-empty 1-D array, got shape {lam.shape}")
    c = np.maximum(cie_xyz_wyman(lam) @ XYZ_TO_SRGB.T, 0.0)
    total = c.sum(axis=0)
    empty = total <= 0.0
    return np.where(empty, 1.0 / lam.size, c / np.where(empty, 1.0, total))


def spectral_wavelengths(N):
    """``N`` wavelengths (nm) at the bin centres of 380-780 nm; ``N = 1`` gives 550 nm.

    ``lambda_i = 380 + (i + 0.5) * 400 / N``.  The single sample sits at 550 nm (the
    RGB rung's green) rather than the bin centre 580 nm, so one wavelength reproduces
    the single-eta rung.

    Source: PHYSICS.md section 4, spectral rung.

    Parameters
    ----------
    N : int, number of wavelengths, 1 <= N <= 256.

    Returns
    -------
    ndarray (N,) float64, nanometres, increasing.
    """
    if isinstance(N, bool) or not isinstance(N, numbers.Integral):
        raise ValueError(f"N (number of wavelengths) must be an integer, got {N!r}")
    if not 1 <= N <= 256:
        raise ValueError(f"N (number of wavelengths) must be in [1, 256], got {N}")
    if N == 1:
        return np.array([550.0])
    return 380.0 + (np.arange(N, dtype=np.float64) + 0.5) * (400.0 / N)


def rgb_wavelengths():
    """The RGB rung's three wavelengths, (650, 550, 450) nm for (R, G, B).

    Source: PHYSICS.md section 4, RGB rung.

    Returns
    -------
    ndarray (3,) float64, nanometres.
    """
    return np.array([650.0, 550.0, 450.0])
