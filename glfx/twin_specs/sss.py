"""Twin specs of :mod:`glfx.sss` (see :mod:`glfx.twin_specs` for the format)."""
from __future__ import annotations

import numpy as np

from ..sss import dipole_coefficients
from . import TINY, f32_grid, spec, table, unit

TWINS = "glfx.sss"


_WRAP_N_ROWS = [
    ("Lambert (w = 0), lit", 0.5, 0.0),
    ("Lambert (w = 0), facing away", -0.5, 0.0),
    ("full wrap (w = 1), back side", -1.0, 1.0),
    ("n_dot_l = -w (terminator)", -0.25, 0.25),
    ("n_dot_l = 1, w = 1 (1/2)", 1.0, 1.0),
    ("denormal n_dot_l", TINY, 0.0),
]
_WRAP_N_LABELS, _wrap_n_hard = table(_WRAP_N_ROWS, ("n_dot_l", "w"))


def _wrap_n_sample(rng, n):
    return f32_grid({"n_dot_l": rng.uniform(-1.0, 1.0, n), "w": rng.random(n)})


_BAND_ROWS = [
    ("D = 0 (band starts)", 0.0, 0.3),
    ("D = W (peak, 1)", 0.3, 0.3),
    ("D = 2W (band ends)", 0.6, 0.3),
    ("D beyond 2W", 0.9, 0.3),
    ("narrow band W = 1e-3 at its peak", 1e-3, 1e-3),
    ("wide band W = 0.5, D = 1", 1.0, 0.5),
    ("denormal D", TINY, 0.2),
]
_BAND_LABELS, _band_hard = table(_BAND_ROWS, ("diffuse", "width"))


def _band_sample(rng, n):
    return f32_grid({"diffuse": rng.random(n), "width": rng.uniform(0.02, 0.5, n)})


_FB_ROWS = [
    ("light straight behind, no distortion", (0, 0, 1), (0, 0, -1), (0, 0, 1), 0.0, 4.0, 1.0),
    ("light in front (no back light)", (0, 0, 1), (0, 0, 1), (0, 0, 1), 0.2, 4.0, 1.0),
    ("L = -N delta (bent vector is zero)", (0, 0, 1), (0, 0, -1), (0, 0, 1), 1.0, 2.0, 1.0),
    ("grazing view, distortion 0.5", (1, 0, 0), (-0.6, 0.0, -0.8), (0, 0, 1), 0.5, 3.0, 2.0),
    ("power 1, scale 0", (0, 0, 1), (0, 0, -1), (0, 1, 0), 0.3, 1.0, 0.0),
    ("high power 64", (0, 0.6, 0.8), (0, 0, -1), (0, 0, 1), 0.1, 64.0, 1.0),
]
_FB_LABELS, _fb_hard = table(_FB_ROWS, ("V", "L", "N", "distortion", "power", "scale"))


def _fb_sample(rng, n):
    return f32_grid({"V": unit(rng, n), "L": unit(rng, n), "N": unit(rng, n),
                      "distortion": rng.uniform(0.0, 1.0, n), "power": rng.uniform(0.5, 16.0, n),
                      "scale": rng.uniform(0.0, 4.0, n)})


_LS_ROWS = [
    ("the plane's centre", (0, 0, 0), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), 1.0),
    ("a corner of the map", (1, 1, 0.5), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), 1.0),
    ("behind the plane (negative depth)", (0.2, 0.1, -0.3), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), 2.0),
    ("oblique light, far origin", (0.3, -0.2, 0.5), (0, 4, 0), (1, 0, 0), (0, 0, 1), (0, -1, 0), 1.5),
]
_LS_LABELS, _ls_hard = table(_LS_ROWS, ("P", "origin", "right", "up", "direction", "extent"))


def _ls_sample(rng, n):
    d = unit(rng, n)
    helper = np.where(np.abs(d[:, 1:2]) > 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    right = np.cross(d, helper)
    right /= np.linalg.norm(right, axis=-1, keepdims=True)
    up = np.cross(right, d)
    return f32_grid({"P": rng.uniform(-2, 2, (n, 3)), "origin": rng.uniform(-3, 3, (n, 3)), "right": right,
                      "up": up, "direction": d, "extent": rng.uniform(0.5, 3.0, n)})


_PATH_ROWS = [
    ("on the lit surface (s = 0)", 1.0, 1.0),
    ("behind by bias (clamped to 0)", 0.999, 1.0),
    ("through a unit sphere", 2.0, 0.0),
    ("denormal difference", 1.0, 1.0 - 1e-7),
]
_PATH_LABELS, _path_hard = table(_PATH_ROWS, ("depth", "d_in"))


def _path_sample(rng, n):
    return f32_grid({"depth": rng.uniform(0.0, 4.0, n), "d_in": rng.uniform(0.0, 4.0, n)})


def _coeff_rows(sa, ssp, eta):
    c = dipole_coefficients(np.asarray(sa, float), np.asarray(ssp, float), eta)
    return tuple(tuple(float(x) for x in c[k]) for k in ("sigma_tr", "z_r", "z_v", "alpha_prime"))


_WAX = _coeff_rows((0.05, 0.2, 0.6), (8.0, 8.0, 8.0), 1.3)
_MILK = _coeff_rows((0.0014, 0.0025, 0.0142), (0.70, 1.22, 1.90), 1.3)
_CLEAR = _coeff_rows((0.0, 0.0, 0.0), (1.0, 2.0, 4.0), 1.0)
_DARK = _coeff_rows((2.0, 5.0, 9.0), (0.5, 0.5, 0.5), 1.5)
_DIPOLE_ROWS = [
    ("r = 0 (finite: z_r > 0)", 0.0) + _WAX,
    ("denormal r", TINY) + _WAX,
    ("near the source", 0.05) + _WAX,
    ("a mean free path away", 1.0) + _MILK,
    ("no absorption (sigma_tr = 0)", 0.5) + _CLEAR,
    ("far from the source (tiny values)", 40.0) + _WAX,
    ("strong absorption", 0.2) + _DARK,
]
_DIPOLE_NAMES = ("r", "sigma_tr", "z_r", "z_v", "alpha_prime")
_DIPOLE_LABELS, _dipole_hard = table(_DIPOLE_ROWS, _DIPOLE_NAMES)


def _dipole_sample(rng, n):
    sa = rng.uniform(0.0, 1.0, (n, 3)) ** 2
    ssp = rng.uniform(0.5, 10.0, (n, 3))
    c = dipole_coefficients(sa, ssp, rng.uniform(1.0, 1.6, (n, 1)))
    return f32_grid({"r": rng.uniform(0.0, 3.0, n), **c})


_FDR_ROWS = [("eta = 1 (index matched)", 1.0), ("eta = 1.3 (skin, milk)", 1.3), ("eta = 1.5 (glass)", 1.5),
             ("eta = 3 (top of the fit)", 3.0)]
_FDR_LABELS, _fdr_hard = table(_FDR_ROWS, ("eta",))


def _fdr_sample(rng, n):
    return f32_grid({"eta": rng.uniform(1.0, 3.0, n)})


_WRAP_ROWS = [
    ("Lambert (w = 0), lit", 0.5, 0.0),
    ("Lambert (w = 0), facing away", -0.5, 0.0),
    ("full wrap (w = 1), back side", -1.0, 1.0),
    ("n_dot_l = -w (terminator)", -0.25, 0.25),
    ("n_dot_l = 1, w = 0.5", 1.0, 0.5),
    ("denormal n_dot_l", TINY, 0.0),
]
_WRAP_LABELS, _wrap_hard = table(_WRAP_ROWS, ("n_dot_l", "w"))


def _wrap_sample(rng, n):
    return f32_grid({"n_dot_l": rng.uniform(-1.0, 1.0, n), "w": rng.random(n)})


_RD_ROWS = [
    ("r = 0", 0.0, 0.1, 1.0, 1.3),
    ("no absorption (sigma_a = 0)", 0.5, 0.0, 1.0, 1.3),
    ("no scattering (alpha' = 0)", 0.5, 0.1, 0.0, 1.3),
    ("far from the source (tiny value)", 50.0, 0.1, 1.0, 1.3),
    ("denormal r", TINY, 0.1, 1.0, 1.3),
    ("eta = 1 (F_dr ~ 0)", 0.5, 0.1, 1.0, 1.0),
    ("eta = 2.42", 0.5, 0.1, 1.0, 2.42),
    ("eta = 3 (top of the F_dr fit)", 0.5, 0.1, 1.0, 3.0),
    ("low absorption, sigma_a/sigma_s' = 0.002", 1.0, 0.0014, 0.70, 1.3),
]
_RD_LABELS, _rd_hard = table(_RD_ROWS, ("r", "sigma_a", "sigma_s_prime", "eta"))


def _rd_sample(rng, n):
    return f32_grid({
        "r": rng.uniform(0.0, 4.0, n),
        "sigma_a": rng.uniform(0.0, 0.5, n),
        "sigma_s_prime": rng.uniform(0.5, 3.0, n),
        "eta": rng.uniform(1.0, 1.6, n),
    })


TWIN_SPECS = {
    "wrap_diffuse": spec(_wrap_sample, _wrap_hard, _WRAP_LABELS, 1e-6, "optics/wrap_diffuse.glsl"),
    "dipole_rd": spec(_rd_sample, _rd_hard, _RD_LABELS, 1e-5, "optics/dipole.glsl",
                       rtol=1e-4),
    "jensen_fdr": spec(_fdr_sample, _fdr_hard, _FDR_LABELS, 1e-6, "optics/dipole.glsl"),
    "wrap_diffuse_normalised": spec(_wrap_n_sample, _wrap_n_hard, _WRAP_N_LABELS, 1e-6,
                                     "optics/wrap_diffuse.glsl"),
    "scatter_band": spec(_band_sample, _band_hard, _BAND_LABELS, 2e-6, "sss/scatter_band.glsl"),
    "frostbite_back_light": spec(_fb_sample, _fb_hard, _FB_LABELS, 2e-5, "sss/frostbite.glsl", rtol=1e-4),
    "light_space": spec(_ls_sample, _ls_hard, _LS_LABELS, 2e-6, "sss/light_space.glsl", rtol=1e-6),
    "depth_map_path": spec(_path_sample, _path_hard, _PATH_LABELS, 1e-6, "sss/light_space.glsl"),
    "dipole_profile": spec(_dipole_sample, _dipole_hard, _DIPOLE_LABELS, 1e-5, "sss/dipole_profile.glsl",
                            rtol=1e-4),
    "dipole_cumulative": spec(_dipole_sample, _dipole_hard, _DIPOLE_LABELS, 2e-6, "sss/dipole_profile.glsl",
                               rtol=1e-4),
}
"""Cross-language test registry: GLSL function name -> how to compare it with its twin."""

_HG_ROWS = [("isotropic g = 0", 0.3, 0.0), ("forward peak g = 0.9", 1.0, 0.9), ("backward g = 0.9", -1.0, 0.9),
            ("g = -0.5 backward peak", -1.0, -0.5), ("grazing cos 0, g = 0.5", 0.0, 0.5), ("tiny g", 0.7, 1e-4)]
_HG_LABELS, _hg_hard = table(_HG_ROWS, ("cos_theta", "g"))


def _hg_sample(rng, n):
    return f32_grid({"cos_theta": rng.uniform(-1.0, 1.0, n), "g": rng.uniform(-0.9, 0.9, n)})


_HGS_ROWS = [("u = 0, g = 0 (backward)", 0.0, 0.0), ("u -> 1, g = 0.9 (forward)", 0.9999, 0.9),
             ("u = 0.5, g = -0.5", 0.5, -0.5), ("g just above the isotropic cut", 0.3, 1.5e-3),
             ("g just below it", 0.3, 5e-4)]
_HGS_LABELS, _hgs_hard = table(_HGS_ROWS, ("u", "g"))


def _hgs_sample(rng, n):
    return f32_grid({"u": rng.random(n), "g": rng.uniform(-0.9, 0.9, n)})


_BEAM_ROWS = [
    ("planar, normal incidence (1)", (1, 0, 0), (0, 0, 1), (0, 0, 0), (0, 0, 0), (0, -1, 0), 0.5),
    ("planar, oblique (1/cos)", (1, 0, 0), (0, 0, 1), (0, 0, 0), (0, 0, 0), (0.6, -0.8, 0), 2.0),
    ("converging beam", (1, 0, 0), (0, 0, 1), (-0.2, 0, 0), (0, 0, -0.2), (0, -1, 0), 1.0),
    ("at the caustic (capped)", (1, 0, 0), (0, 0, 1), (-1, 0, 0), (0, 0, -1), (0, -1, 0), 1.0),
    ("s = 0", (0.3, 0, 0), (0, 0, 0.2), (-1, 0, 0), (0, 0, -1), (0, -1, 0), 0.0),
]
_BEAM_LABELS, _beam_hard = table(_BEAM_ROWS, ("ya", "yb", "dta", "dtb", "t", "s"))


def _beam_sample(rng, n):
    t = unit(rng, n)
    t[:, 1] = -np.abs(t[:, 1]) - 0.3
    t /= np.linalg.norm(t, axis=-1, keepdims=True)
    return f32_grid({"ya": rng.normal(size=(n, 3)), "yb": rng.normal(size=(n, 3)),
                     "dta": 0.3 * rng.normal(size=(n, 3)), "dtb": 0.3 * rng.normal(size=(n, 3)), "t": t,
                     "s": rng.uniform(0.0, 1.0, n)})


def _pcg_sample(rng, n):
    return {"v": rng.integers(0, 2 ** 32, n, dtype=np.uint64).astype(np.uint32)}


def _pcg_hard():
    return {"v": np.array([0, 1, 2 ** 31, 2 ** 32 - 1, 12345], np.uint32)}


def _slab_sample(rng, n):
    d = _dipole_sample(rng, n)
    d["s"] = d.pop("r")
    return d


def _slab_hard():
    d = _dipole_hard()
    d["s"] = d.pop("r")
    return d


TWIN_SPECS.update({
    "slab_transmittance": spec(_slab_sample, _slab_hard, _DIPOLE_LABELS, 2e-6, "sss/slab_transmittance.glsl",
                               rtol=2e-4),
    "hg_phase": spec(_hg_sample, _hg_hard, _HG_LABELS, 1e-6, "sss/random_walk.glsl", rtol=2e-5),
    # float32 cancellation in (1 + g^2 - q^2) / (2 g): about 6e-8 / |g|, at most 6e-5 above the isotropic cut 1e-3
    "hg_sample_cos": spec(_hgs_sample, _hgs_hard, _HGS_LABELS, 1e-4, "sss/random_walk.glsl"),
    "refracted_beam_ratio": spec(_beam_sample, _beam_hard, _BEAM_LABELS, 1e-5, "sss/random_walk.glsl", rtol=2e-4),
    "pcg_unit": spec(_pcg_sample, _pcg_hard, ("0", "1", "2^31", "2^32 - 1", "12345"), 0.0, "sss/random_walk.glsl"),
})

_THIN_ROWS = [
    ("zero thickness (a sheet)", 0.8, 0.0),
    ("zero chord (P faces the light)", 0.0, 0.6),
    ("chord along the tube, thin part", 3.5, 0.6),
    ("chord shorter than the thickness (near the terminator)", 0.1, 2.0),
    ("negative by bias (clamped to 0)", -1e-4, 0.5),
    ("equal", 0.6, 0.6),
    ("huge chord and thickness", 1e6, 3e5),
]
_THIN_LABELS, _thin_hard = table(_THIN_ROWS, ("chord", "thickness"))


def _thin_sample(rng, n):
    return f32_grid({"chord": rng.uniform(-0.1, 4.0, n), "thickness": rng.uniform(-0.1, 4.0, n)})


TWIN_SPECS.update({
    "thin_part_path": spec(_thin_sample, _thin_hard, _THIN_LABELS, 0.0, "sss/thin_path.glsl"),
})

_TABLE_ROWS, _TABLE_BANDS = 9, 4
_S_MAX = (2.0, 1.0, 0.5)


def _slab_table():
    """A fixed positive table (rows, bands, 3): the lookup is tested, not the walk that fills it."""
    t = np.random.default_rng(16).uniform(0.0, 0.4, (_TABLE_ROWS, _TABLE_BANDS, 3))
    t[0] = 0.0                                         # as the walk's: no scattered light through s = 0
    return {"u_slab_table": t.astype(np.float32).astype(np.float64)}


_TABLE_LOOKUP_ROWS = [
    ("zero thickness", 0.0, 0.7, _S_MAX, (1.0, 2.0, 4.0)),
    ("negative thickness (clamped to 0)", -0.3, 0.7, _S_MAX, (1.0, 2.0, 4.0)),
    ("on a row and a band centre", 0.125, 0.5 ** 0.5, (2.0, 0.5, 0.125), (1.0, 2.0, 4.0)),
    ("exactly s_max", 0.5, 0.9, (0.5, 0.5, 0.5), (1.0, 2.0, 4.0)),
    ("beyond the table (decays)", 3.0, 0.9, _S_MAX, (1.0, 2.0, 4.0)),
    ("far beyond the table (0)", 1e4, 0.9, _S_MAX, (1.0, 2.0, 4.0)),
    ("beyond with no decay (no absorption: last row)", 5.0, 0.4, _S_MAX, (0.0, 0.0, 0.0)),
    ("black absorption (decay 1e6 beyond)", 0.6, 0.4, _S_MAX, (1e6, 1e6, 1e6)),
    ("grazing exit mu = 0 (first band)", 0.4, 0.0, _S_MAX, (1.0, 2.0, 4.0)),
    ("along the normal mu = 1 (last band)", 0.4, 1.0, _S_MAX, (1.0, 2.0, 4.0)),
    ("mu > 1 (clamped)", 0.4, 1.5, _S_MAX, (1.0, 2.0, 4.0)),
    ("mu < 0 (clamped)", 0.4, -0.5, _S_MAX, (1.0, 2.0, 4.0)),
]
_TABLE_LOOKUP_LABELS, _table_lookup_hard = table(_TABLE_LOOKUP_ROWS, ("s", "mu", "s_max", "decay"))


def _table_lookup_sample(rng, n):
    return f32_grid({"s": rng.uniform(-0.1, 3.0, n), "mu": rng.uniform(-0.1, 1.1, n),
                     "s_max": rng.uniform(0.2, 2.5, (n, 3)), "decay": rng.uniform(0.0, 5.0, (n, 3))})


TWIN_SPECS.update({
    # float32 sqrt, floor at row and band edges (the bilinear weight is continuous there) and exp
    "slab_table_transmittance": spec(_table_lookup_sample, _table_lookup_hard, _TABLE_LOOKUP_LABELS, 2e-6,
                                     "sss/slab_table.glsl", rtol=1e-4,
                                     defines={"SSS_SLAB_ROWS": _TABLE_ROWS, "SSS_SLAB_BANDS": _TABLE_BANDS},
                                     textures=_slab_table),
})
