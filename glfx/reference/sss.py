"""Float64 oracles for subsurface scattering (PHYSICS.md section 8).

- :func:`random_walk_slab`: Monte Carlo random walk in a slab behind a Fresnel boundary, lit by a
  pencil beam at normal incidence: ground truth for the diffusion (dipole) model on flat slabs.
- :func:`sphere_dipole_exitance` and :func:`dipole_sphere_image`: Jensen's dipole BSSRDF
  integrated by quadrature over an exact sphere lit by directional lights, the reference image
  of the ``sss`` ladder (multiple scattering only, Fresnel transmission at entry and exit,
  r = the straight-line distance between entry and exit points, as Jensen does).
- :func:`wrap_sphere_image`, :func:`frostbite_sphere_image`: the cheap rungs' formulas on the
  exact sphere, float64 twins of the GPU rungs at the image level.
- :func:`local_thickness_raycast`: the Frostbite precompute by trimesh ray casting (the GPU
  computes the same rays in glfx/passes/sss.py).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from .. import optics, sss

__all__ = ["random_walk_slab", "sphere_dipole_exitance", "dipole_sphere_image", "sphere_pixels",
           "wrap_sphere_image", "frostbite_sphere_image", "local_thickness_raycast", "cosine_directions",
           "SPHERE_LOCAL_THICKNESS", "chandrasekhar_h", "half_space_radiance", "slab_radiance",
           "sphere_light_connection", "sphere_single_scatter_image", "slab_walk_table"]

SPHERE_LOCAL_THICKNESS = 4.0 / 3.0
"""Cosine-weighted mean inward chord of a sphere, in radii: E[2R cos theta] = 4R/3 everywhere."""


# ----------------------------------------------------------------------------- Monte Carlo slab

def _scatter(dx, dy, dz, g, rng):
    """New unit directions after Henyey-Greenstein scattering of (dx, dy, dz) (isotropic for g = 0)."""
    n = len(dx)
    u, phi = rng.random(n), 2.0 * math.pi * rng.random(n)
    if abs(g) < 1e-6:
        c = 2.0 * u - 1.0
        s = np.sqrt(np.maximum(1.0 - c * c, 0.0))
        return s * np.cos(phi), s * np.sin(phi), c
    q = (1.0 - g * g) / (1.0 - g + 2.0 * g * u)
    c = np.clip((1.0 + g * g - q * q) / (2.0 * g), -1.0, 1.0)
    s = np.sqrt(np.maximum(1.0 - c * c, 0.0))
    cp, sp = np.cos(phi), np.sin(phi)
    polar = np.abs(dz) > 0.99999
    den = np.sqrt(np.maximum(1.0 - dz * dz, 1e-300))
    nx = np.where(polar, s * cp, s * (dx * dz * cp - dy * sp) / den + dx * c)
    ny = np.where(polar, s * sp, s * (dy * dz * cp + dx * sp) / den + dy * c)
    nz = np.where(polar, np.sign(dz) * c, -s * cp * den + dz * c)
    return nx, ny, nz


def _check_coefficients(sigma_a, sigma_s, g, eta):
    for name, v in (("sigma_a", sigma_a), ("sigma_s", sigma_s)):
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"random_walk_slab {name} must be finite and >= 0; got {v!r}")
    if sigma_a + sigma_s <= 0:
        raise ValueError("random_walk_slab needs sigma_a + sigma_s > 0: a vacuum has no random walk")
    if not -1.0 < g < 1.0:
        raise ValueError(f"random_walk_slab g must be in (-1, 1); got {g!r}")
    if not 1.0 <= eta <= 3.0:
        raise ValueError(f"random_walk_slab eta must be in [1, 3]; got {eta!r}")


def random_walk_slab(sigma_a, sigma_s, g=0.0, eta=1.3, n_paths=20000, thickness=math.inf, seed=0,
                     r_max=None, bins=64):
    """Monte Carlo random walk of a pencil beam entering a slab at normal incidence.

    Photons refract in at the origin (weight ``1 - R0``), fly exponential steps of mean
    ``1/sigma_t``, scatter with the Henyey-Greenstein phase function and keep the albedo
    ``sigma_s/sigma_t`` of their weight at each event (Russian roulette below 1e-4). At the top
    (and bottom) boundary the exact unpolarised Fresnel reflectance splits the weight into the
    part that leaves and the part reflected back in (total internal reflection beyond the
    critical angle). Float64 throughout.

    Parameters
    ----------
    sigma_a, sigma_s : float
        Absorption and scattering coefficients, 1 / length, >= 0 with a positive sum.
    g : float, default 0.0
        Henyey-Greenstein mean cosine, in (-1, 1).
    eta : float, default 1.3
        Index of the slab relative to the outside, in [1, 3].
    n_paths : int, default 20000
        Photons, >= 100. The statistical error of a total is about ``1/sqrt(n_paths)`` of it.
    thickness : float, default inf
        Slab thickness, length, > 0 (inf: semi-infinite, as the dipole assumes).
    seed : int, default 0
    r_max : float, optional
        Outer radius of the profile histogram, length; default ``8 / sigma_tr`` (or
        ``20 / sigma_t'`` when nothing is absorbed).
    bins : int, default 64
        Rings of the profile histogram, >= 1.

    Returns
    -------
    dict
        ``R_multiple`` and ``R_single``: diffuse reflectance after two or more and after exactly
        one scattering event (the dipole models ``R_multiple``); ``R_specular``: ``R0``;
        ``T``: transmittance out of the bottom (0 for a semi-infinite slab); ``absorbed``;
        ``r`` (bins,) ring centres and ``profile`` (bins,) the multiple-scattering reflectance
        per unit area in each ring (1 / length^2, comparable with R_d(r)).
    """
    sigma_a, sigma_s, g, eta = float(sigma_a), float(sigma_s), float(g), float(eta)
    _check_coefficients(sigma_a, sigma_s, g, eta)
    n_paths = int(n_paths)
    if n_paths < 100:
        raise ValueError(f"random_walk_slab needs n_paths >= 100; got {n_paths}")
    if not thickness > 0:
        raise ValueError(f"random_walk_slab thickness must be > 0; got {thickness!r}")
    sigma_t = sigma_a + sigma_s
    albedo = sigma_s / sigma_t
    if r_max is None:
        tr = math.sqrt(3.0 * sigma_a * (sigma_a + (1 - g) * sigma_s))
        r_max = 8.0 / tr if tr > 0 else 20.0 / (sigma_a + (1 - g) * sigma_s)
    rng = np.random.default_rng(seed)
    r0 = float(optics.fresnel_r0(1.0, eta))
    x, y, z = np.zeros(n_paths), np.zeros(n_paths), np.zeros(n_paths)
    dx, dy, dz = np.zeros(n_paths), np.zeros(n_paths), np.ones(n_paths)
    w = np.full(n_paths, 1.0 - r0)
    events = np.zeros(n_paths, np.int64)
    tally = {"single": 0.0, "multiple": 0.0, "T": 0.0}
    edges = np.linspace(0.0, r_max, int(bins) + 1)
    ring = np.zeros(int(bins))
    while len(w):
        step = -np.log1p(-rng.random(len(w))) / sigma_t
        z_new = z + dz * step
        top, bottom = z_new < 0.0, z_new > thickness
        out = top | bottom
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(out, (np.where(top, 0.0, thickness) - z) / dz, step)
        x, y, z = x + dx * t, y + dy * t, np.where(top, 0.0, np.where(bottom, thickness, z_new))
        if out.any():
            R = optics.fresnel_exact(np.abs(dz[out]), eta, 1.0)
            leave = w[out] * (1.0 - R)
            up = top[out]
            one = events[out] == 1
            tally["single"] += float(leave[up & one].sum())
            tally["multiple"] += float(leave[up & ~one].sum())
            tally["T"] += float(leave[~up].sum())
            m = up & ~one
            ring += np.histogram(np.hypot(x[out][m], y[out][m]), edges, weights=leave[m])[0]
            w[out] *= R
            dz[out] = -dz[out]
        inside = ~out
        k = int(inside.sum())
        if k:
            dx[inside], dy[inside], dz[inside] = _scatter(dx[inside], dy[inside], dz[inside], g, rng)
            w[inside] *= albedo
            events[inside] += 1
        low = w < 1e-3
        if low.any():
            survive = rng.random(int(low.sum())) < 0.1
            w[low] = np.where(survive, w[low] * 10.0, 0.0)
        keep = w > 0.0
        x, y, z, dx, dy, dz, w, events = (a[keep] for a in (x, y, z, dx, dy, dz, w, events))
    area = math.pi * (edges[1:] ** 2 - edges[:-1] ** 2)
    R_single, R_multiple, T = (tally[k] / n_paths for k in ("single", "multiple", "T"))
    return {"R_multiple": R_multiple, "R_single": R_single, "R_specular": r0, "T": T,
            "absorbed": 1.0 - r0 - R_single - R_multiple - T,
            "r": 0.5 * (edges[1:] + edges[:-1]), "profile": ring / n_paths / area}


# ----------------------------------------------------------------------------- dipole on a sphere

def _transmittance_in(cos_i, eta):
    """Fresnel transmittance ``1 - R`` of light entering from outside at cos_i (0 where cos_i <= 0)."""
    c = np.clip(cos_i, 0.0, 1.0)
    return np.where(cos_i > 0.0, 1.0 - optics.fresnel_exact(c, 1.0, eta), 0.0)


@functools.lru_cache(maxsize=16)
def _irradiance_rings(radius, eta, n_gamma, n_r, n_phi, r_min):
    """G(gamma, r) = int_0^2pi F_t(c) max(c, 0) dphi on the sphere, ``c = N(x) . L``, and the r grid.

    x lies at chord distance r from x_o (polar angle theta = 2 asin(r/2R) about x_o's normal),
    azimuth phi from the plane holding the light; the light is gamma from x_o's normal.
    """
    gamma = np.linspace(0.0, math.pi, n_gamma)
    r = np.exp(np.linspace(math.log(r_min), math.log(2.0 * radius), n_r))
    theta = 2.0 * np.arcsin(np.clip(r / (2.0 * radius), 0.0, 1.0))
    phi = np.linspace(0.0, math.pi, n_phi)
    wphi = np.full(n_phi, math.pi / (n_phi - 1))
    wphi[[0, -1]] *= 0.5
    G = np.empty((n_gamma, n_r))
    for k, gm in enumerate(gamma):
        c = np.cos(theta)[:, None] * math.cos(gm) + np.sin(theta)[:, None] * math.sin(gm) * np.cos(phi)[None]
        G[k] = 2.0 * (_transmittance_in(c, eta) * np.maximum(c, 0.0)) @ wphi
    return gamma, r, G


def sphere_dipole_exitance(gamma, radius, material, n_r=320, n_phi=121, n_gamma=181):
    """Jensen's multiple-scattering exitance on a sphere lit by a unit directional light.

    ``B(gamma) = int_S R_d(|x - x_o|) F_t(N(x).L) max(N(x).L, 0) dA(x)`` for a point x_o whose
    normal is gamma from the light, by quadrature in chord distance r (log-spaced, dA = r dr dphi
    on a sphere exactly) and azimuth; the disc r < r_min uses the closed form
    :func:`glfx.sss.dipole_cumulative`. The radiance toward a viewer is
    ``F_t(N.V) / pi * E * B`` (Jensen 2001's S_d with its two Fresnel transmittances).

    Parameters
    ----------
    gamma : array_like (...), float64, radians in [0, pi]: angle between N(x_o) and the light.
    radius : float, world units, > 0.
    material : glfx.Translucent
    n_r, n_phi, n_gamma : int, default 320, 121, 181
        Quadrature nodes in r, in phi over [0, pi] (symmetric), and the gamma table; the
        defaults agree with 960 x 321 nodes to 1e-3 relative (0.25 s).

    Returns
    -------
    ndarray (..., 3) float64 >= 0, unitless (exitance per unit irradiance), per channel.
    """
    if not radius > 0:
        raise ValueError(f"sphere radius must be > 0; got {radius!r}")
    co = material.dipole_coefficients()
    r_min = 1e-3 * float(np.min(co["z_r"]))
    gam, r, G = _irradiance_rings(float(radius), float(material.ior), n_gamma, n_r, n_phi, r_min)
    rd = sss.dipole_profile(r, co["sigma_tr"], co["z_r"], co["z_v"], co["alpha_prime"])      # (n_r, 3)
    f = (G[:, :, None] * rd[None] * (r * r)[None, :, None])                                   # d r = r d(log r)
    h = np.diff(np.log(r))
    table = 0.5 * np.sum((f[:, 1:] + f[:, :-1]) * h[None, :, None], axis=1)
    table += G[:, :1] / (2 * math.pi) * sss.dipole_cumulative(r_min, co["sigma_tr"], co["z_r"], co["z_v"],
                                                               co["alpha_prime"])[None]
    g = np.clip(np.asarray(gamma, np.float64), 0.0, math.pi)
    return np.stack([np.interp(g, gam, table[:, c]) for c in range(3)], axis=-1)


def sphere_pixels(camera, width, height, centre=(0.0, 0.0, 0.0), radius=1.0):
    """Exact ray-sphere hits of the pixel centres: ``(mask, P, N, V)``.

    Returns
    -------
    mask : (H, W) bool; P, N, V : (H, W, 3) float64 world position, outward normal and unit
    vector toward the eye (zeros where missed).
    """
    dirs = camera.rays(width, height)
    eye, c = np.asarray(camera.eye, np.float64), np.asarray(centre, np.float64)
    oc = eye - c
    b = dirs @ oc
    disc = b * b - (oc @ oc - radius * radius)
    mask = disc >= 0.0
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    mask &= t > 0.0
    P = np.where(mask[..., None], eye + t[..., None] * dirs, 0.0)
    N = np.where(mask[..., None], (P - c) / radius, 0.0)
    return mask, P, N, np.where(mask[..., None], -dirs, 0.0)


def _lights(lights):
    return [(-np.asarray(li.direction, np.float64), np.asarray(li.color, np.float64)) for li in lights]


def dipole_sphere_image(camera, width, height, material, lights, centre=(0.0, 0.0, 0.0), radius=1.0):
    """The ``sss`` ladder's reference: the dipole BSSRDF on an exact sphere, float64.

    ``L_o = F_t(N.V)/pi * sum_j E_j B(gamma_j)`` (:func:`sphere_dipole_exitance`); pixels off the
    sphere are 0. Row 0 is the top of the image.

    Parameters
    ----------
    camera : glfx.Camera
    width, height : int, pixels, > 0.
    material : glfx.Translucent
    lights : list of glfx.Light
    centre : (3,) float, world units; radius : float, world units, > 0.

    Returns
    -------
    ndarray (H, W, 3) float32, linear radiance.
    """
    mask, P, N, V = sphere_pixels(camera, width, height, centre, radius)
    out = np.zeros((height, width, 3))
    ft_out = _transmittance_in(np.sum(N * V, -1), material.ior)
    for L, E in _lights(lights):
        gamma = np.arccos(np.clip(N @ L, -1.0, 1.0))
        out += E * sphere_dipole_exitance(gamma, radius, material)
    out *= (ft_out / math.pi)[..., None]
    return np.where(mask[..., None], out, 0.0).astype(np.float32)


def wrap_sphere_image(camera, width, height, material, lights, centre=(0.0, 0.0, 0.0), radius=1.0,
                      energy="normalised"):
    """The ``wrap`` rung's formula on the exact sphere (float64 twin of the GPU image):
    ``E/pi [albedo D + scatter_color s(D)]``, D = wrap_diffuse_normalised(N.L, w) (``energy="slide"``:
    wrap_diffuse(N.L, w)), s = scatter_band(D, W)."""
    mask, P, N, V = sphere_pixels(camera, width, height, centre, radius)
    out = np.zeros((height, width, 3))
    wrap = sss.wrap_diffuse_normalised if energy == "normalised" else optics.wrap_diffuse
    for L, E in _lights(lights):
        D = wrap(np.clip(N @ L, -1, 1), material.wrap)
        band = sss.scatter_band(D, material.scatter_width)
        out += E * (np.asarray(material.albedo) * D[..., None] + np.asarray(material.scatter_color) * band[..., None])
    return np.where(mask[..., None], out / math.pi, 0.0).astype(np.float32)


def frostbite_sphere_image(camera, width, height, material, lights, centre=(0.0, 0.0, 0.0), radius=1.0):
    """The ``frostbite`` rung's formula on the exact sphere, whose local thickness is 4R/3 everywhere:
    ``albedo E/pi [max(N.L, 0) + t_local (I_back + ambient)]``, ``t_local = exp(-sigma_tr 4R/3)``."""
    mask, P, N, V = sphere_pixels(camera, width, height, centre, radius)
    t_local = np.exp(-material.sigma_tr * SPHERE_LOCAL_THICKNESS * radius)
    out = np.zeros((height, width, 3))
    for L, E in _lights(lights):
        Lb = np.broadcast_to(L, N.shape)
        back = sss.frostbite_back_light(V, Lb, N, material.distortion, material.power, material.scale)
        lit = np.maximum(N @ L, 0.0)
        out += E * (lit[..., None] + t_local * (back[..., None] + material.ambient))
    out *= np.asarray(material.albedo) / math.pi
    return np.where(mask[..., None], out, 0.0).astype(np.float32)


# ----------------------------------------------------------------------------- local thickness

def cosine_directions(k):
    """``k`` cosine-weighted directions about +z (Hammersley points, deterministic), (k, 3) float64."""
    k = int(k)
    if k < 1:
        raise ValueError(f"need at least one direction; got {k}")
    i = np.arange(k)
    u = (i + 0.5) / k
    bits = i.astype(np.uint32)
    bits = ((bits << 16) | (bits >> 16)) & 0xFFFFFFFF
    bits = ((bits & 0x55555555) << 1) | ((bits & 0xAAAAAAAA) >> 1)
    bits = ((bits & 0x33333333) << 2) | ((bits & 0xCCCCCCCC) >> 2)
    bits = ((bits & 0x0F0F0F0F) << 4) | ((bits & 0xF0F0F0F0) >> 4)
    bits = ((bits & 0x00FF00FF) << 8) | ((bits & 0xFF00FF00) >> 8)
    v = bits.astype(np.float64) / 2.0 ** 32
    r, phi = np.sqrt(u), 2.0 * math.pi * v
    return np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(np.maximum(1.0 - u, 0.0))], axis=-1)


def tangent_frames(n):
    """Unit tangents ``(t, b)`` completing each unit vector of ``n`` (..., 3) to a right-handed frame."""
    helper = np.where(np.abs(n[..., 2:3]) < 0.9, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    t = np.cross(helper, n)
    t /= np.linalg.norm(t, axis=-1, keepdims=True)
    return t, np.cross(n, t)


def local_thickness_raycast(mesh, vertices, directions, epsilon=None):
    """Frostbite's local thickness by trimesh ray casting: the mean distance to the far side along
    cosine-weighted directions about the inward normal (ambient occlusion of the inverted normals).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Object space, outward vertex normals.
    vertices : array_like of int
        Which vertices to compute (ray casting costs about 1 ms per ray here).
    directions : (K, 3) float64
        Unit directions about +z (:func:`cosine_directions`), mapped onto each inward normal.
    epsilon : float, optional
        Ray offset into the object, world units; default 1e-5 of the mesh size.

    Returns
    -------
    ndarray (len(vertices),) float64, world units; 0 where no ray hits (an open mesh).
    """
    from .multiple_refraction import first_hits
    idx = np.asarray(vertices, np.int64)
    p = np.asarray(mesh.vertices, np.float64)[idx]
    n = -np.asarray(mesh.vertex_normals, np.float64)[idx]
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    t, b = tangent_frames(n)
    dirs = np.asarray(directions, np.float64)
    d = (dirs[None, :, 0:1] * t[:, None] + dirs[None, :, 1:2] * b[:, None] + dirs[None, :, 2:3] * n[:, None])
    eps = epsilon if epsilon is not None else 1e-5 * (float(np.ptp(mesh.vertices, axis=0).max()) or 1.0)
    o = np.repeat(p + eps * n, len(dirs), axis=0)
    hit, _, dist = first_hits(mesh, o, d.reshape(-1, 3))
    dist = np.where(hit, dist + eps, 0.0).reshape(len(idx), len(dirs))
    count = hit.reshape(len(idx), len(dirs)).sum(1)
    return np.where(count > 0, dist.sum(1) / np.maximum(count, 1), 0.0)


# ----------------------------------------------------------------------------- index-matched half space (exact)

@functools.lru_cache(maxsize=32)
def _h_nodes(albedo, n):
    x, wq = np.polynomial.legendre.leggauss(int(n))
    mu, wq = 0.5 * (x + 1.0), 0.5 * wq
    H = np.ones(len(mu))
    kernel = wq[None, :] / (mu[:, None] + mu[None, :])
    for _ in range(20000):
        new = 1.0 / (1.0 - 0.5 * albedo * mu * (kernel @ H))
        if np.max(np.abs(new - H)) < 1e-14:
            H = new
            break
        H = new
    return mu, wq, H


def chandrasekhar_h(mu, albedo, nodes=96):
    """Chandrasekhar's H function of isotropic scattering with single-scattering albedo ``albedo``.

    Solves ``H(mu) = 1 / (1 - a/2 mu int_0^1 H(mu') / (mu + mu') dmu')`` by iteration on
    Gauss-Legendre nodes (float64; it rises monotonically from H = 1), then evaluates that form at
    ``mu`` (Chandrasekhar 1960, "Radiative Transfer", ch. V). H(1) = 2.9078 for a = 1.

    Parameters
    ----------
    mu : array_like (...), float64, cosines in [0, 1].
    albedo : float, in [0, 1].
    nodes : int, default 96

    Returns
    -------
    ndarray (...) float64 >= 1.
    """
    a = float(albedo)
    if not 0.0 <= a <= 1.0:
        raise ValueError(f"chandrasekhar_h albedo must lie in [0, 1]; got {albedo!r}")
    m, wq, H = _h_nodes(a, int(nodes))
    mu = np.clip(np.asarray(mu, np.float64), 0.0, 1.0)
    s = np.sum(wq * H / (mu[..., None] + m), axis=-1)
    return 1.0 / (1.0 - 0.5 * a * mu * s)


def half_space_radiance(mu, mu0, albedo):
    """Radiance leaving an index-matched, isotropically scattering half space, per unit irradiance.

    ``L(mu) = a mu0 H(mu) H(mu0) / (4 pi (mu + mu0))`` for a collimated beam at cosine mu0 with
    irradiance 1 across the beam, all orders of scattering (Chandrasekhar 1960, ch. VI, the diffuse
    reflection of a semi-infinite atmosphere). Exact: the reference of ``sss="traced"`` with ior = 1.

    Parameters
    ----------
    mu, mu0 : array_like, float64, cosines of the view and the light from the normal, in (0, 1].
    albedo : float, sigma_s / sigma_t in [0, 1].

    Returns
    -------
    ndarray float64 >= 0, 1/sr.
    """
    mu, mu0 = np.asarray(mu, np.float64), np.asarray(mu0, np.float64)
    return albedo * mu0 * chandrasekhar_h(mu, albedo) * chandrasekhar_h(mu0, albedo) / (4.0 * math.pi * (mu + mu0))


def slab_radiance(sigma_a, sigma_s, g=0.0, eta=1.3, thickness=math.inf, mu_edges=(0.0, 0.5, 0.75, 1.0),
                  n_paths=20000, seed=0):
    """Radiance leaving a slab lit at normal incidence, per unit irradiance, in bands of the outside cosine.

    The float64 random walk of :func:`random_walk_slab` (same boundary, phase function and roulette),
    tallying each photon's weight leaving the top by the cosine of its REFRACTED direction outside:
    ``L_band = flux_band / (pi (mu_2^2 - mu_1^2))`` (the cosine-weighted solid angle of the band),
    and the bottom's likewise (transmitted radiance).

    Parameters
    ----------
    sigma_a, sigma_s, g, eta, thickness, n_paths, seed : as :func:`random_walk_slab`.
    mu_edges : sequence of float, increasing in [0, 1]
        Band edges in the outside cosine.

    Returns
    -------
    dict
        ``mu_edges`` (B + 1,), ``reflected`` (B,) and ``transmitted`` (B,) 1/sr, per unit irradiance
        (single and multiple scattering, no specular), ``R`` and ``T`` the totals.
    """
    sigma_a, sigma_s, g, eta = float(sigma_a), float(sigma_s), float(g), float(eta)
    _check_coefficients(sigma_a, sigma_s, g, eta)
    edges = np.asarray(mu_edges, np.float64)
    if edges.ndim != 1 or len(edges) < 2 or np.any(np.diff(edges) <= 0) or edges[0] < 0 or edges[-1] > 1:
        raise ValueError(f"slab_radiance mu_edges must increase within [0, 1]; got {mu_edges!r}")
    rng = np.random.default_rng(seed)
    sigma_t = sigma_a + sigma_s
    albedo = sigma_s / sigma_t
    n_paths = int(n_paths)
    z = np.zeros(n_paths)
    dx, dy, dz = np.zeros(n_paths), np.zeros(n_paths), np.ones(n_paths)
    w = np.full(n_paths, 1.0 - float(optics.fresnel_r0(1.0, eta)))
    bands = {"reflected": np.zeros(len(edges) - 1), "transmitted": np.zeros(len(edges) - 1)}
    while len(w):
        step = -np.log1p(-rng.random(len(w))) / sigma_t
        z_new = z + dz * step
        top, bottom = z_new < 0.0, z_new > thickness
        out = top | bottom
        z = np.where(top, 0.0, np.where(bottom, thickness, z_new))
        if out.any():
            ci = np.abs(dz[out])
            R = optics.fresnel_exact(ci, eta, 1.0)
            leave = w[out] * (1.0 - R)
            co = np.sqrt(np.maximum(1.0 - eta * eta * (1.0 - ci * ci), 0.0))
            for key, m in (("reflected", top[out]), ("transmitted", ~top[out])):
                bands[key] += np.histogram(co[m], edges, weights=leave[m])[0]
            w[out] *= R
            dz[out] = -dz[out]
        inside = ~out
        if inside.any():
            dx[inside], dy[inside], dz[inside] = _scatter(dx[inside], dy[inside], dz[inside], g, rng)
            w[inside] *= albedo
        low = w < 1e-3
        if low.any():
            w[low] = np.where(rng.random(int(low.sum())) < 0.1, w[low] * 10.0, 0.0)
        keep = w > 0.0
        z, dx, dy, dz, w = (a[keep] for a in (z, dx, dy, dz, w))
    solid = math.pi * (edges[1:] ** 2 - edges[:-1] ** 2)
    return {"mu_edges": edges, "reflected": bands["reflected"] / n_paths / solid,
            "transmitted": bands["transmitted"] / n_paths / solid,
            "R": float(bands["reflected"].sum()) / n_paths, "T": float(bands["transmitted"].sum()) / n_paths}


# ----------------------------------------------------------------------------- single scattering in a sphere

def _sphere_exit(x, d, radius):
    """Distance from x (inside) along unit d to the sphere of ``radius`` about the origin."""
    b = np.sum(x * d, -1)
    return -b + np.sqrt(np.maximum(b * b - np.sum(x * x, -1) + radius * radius, 0.0))


def _refract_in(L, n, eta):
    return optics.refract(np.broadcast_to(-L, n.shape), n, 1.0 / eta)


def sphere_light_connection(x, L, radius, eta, iterations=60):
    """Where refracted directional light reaches points ``x`` inside a sphere: float64 and exact geometry.

    The boundary point y whose refracted light direction t passes through x (fixed point
    ``y = exit(x, -t(y))`` from the unrefracted light, as shaders/sss/traced.glsl), and the collimated beam's
    irradiance across t per unit incident irradiance, ``(1 - F(N.L)) N.L dA_y / dA_beam`` (the beam's
    cross-section from finite differences of the exact normals, :func:`glfx.sss.refracted_beam_ratio`).

    Returns
    -------
    t : (..., 3) unit travel direction inside; s : (...) distance |x - y|; E : (...) irradiance, 0 where
    the iteration does not converge or the boundary faces away from the light.
    """
    L = np.asarray(L, np.float64)
    d = np.broadcast_to(L, x.shape).copy()
    for _ in range(int(iterations)):
        y = x + _sphere_exit(x, d, radius)[..., None] * d
        t = _refract_in(L, y / radius, eta)
        new = -t
        step = 1.0 - np.sum(new * d, -1)
        d = new
    s = _sphere_exit(x, d, radius)
    y = x + s[..., None] * d
    n = y / radius
    c = n @ L
    t = _refract_in(L, n, eta)
    ok = (step < 1e-12) & (c > 0.0)
    h = 1e-5 * radius
    ta, tb = tangent_frames(n)
    ya, yb = h * ta, h * tb
    dta = (_refract_in(L, (y + ya) / np.linalg.norm(y + ya, axis=-1, keepdims=True), eta) - t) / h
    dtb = (_refract_in(L, (y + yb) / np.linalg.norm(y + yb, axis=-1, keepdims=True), eta) - t) / h
    ratio = sss.refracted_beam_ratio(ta, tb, dta, dtb, t, s)
    E = np.where(ok, (1.0 - optics.fresnel_exact(np.clip(c, 0, 1), 1.0, eta)) * np.maximum(c, 0) * ratio, 0.0)
    return t, s, E


def sphere_single_scatter_image(camera, width, height, material, light, radius=1.0, steps=400):
    """Singly scattered light of a Translucent sphere (origin, ``radius``) under one directional light, float64.

    ``L = (1 - F(N.V))/eta^2 int_0^l sigma_s p(t . -d) E_in(x) e^(-sigma_t (s + |x - y|)) ds`` along the refracted
    eye ray d (midpoint rule, ``steps`` nodes up to the far side or 40 / min(sigma_t)), with
    :func:`sphere_light_connection`; no internal reflection of the eye ray (negligible when the sphere is optically
    thick). ``sss="traced"`` with one collision per path (``glfx.passes.sss.TRACED_MAX_EVENTS = 1``) computes the same.

    Returns
    -------
    ndarray (H, W, 3) float32.
    """
    mask, P, N, V = sphere_pixels(camera, width, height, (0.0, 0.0, 0.0), radius)
    eta = float(material.ior)
    sig_t, sig_s = np.asarray(material.sigma_t), np.asarray(material.sigma_s)
    L = -np.asarray(light.direction, np.float64)
    L /= np.linalg.norm(L)
    p, n, v = P[mask], N[mask], V[mask]
    cos_v = np.sum(n * v, -1)
    weight = (1.0 - optics.fresnel_exact(cos_v, 1.0, eta)) / (eta * eta)
    d = optics.refract(-v, n, 1.0 / eta)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    length = np.minimum(_sphere_exit(p, d, radius), 40.0 / float(sig_t.min()))
    out = np.zeros((len(p), 3))
    for k in range(int(steps)):
        s = (k + 0.5) / steps * length
        x = p + s[:, None] * d
        t, chord, E = sphere_light_connection(x, L, radius, eta)
        phase = sss.hg_phase(np.clip(np.sum(t * -d, -1), -1, 1), material.g)
        out += (sig_s * (phase * E)[:, None] * np.exp(-sig_t * (s + chord)[:, None])) * (length / steps)[:, None]
    img = np.zeros((height, width, 3))
    img[mask] = out * (weight * 1.0)[:, None] * np.asarray(light.color, np.float64)
    return img.astype(np.float32)


# ----------------------------------------------------------------------------- the walk's slab table

def slab_walk_table(sigma_a, sigma_s, g, eta, s_max, rows=32, bands=6, n_paths=4000, seed=0):
    """Diffuse transmittance of slabs by the float64 random walk, tabulated by thickness and exit cosine.

    The walk of :func:`slab_radiance` (normal incidence, Fresnel in and out, Henyey-Greenstein, roulette),
    run for every channel and every thickness of the grid ``s_i = s_max (i / (rows - 1))^2`` at once
    (one batch of photons, each with its own channel and thickness: deterministic for a seed). Photons
    that leave the far face after at least one scattering event are tallied by their outside cosine ``mu``
    in ``bands`` bands of equal Lambertian flux, edges ``sqrt(j / bands)``: entry ``[i, j, c]`` is
    ``pi L / E``, the radiance leaving along band j per unit incident irradiance, times pi (a Lambertian
    exit gives every band the slab's transmittance T). Unscattered light (a collimated beam, seen by no
    camera off the light's axis) is left out, so row 0 (s = 0) is 0.

    Parameters
    ----------
    sigma_a, sigma_s : (3,) float, 1 / length, per channel (as :class:`glfx.Translucent`).
    g : float, Henyey-Greenstein mean cosine in (-1, 1).
    eta : float, index of the slab relative to the outside, in [1, 3].
    s_max : (3,) float, the thickest slab of each channel's column, length, > 0.
    rows, bands : int, thicknesses (>= 2) and cosine bands (>= 1).
    n_paths : int, photons per channel and thickness, >= 100.
    seed : int.

    Returns
    -------
    ndarray (rows, bands, 3) float64 >= 0.
    """
    sa, ss, sm = (np.broadcast_to(np.asarray(v, np.float64), (3,)) for v in (sigma_a, sigma_s, s_max))
    for c in range(3):
        _check_coefficients(float(sa[c]), float(ss[c]), float(g), float(eta))
    if not (np.all(np.isfinite(sm)) and np.all(sm > 0)):
        raise ValueError(f"slab_walk_table s_max must be finite and > 0 per channel; got {tuple(sm)}")
    rows, bands, n_paths = int(rows), int(bands), int(n_paths)
    if rows < 2 or bands < 1 or n_paths < 100:
        raise ValueError(f"slab_walk_table needs rows >= 2, bands >= 1, n_paths >= 100; got {rows}, {bands}, {n_paths}")
    grid = (np.arange(1, rows) / (rows - 1.0)) ** 2                   # row 0 (s = 0) passes no scattered light
    cell = np.repeat(np.arange(3 * (rows - 1)), n_paths)              # channel-major: cell = c (rows - 1) + (i - 1)
    chan = cell // (rows - 1)
    thick = (sm[:, None] * grid[None, :]).reshape(-1)[cell]
    sigma_t = (sa + ss)[chan]
    albedo = (ss / (sa + ss))[chan]
    rng = np.random.default_rng(seed)
    n = len(cell)
    z = np.zeros(n)
    dx, dy, dz = np.zeros(n), np.zeros(n), np.ones(n)
    w = np.full(n, 1.0 - float(optics.fresnel_r0(1.0, eta)))
    scattered = np.zeros(n, bool)
    tally = np.zeros((3 * (rows - 1), bands))
    idx = np.arange(n)
    while len(w):
        step = -np.log1p(-rng.random(len(w))) / sigma_t
        z_new = z + dz * step
        top, bottom = z_new < 0.0, z_new > thick
        out = top | bottom
        z = np.where(top, 0.0, np.where(bottom, thick, z_new))
        if out.any():
            ci = np.abs(dz[out])
            R = optics.fresnel_exact(ci, eta, 1.0)
            co = np.sqrt(np.maximum(1.0 - eta * eta * (1.0 - ci * ci), 0.0))
            m = bottom[out] & scattered[out]
            band = np.minimum((co[m] ** 2 * bands).astype(np.int64), bands - 1)
            np.add.at(tally, (cell[idx[out][m]], band), (w[out] * (1.0 - R))[m])
            w[out] *= R
            dz[out] = -dz[out]
        inside = ~out
        if inside.any():
            dx[inside], dy[inside], dz[inside] = _scatter(dx[inside], dy[inside], dz[inside], g, rng)
            w[inside] *= albedo[inside]
            scattered[inside] = True
        low = w < 1e-3
        if low.any():
            w[low] = np.where(rng.random(int(low.sum())) < 0.1, w[low] * 10.0, 0.0)
        keep = w > 0.0
        z, dx, dy, dz, w, scattered, idx, thick, sigma_t, albedo = (
            a[keep] for a in (z, dx, dy, dz, w, scattered, idx, thick, sigma_t, albedo))
    table = np.zeros((rows, bands, 3))
    table[1:] = (tally.reshape(3, rows - 1, bands) / n_paths * bands).transpose(1, 2, 0)   # pi L / E = flux / (1 / bands)
    return table
