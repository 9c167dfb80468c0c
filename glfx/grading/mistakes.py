"""Known wrong versions of the assigned functions, in float64 numpy.

Each has the same arguments as the GLSL function it imitates. When a student's results miss
the reference but match one of these, the grader says which mistake it looks like (see
:data:`glfx.grading.registry.ASSIGNMENTS`). Several are the lecture slides' errata
(PHYSICS.md section 1); the others are the mistakes students make most often.
"""
from __future__ import annotations

import numpy as np

from .. import caustics, envmap, optics


def _f(x):
    return np.asarray(x, np.float64)


# ----------------------------------------------------------------------------- lat-long

def latlong_uv_v_flipped(d):
    """v measured from the bottom pole."""
    uv = envmap.latlong_uv(d)
    return np.stack([uv[..., 0], 1.0 - uv[..., 1]], -1)


def latlong_uv_no_offset(d):
    """u without the + 0.5 (the seam in the middle of the image)."""
    uv = envmap.latlong_uv(d)
    return np.stack([uv[..., 0] - 0.5, uv[..., 1]], -1)


def latlong_uv_mirrored(d):
    """u running the other way round (atan(-d.x, -d.z))."""
    d = _f(d)
    return envmap.latlong_uv(d * np.array([-1.0, 1.0, 1.0]))


def latlong_uv_atan_swapped(d):
    """atan(-d.z, d.x) instead of atan(d.x, -d.z)."""
    d = _f(d)
    uv = envmap.latlong_uv(d)
    u = 0.5 + np.arctan2(-d[..., 2], d[..., 0]) / (2 * np.pi)
    return np.stack([u, uv[..., 1]], -1)


def latlong_dir_theta_from_bottom(uv):
    """theta = pi (1 - v): the image upside down."""
    uv = _f(uv)
    return envmap.latlong_dir(np.stack([uv[..., 0], 1.0 - uv[..., 1]], -1))


def latlong_dir_no_offset(uv):
    """phi = 2 pi u (half a turn off)."""
    uv = _f(uv)
    return envmap.latlong_dir(np.stack([uv[..., 0] + 0.5, uv[..., 1]], -1))


def latlong_uv_degrees(d):
    """atan's radians divided as if they were degrees: u = 0.5 + atan(x, -z) / 360, v = atan(r, y) / 180."""
    d = _f(d)
    r = np.hypot(d[..., 0], d[..., 2])
    u = np.where(r < 1e-12, 0.5, 0.5 + np.arctan2(d[..., 0], -d[..., 2]) / 360.0)
    return np.stack([u, np.arctan2(r, d[..., 1]) / 180.0], -1)


def latlong_dir_degrees(uv):
    """Angles in degrees fed to sin and cos: phi = 360 (u - 0.5), theta = 180 v."""
    uv = _f(uv)
    phi, theta = 360.0 * (uv[..., 0] - 0.5), 180.0 * uv[..., 1]
    return np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)


# ----------------------------------------------------------------------------- refraction

def refract_bec97_slide_k(L, N, n):
    """The slide's k = n sqrt(1 + (w - n)(w + n)) (extra factor n)."""
    return optics.refract_bec97_slide(L, N, n)


def refract_bec97_eta_inverted(L, N, n):
    """n = n2/n1 (the slide's IOR) where n1/n2 is meant."""
    return optics.refract_bec97(L, N, 1.0 / _f(n))


def refract_bec97_l_as_i(L, N, n):
    """L taken as pointing toward the surface (the formula applied to -L)."""
    with np.errstate(invalid="ignore"):
        w = _f(n) * np.sum(-_f(L) * _f(N), -1)
        n = _f(n)
        rad = 1.0 + (w - n) * (w + n)
        k = np.sqrt(np.maximum(rad, 0.0))
        t = (w - k)[..., None] * _f(N) + n[..., None] * _f(L)
    return np.where((rad < 0)[..., None], 0.0, t)


def refract_bec97_no_tir(L, N, n):
    """No total-internal-reflection test: sqrt of a negative radicand (NaN in GLSL)."""
    L, N, n = _f(L), _f(N), _f(n)
    w = n * np.sum(L * N, -1)
    with np.errstate(invalid="ignore"):
        k = np.sqrt(1.0 + (w - n) * (w + n))
    return (w - k)[..., None] * N - n[..., None] * L


def refract_bec97_tir_clamped(L, N, n):
    """k = sqrt(max(radicand, 0)): total internal reflection clamped to a grazing direction."""
    L, N, n = _f(L), _f(N), _f(n)
    w = n * np.sum(L * N, -1)
    k = np.sqrt(np.maximum(1.0 + (w - n) * (w + n), 0.0))
    return (w - k)[..., None] * N - n[..., None] * L


def refract_bec97_slide_normalised(L, N, n):
    """The slide's k (extra factor n), then normalize(): unit length, wrong direction."""
    t = optics.refract_bec97_slide(L, N, n)
    with np.errstate(invalid="ignore", divide="ignore"):
        norm = np.linalg.norm(t, axis=-1, keepdims=True)
        return np.where(norm > 0.0, t / np.where(norm > 0.0, norm, 1.0), 0.0)


# ----------------------------------------------------------------------------- Fresnel

def _r0(n1, n2):
    return ((_f(n1) - _f(n2)) / (_f(n1) + _f(n2))) ** 2


def fresnel_schlick_slide_exponent(cos_i, n1, n2):
    """The slide's R0 + (1 - R0)^5 cos^5."""
    c = np.clip(_f(cos_i), 0.0, 1.0)
    r0 = _r0(n1, n2)
    return r0 + (1.0 - r0) ** 5 * c ** 5


def fresnel_schlick_theta_i_inside(cos_i, n1, n2):
    """Schlick with cos(theta_i) on both sides of the interface (no theta_t, no TIR)."""
    c = np.clip(_f(cos_i), 0.0, 1.0)
    r0 = _r0(n1, n2)
    return r0 + (1.0 - r0) * (1.0 - c) ** 5


def fresnel_schlick_r0_not_squared(cos_i, n1, n2):
    """R0 = |n1 - n2| / (n1 + n2), not squared (theta_t handled correctly)."""
    ci = np.clip(_f(cos_i), 0.0, 1.0)
    n1, n2 = np.broadcast_arrays(_f(n1), _f(n2))
    r0 = np.abs(n1 - n2) / (n1 + n2)
    k = 1.0 - (n1 / n2) ** 2 * (1.0 - ci * ci)
    c = np.where(n1 > n2, np.sqrt(np.maximum(k, 0.0)), ci)
    r = r0 + (1.0 - r0) * (1.0 - c) ** 5
    return np.where((n1 > n2) & (k <= 0.0), 1.0, r)


def fresnel_schlick_theta_t_entering(cos_i, n1, n2):
    """Schlick with cos(theta_t) in both directions (entering the denser medium too)."""
    ci = np.clip(_f(cos_i), 0.0, 1.0)
    n1, n2 = np.broadcast_arrays(_f(n1), _f(n2))
    r0 = _r0(n1, n2)
    k = 1.0 - (n1 / n2) ** 2 * (1.0 - ci * ci)
    c = np.sqrt(np.maximum(k, 0.0))
    r = r0 + (1.0 - r0) * (1.0 - c) ** 5
    r = np.where(k <= 0.0, 1.0, r)
    return np.where(np.abs(n1 - n2) < 1e-6, 0.0, r)


def fresnel_schlick_no_matched_case(cos_i, n1, n2):
    """Schlick, right everywhere except equal indices: (1 - c)^5 where there is no interface."""
    ci = np.clip(_f(cos_i), 0.0, 1.0)
    n1, n2 = np.broadcast_arrays(_f(n1), _f(n2))
    right = optics.fresnel_schlick(ci, n1, n2)
    return np.where(np.abs(n1 - n2) < 1e-6, (1.0 - ci) ** 5, right)


def _rs_rp(cos_i, n1, n2):
    ci = np.clip(_f(cos_i), 0.0, 1.0)
    n1, n2 = _f(n1), _f(n2)
    k = 1.0 - (n1 / n2) ** 2 * (1.0 - ci * ci)
    ct = np.sqrt(np.maximum(k, 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)
        rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct)
    return rs, rp, k <= 0.0


def fresnel_exact_minus(cos_i, n1, n2):
    """The slide's sign: (rs^2 - rp^2) / 2."""
    rs, rp, tir = _rs_rp(cos_i, n1, n2)
    return np.where(tir, 1.0, 0.5 * (rs * rs - rp * rp))


def fresnel_exact_no_half(cos_i, n1, n2):
    """rs^2 + rp^2 without the 1/2."""
    rs, rp, tir = _rs_rp(cos_i, n1, n2)
    return np.where(tir, 1.0, rs * rs + rp * rp)


def fresnel_exact_n_swapped(cos_i, n1, n2):
    """n1 and n2 exchanged."""
    return optics.fresnel_exact(cos_i, n2, n1)


# ----------------------------------------------------------------------------- absorption

def absorption_sigma_log10(color, depth):
    """-log10(color) / depth."""
    return optics.absorption_sigma(color, depth) / np.log(10.0)


def absorption_sigma_positive_log(color, depth):
    """ln(color) / depth (the minus sign missing)."""
    return -optics.absorption_sigma(color, depth)


def absorption_sigma_times_depth(color, depth):
    """-ln(color) * depth."""
    c = np.clip(_f(color), 1e-4, 1.0)
    return -np.log(c) * _f(depth)[..., None]


def absorption_sigma_unclamped(color, depth):
    """-ln(color) / depth without clamping black to 1e-4 (inf for a black channel)."""
    with np.errstate(divide="ignore"):
        return -np.log(_f(color)) / _f(depth)[..., None]


def beer_lambert_no_minus(sigma, d):
    """exp(+sigma d)."""
    with np.errstate(over="ignore"):
        return np.exp(np.minimum(_f(sigma) * np.maximum(_f(d), 0.0)[..., None], 80.0))


def beer_lambert_negative_d(sigma, d):
    """exp(-sigma d) without clamping d at 0."""
    with np.errstate(over="ignore"):
        return np.exp(-np.minimum(_f(sigma) * _f(d)[..., None], 80.0))


# ----------------------------------------------------------------------------- thickness

def two_pass_thickness_signed(t_front, t_back, start_inside):
    """t_back - t_front, nothing clamped, no missing faces handled."""
    return _f(t_back) - _f(t_front)


def two_pass_thickness_swapped(t_front, t_back, start_inside):
    """max(t_front - t_back, 0)."""
    return np.maximum(_f(t_front) - _f(t_back), 0.0)


def two_pass_thickness_sum(t_front, t_back, start_inside):
    """t_front + t_back."""
    return _f(t_front) + _f(t_back)


def two_pass_thickness_no_missing_front(t_front, t_back, start_inside):
    """max(t_back - t_front, 0) everywhere: a missing front face (t_front = 0) gives t_back
    even with the camera outside."""
    return np.where(_f(t_back) > 0.0, np.maximum(_f(t_back) - _f(t_front), 0.0), 0.0)


def two_pass_thickness_no_inside(t_front, t_back, start_inside):
    """0 wherever the front face is missing, even with the camera inside the object."""
    tf, tb = _f(t_front), _f(t_back)
    return np.where((tb > 0.0) & (tf > 0.0), np.maximum(tb - tf, 0.0), 0.0)


# ----------------------------------------------------------------------------- wrap lighting

def wrap_diffuse_not_normalised(n_dot_l, w):
    """max(N.L + w, 0): the wrap without dividing by (1 + w)."""
    return np.maximum(_f(n_dot_l) + _f(w), 0.0)


def wrap_diffuse_unclamped(n_dot_l, w):
    """(N.L + w) / (1 + w) without max(., 0): negative light past the wrapped terminator."""
    return (_f(n_dot_l) + _f(w)) / (1.0 + _f(w))


def wrap_diffuse_clamped_first(n_dot_l, w):
    """(max(N.L, 0) + w) / (1 + w): N.L clamped before wrapping, so the dark side glows w / (1 + w)."""
    return (np.maximum(_f(n_dot_l), 0.0) + _f(w)) / (1.0 + _f(w))


def wrap_diffuse_hill(n_dot_l, w):
    """Hill's normalised form (N.L + w) / (1 + w)^2 where Green's is asked for."""
    return np.maximum(_f(n_dot_l) + _f(w), 0.0) / (1.0 + _f(w)) ** 2


def wrap_diffuse_normalised_once(n_dot_l, w):
    """Green's (N.L + w) / (1 + w): divided by (1 + w) once, not twice."""
    return optics.wrap_diffuse(n_dot_l, w)


# ----------------------------------------------------------------------------- caustics

def _hit(S, T, floor_y, misses):
    S, T = np.broadcast_arrays(_f(S), _f(T))
    floor_y = np.broadcast_to(_f(floor_y), S.shape[:-1])
    with np.errstate(all="ignore"):
        s = (floor_y - S[..., 1]) / np.where(misses, -1.0, T[..., 1])
    hit = S + s[..., None] * T
    below = np.stack([S[..., 0], floor_y, S[..., 2]], axis=-1)
    return np.where(misses[..., None], below, np.stack([hit[..., 0], floor_y, hit[..., 2]], axis=-1))


def _guarded(S, N, light_dir, T, floor_y):
    N, L = np.broadcast_arrays(_f(N), _f(light_dir))
    misses = (np.sum(L * N, -1) >= 0.0) | (_f(T)[..., 1] > -1e-6)
    return _hit(S, T, floor_y, misses)


def refract_to_floor_eta_inverted(S, N, light_dir, eta, floor_y):
    """refract(l, N, 1/eta): water to air where air to water is meant."""
    return caustics.refract_to_floor(S, N, light_dir, 1.0 / _f(eta), floor_y)


def refract_to_floor_normal_flipped(S, N, light_dir, eta, floor_y):
    """refract(l, -N, eta): the downward normal (GLSL refract wants N against the incident ray)."""
    N = _f(N)
    T = optics.refract(np.broadcast_to(_f(light_dir), N.shape), -N, np.broadcast_to(_f(eta), N.shape[:-1]))
    return _guarded(S, N, light_dir, T, floor_y)


def refract_to_floor_unbent(S, N, light_dir, eta, floor_y):
    """The light direction itself, not refracted: x1 = S + l (y_floor - S_y) / l_y."""
    N = _f(N)
    return _guarded(S, N, light_dir, np.broadcast_to(_f(light_dir), N.shape), floor_y)


def refract_to_floor_unguarded(S, N, light_dir, eta, floor_y):
    """S + T (y_floor - S_y) / T_y with no test for a facet facing away or a T that misses the floor."""
    N = _f(N)
    T = optics.refract(np.broadcast_to(_f(light_dir), N.shape), N, np.broadcast_to(_f(eta), N.shape[:-1]))
    return _hit(S, T, floor_y, np.zeros(N.shape[:-1], bool))
