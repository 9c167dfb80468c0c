"""The glass catalogue: named dispersive media and their index n(lambda).

Each entry is a :class:`GlassSpec` holding a Sellmeier (any number of terms), Cauchy
or constant model.  Wavelengths are given to the public functions in nanometres and
converted to micrometres for the formulas (the coefficients expect um, C_i in um^2).
n(lambda) is evaluated on the CPU in float64 and uploaded as uniforms (PHYSICS.md
section 4).

>>> round(n_d("bk7"), 5), round(abbe("bk7"), 2)
(1.5168, 64.17)
"""

from dataclasses import dataclass
import math
import numbers

import numpy as np

from glfx import optics

__all__ = ["GlassSpec", "GLASSES", "WAVELENGTH_RANGE_NM", "lookup", "glass_ior", "n_d", "abbe",
           "cauchy_fit"]

WAVELENGTH_RANGE_NM = (300.0, 2500.0)
"""Wavelengths accepted by the catalogue: far from the UV and IR Sellmeier poles."""


@dataclass(frozen=True)
class GlassSpec:
    """A dispersive medium.

    Exactly one model is given: ``sellmeier_b``/``sellmeier_c`` (n^2 = 1 + sum B l^2/(l^2 - C),
    C in um^2), ``cauchy`` (A, B in um^2: n = A + B/l^2) or ``constant`` (n).

    Parameters
    ----------
    name : str, catalogue key.
    description : str, one line for people.
    source : str, where the coefficients come from.
    sellmeier_b, sellmeier_c : tuple of float, unitless and um^2, same length.
    cauchy : tuple (A, B) of float, unitless and um^2.
    constant : float, unitless, > 0.
    valid_nm : (float, float), nanometres, the range the model may be evaluated in,
        inside :data:`WAVELENGTH_RANGE_NM`.
    """

    name: str
    description: str
    source: str
    sellmeier_b: tuple = ()
    sellmeier_c: tuple = ()
    cauchy: tuple = ()
    constant: float = None
    valid_nm: tuple = WAVELENGTH_RANGE_NM

    def __post_init__(self):
        models = [bool(self.sellmeier_b), bool(self.cauchy), self.constant is not None]
        if sum(models) != 1:
            raise ValueError(f"glass {self.name!r} must define exactly one of sellmeier, cauchy, constant")
        if len(self.sellmeier_b) != len(self.sellmeier_c):
            raise ValueError(f"glass {self.name!r}: sellmeier_b and sellmeier_c differ in length")
        if self.cauchy and len(self.cauchy) != 2:
            raise ValueError(f"glass {self.name!r}: cauchy must be (A, B)")
        if self.constant is not None and not (math.isfinite(self.constant) and self.constant > 0):
            raise ValueError(f"glass {self.name!r}: constant index must be finite and > 0")
        lo, hi = self.valid_nm
        if not WAVELENGTH_RANGE_NM[0] <= lo < hi <= WAVELENGTH_RANGE_NM[1]:
            raise ValueError(f"glass {self.name!r}: valid_nm must lie inside {WAVELENGTH_RANGE_NM}")

    @property
    def model(self):
        """``"sellmeier"``, ``"cauchy"`` or ``"constant"``."""
        if self.sellmeier_b:
            return "sellmeier"
        return "cauchy" if self.cauchy else "constant"

    def ior(self, lambda_nm):
        """n(lambda), float64, for wavelengths in nm inside ``valid_nm`` (see :func:`glass_ior`)."""
        lam_nm = _check_wavelength(lambda_nm, self)
        if self.model == "constant":
            return np.full(lam_nm.shape, float(self.constant))
        lam_um = lam_nm * 1e-3
        if self.model == "cauchy":
            return optics.cauchy_ior(lam_um, *self.cauchy)
        l2 = lam_um * lam_um
        n2 = 1.0 + sum(b * l2 / (l2 - c) for b, c in zip(self.sellmeier_b, self.sellmeier_c))
        return np.sqrt(n2)


def _check_wavelength(lambda_nm, spec):
    lam = np.asarray(lambda_nm, dtype=np.float64)
    lo, hi = spec.valid_nm
    if not np.all(np.isfinite(lam)):
        raise ValueError(f"wavelength must be finite (nm), got NaN or inf for glass {spec.name!r}")
    if np.any((lam < lo) | (lam > hi)):
        bad = lam[(lam < lo) | (lam > hi)].flat[0]
        hint = " (micrometres passed instead of nanometres?)" if bad < 10 else ""
        raise ValueError(f"wavelength {bad!r} nm is outside {lo:g}-{hi:g} nm, the valid range "
                         f"of glass {spec.name!r}{hint}")
    return lam


GLASSES = {
    "bk7": GlassSpec(
        name="bk7", description="SCHOTT N-BK7 borosilicate crown",
        source="SCHOTT data sheet via refractiveindex.info (PHYSICS.md section 4)",
        sellmeier_b=(1.03961212, 0.231792344, 1.01046945),
        sellmeier_c=(0.00600069867, 0.0200179144, 103.560653)),
    "fused_silica": GlassSpec(
        name="fused_silica", description="fused silica (amorphous SiO2)",
        source="Malitson 1965, JOSA 55, via refractiveindex.info (PHYSICS.md section 4)",
        sellmeier_b=(0.6961663, 0.4079426, 0.8974794),
        sellmeier_c=(0.0684043 ** 2, 0.1162414 ** 2, 9.896161 ** 2)),
    "sf11": GlassSpec(
        name="sf11", description="SCHOTT N-SF11 dense flint (strong dispersion)",
        source="SCHOTT data sheet as commonly reproduced [unconfirmed, PHYSICS.md section 4]",
        sellmeier_b=(1.73759695, 0.313747346, 1.89878101),
        sellmeier_c=(0.013188707, 0.0623068142, 155.23629)),
    "water": GlassSpec(
        name="water", description="distilled water at 20 C (n_d 1.3334, V_d 55.8)",
        source="Daimon & Masumura 2007, Appl. Opt. 46, 3811, via refractiveindex.info",
        sellmeier_b=(5.684027565e-1, 1.726177391e-1, 2.086189578e-2, 1.130748688e-1),
        sellmeier_c=(5.101829712e-3, 1.821153936e-2, 2.620722293e-2, 1.069792721e1),
        valid_nm=(300.0, 1129.0)),
    "diamond": GlassSpec(
        name="diamond", description="diamond (n_d 2.4175, V_d 55.3)",
        source="Peter 1923 two-term Sellmeier, via refractiveindex.info",
        sellmeier_b=(4.3356, 0.3306),
        sellmeier_c=(0.1060 ** 2, 0.1750 ** 2)),
}
"""Named glasses; keys are the names :func:`lookup` accepts (plus a few aliases)."""

_ALIASES = {"n-bk7": "bk7", "n-sf11": "sf11", "silica": "fused_silica",
            "fused silica": "fused_silica", "fused-silica": "fused_silica"}


def lookup(name):
    """The :class:`GlassSpec` called ``name`` (case-insensitive; "N-BK7" etc. accepted).

    Raises
    ------
    ValueError
        ``unknown glass 'x'; known glasses: bk7, diamond, ...`` for an unknown name.
    """
    if not isinstance(name, str):
        raise TypeError(f"glass name must be a string, got {type(name).__name__}")
    key = name.strip().lower()
    key = _ALIASES.get(key, key)
    if key not in GLASSES:
        raise ValueError(f"unknown glass {name!r}; known glasses: {', '.join(sorted(GLASSES))}")
    return GLASSES[key]


def _spec(name_or_spec):
    if isinstance(name_or_spec, GlassSpec):
        return name_or_spec
    if isinstance(name_or_spec, str):
        return lookup(name_or_spec)
    if isinstance(name_or_spec, numbers.Real) and not isinstance(name_or_spec, bool):
        return GlassSpec(name=f"constant {float(name_or_spec):g}", description="constant index",
                         source="user", constant=float(name_or_spec))
    raise TypeError("glass must be a catalogue name, a GlassSpec or a number, "
                    f"got {type(name_or_spec).__name__}")


def glass_ior(name_or_spec, lambda_nm):
    """Refractive index n(lambda) of a catalogue glass, float64.

    Source: Sellmeier/Cauchy models of PHYSICS.md section 4.

    Parameters
    ----------
    name_or_spec : str, GlassSpec or float; a catalogue name, a spec, or a constant index > 0.
    lambda_nm : array_like (...), float64, nanometres, inside the glass's valid range
        (300-2500 nm; 300-1129 nm for water).

    Returns
    -------
    float64 scalar for scalar input, else ndarray (...) float64.

    Raises
    ------
    ValueError
        For an unknown name or a wavelength outside the valid range (the message says
        when micrometres seem to have been passed).
    """
    n = _spec(name_or_spec).ior(lambda_nm)
    return n[()] if n.ndim == 0 else n


def n_d(name):
    """Index at the helium d line (587.56 nm) of a catalogue glass, as a float."""
    return float(glass_ior(name, optics.LAMBDA_D_NM))


def abbe(name):
    """Abbe number V_d = (n_d - 1)/(n_F - n_C) of a catalogue glass, as a float (inf if constant)."""
    spec = _spec(name)
    n = spec.ior(np.array([optics.LAMBDA_D_NM, optics.LAMBDA_F_NM, optics.LAMBDA_C_NM]))
    return float(optics.abbe_number(n[0], n[1], n[2]))


def cauchy_fit(name):
    """Two-term Cauchy coefficients (A, B in um^2) through n_d with the glass's n_F - n_C.

    ``B = (n_F - n_C) / (lambda_F^-2 - lambda_C^-2)``, ``A = n_d - B / lambda_d^2`` (lambda in um):
    the cheap model of the dispersion ladder, exact at d and on average over F to C.

    Source: PHYSICS.md section 4 (fit your own coefficients).
    """
    spec = _spec(name)
    lam_um = np.array([optics.LAMBDA_D_NM, optics.LAMBDA_F_NM, optics.LAMBDA_C_NM]) * 1e-3
    nd, nf, nc = spec.ior(lam_um * 1e3)
    B = (nf - nc) / (lam_um[1] ** -2 - lam_um[2] ** -2)
    return float(nd - B / lam_um[0] ** 2), float(B)
