"""Ground-truth camera rays and the float64 interface optics the oracles share.

The camera model is the one fixed in CONVENTIONS.md ("Space and camera"); the
rasteriser must agree with :func:`camera_rays` to well under a pixel.

The optics helpers (:func:`reflect`, :func:`refract`, :func:`fresnel_exact`)
are written here independently of ``glfx.optics`` on purpose: an oracle that
imported the code it checks would only check itself.
"""

import numpy as np

__all__ = ["camera_basis", "camera_rays", "reflect", "refract", "fresnel_exact", "normalize"]


def normalize(v, axis=-1):
    """Return ``v`` scaled to unit length along ``axis`` (float64).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Vectors; zero vectors stay zero instead of becoming NaN.
    axis : int, default -1
        Axis holding the components.

    Returns
    -------
    ndarray, float64, same shape as ``v``
    """
    v = np.asarray(v, dtype=np.float64)
    length = np.linalg.norm(v, axis=axis, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0)


def camera_basis(eye, target, up):
    """Orthonormal camera frame ``(right, up_cam, forward)`` of CONVENTIONS.md.

    Parameters
    ----------
    eye : array_like, shape (3,)
        Camera position, world units.
    target : array_like, shape (3,)
        Point looked at; must differ from ``eye``.
    up : array_like, shape (3,)
        Approximate up vector; must not be parallel to ``target - eye``.

    Returns
    -------
    right, up_cam, forward : ndarray, shape (3,), float64
        ``forward = normalize(target - eye)``, ``right = normalize(cross(forward, up))``,
        ``up_cam = cross(right, forward)``.

    Raises
    ------
    ValueError
        If ``eye == target``, ``up`` is zero, or ``up`` is parallel to the view direction.
    """
    eye, target, up = (np.asarray(a, dtype=np.float64).reshape(3) for a in (eye, target, up))
    if not np.all(np.isfinite(np.concatenate([eye, target, up]))):
        raise ValueError("camera eye, target and up must be finite numbers")
    view = target - eye
    if np.linalg.norm(view) <= 1e-12 * max(1.0, np.linalg.norm(eye)):
        raise ValueError(f"camera eye {eye.tolist()} equals target: no view direction")
    forward = view / np.linalg.norm(view)
    if np.linalg.norm(up) == 0:
        raise ValueError("camera up vector is zero")
    side = np.cross(forward, up / np.linalg.norm(up))
    if np.linalg.norm(side) < 1e-9:
        raise ValueError(f"camera up {up.tolist()} is parallel to the view direction {forward.tolist()}")
    right = side / np.linalg.norm(side)
    return right, np.cross(right, forward), forward


def camera_rays(eye, target, up, fov_y, width, height):
    """Unit centre-ray direction of every pixel, exactly as CONVENTIONS.md defines it.

    Pixel ``(i, j)`` is row ``i`` from the top, column ``j`` from the left:
    ``x = (2(j+0.5)/W - 1)(W/H)tan(fov_y/2)``, ``y = (1 - 2(i+0.5)/H)tan(fov_y/2)``,
    ``dir = normalize(x*right + y*up_cam + forward)``.

    Parameters
    ----------
    eye, target, up : array_like, shape (3,)
        Camera frame (see :func:`camera_basis`), world units.
    fov_y : float
        Vertical field of view, degrees, ``0 < fov_y < 180``.
    width, height : int
        Image size W x H in pixels, both >= 1.

    Returns
    -------
    ndarray, shape (H, W, 3), float64
        Unit directions; every ray starts at ``eye``.

    Raises
    ------
    ValueError
        For a degenerate camera frame, a field of view outside (0, 180) or a non-positive size.
    """
    fov_y = float(fov_y)
    if not 0.0 < fov_y < 180.0:
        raise ValueError(f"fov_y must lie strictly between 0 and 180 degrees, got {fov_y}")
    width, height = int(width), int(height)
    if width < 1 or height < 1:
        raise ValueError(f"image size must be at least 1 x 1, got {width} x {height}")
    right, up_cam, forward = camera_basis(eye, target, up)
    tan_half = np.tan(np.radians(fov_y) / 2.0)
    x = (2.0 * (np.arange(width) + 0.5) / width - 1.0) * (width / height) * tan_half
    y = (1.0 - 2.0 * (np.arange(height) + 0.5) / height) * tan_half
    d = x[None, :, None] * right + y[:, None, None] * up_cam + forward
    return normalize(d)


def reflect(I, N):
    """Mirror direction ``I - 2 dot(N, I) N`` (GLSL ``reflect``).

    Parameters
    ----------
    I : array_like, shape (..., 3)
        Unit incident directions, pointing toward the surface.
    N : array_like, shape (..., 3)
        Unit normals (either side).

    Returns
    -------
    ndarray, shape (..., 3), float64
    """
    I = np.asarray(I, dtype=np.float64)
    N = np.asarray(N, dtype=np.float64)
    return I - 2.0 * np.sum(N * I, axis=-1, keepdims=True) * N


def refract(I, N, eta):
    """Refracted direction and TIR flag (GLSL ``refract`` conventions, PHYSICS.md section 2).

    Parameters
    ----------
    I : array_like, shape (..., 3)
        Unit incident directions, pointing toward the surface.
    N : array_like, shape (..., 3)
        Unit normals on the incident side (``dot(N, I) <= 0``).
    eta : float or array_like, shape (...)
        ``n1 / n2``, incident index over far-side index, > 0.

    Returns
    -------
    t : ndarray, shape (..., 3), float64
        ``eta I + (eta ci - ct) N``; the zero vector where light is totally reflected.
    total_internal_reflection : ndarray, shape (...), bool
        Where ``1 - eta^2 (1 - ci^2) < 0``.
    """
    I = np.asarray(I, dtype=np.float64)
    N = np.asarray(N, dtype=np.float64)
    eta = np.asarray(eta, dtype=np.float64)[..., None]
    ci = np.clip(-np.sum(N * I, axis=-1, keepdims=True), -1.0, 1.0)
    k = 1.0 - eta * eta * (1.0 - ci * ci)
    total_internal_reflection = k[..., 0] < 0.0
    ct = np.sqrt(np.maximum(k, 0.0))
    t = eta * I + (eta * ci - ct) * N
    t[total_internal_reflection] = 0.0
    return t, total_internal_reflection


def fresnel_exact(cos_i, n1, n2):
    """Unpolarised dielectric reflectance, robust cosine form (PHYSICS.md section 3).

    ``rs = (n1 ci - n2 ct)/(n1 ci + n2 ct)``, ``rp = (n2 ci - n1 ct)/(n2 ci + n1 ct)``,
    ``R = (rs^2 + rp^2)/2``; ``R = 1`` under total internal reflection, ``R = 0`` for ``n1 == n2``.

    Parameters
    ----------
    cos_i : array_like
        Cosine of the incidence angle, clipped to [0, 1].
    n1 : float or array_like
        Index on the incident side, > 0.
    n2 : float or array_like
        Index on the far side, > 0.

    Returns
    -------
    ndarray, float64, broadcast shape of the inputs
        Reflectance in [0, 1].
    """
    ci = np.clip(np.asarray(cos_i, dtype=np.float64), 0.0, 1.0)
    n1 = np.asarray(n1, dtype=np.float64)
    n2 = np.asarray(n2, dtype=np.float64)
    eta = n1 / n2
    k = 1.0 - eta * eta * (1.0 - ci * ci)
    total_internal_reflection = k <= 0.0
    ct = np.sqrt(np.maximum(k, 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)
        rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct)
    R = 0.5 * (rs * rs + rp * rp)
    R = np.where(total_internal_reflection, 1.0, R)
    return np.where(np.abs(n1 - n2) < 1e-12, 0.0, R)
