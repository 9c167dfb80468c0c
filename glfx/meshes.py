"""Watertight test and lesson meshes, built as ``trimesh.Trimesh`` objects.

Every closed builder returns a mesh with consistent winding, outward normals and
positive volume. World space is right-handed with +Y up (CONVENTIONS.md), so
solids of revolution turn about the +Y axis and stand on their foot.

``validate_mesh`` is the gate every user mesh passes before it reaches the GPU
or an oracle; ``load`` accepts a built-in name or a mesh file.
"""

import os
import warnings

import numpy as np
import trimesh

__all__ = [
    "sphere", "box", "torus", "wine_glass", "prism", "plane", "trefoil", "capsule",
    "revolve", "validate_mesh", "load", "BUILTIN_NAMES", "wine",
]


def _outward(mesh):
    """Flip ``mesh`` in place if its signed volume is negative; return it."""
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def sphere(radius=1.0, subdivisions=4):
    """Icosphere with exact radial vertex normals.

    Parameters
    ----------
    radius : float, default 1.0
        Radius, world units, > 0.
    subdivisions : int, default 4
        Icosahedron subdivision level, 0..7 (level 4: 2562 vertices, 5120 faces).

    Returns
    -------
    trimesh.Trimesh
        Centred at the origin; ``vertex_normals`` are ``v / |v|``.
    """
    if not radius > 0:
        raise ValueError(f"sphere radius must be > 0, got {radius}")
    if not 0 <= int(subdivisions) <= 7:
        raise ValueError(f"sphere subdivisions must be in 0..7, got {subdivisions}")
    mesh = trimesh.creation.icosphere(subdivisions=int(subdivisions), radius=float(radius))
    mesh = _outward(mesh)
    mesh.vertex_normals = mesh.vertices / np.linalg.norm(mesh.vertices, axis=1, keepdims=True)
    return mesh


def box(size=(1.0, 1.0, 1.0)):
    """Axis-aligned box centred at the origin (flat faces, 12 triangles).

    Parameters
    ----------
    size : float or sequence of 3 floats, default (1, 1, 1)
        Edge lengths along x, y, z, world units, each > 0.

    Returns
    -------
    trimesh.Trimesh
    """
    extents = np.broadcast_to(np.asarray(size, dtype=np.float64), (3,)).copy()
    if not np.all(extents > 0):
        raise ValueError(f"box size must be positive, got {extents.tolist()}")
    return _outward(trimesh.creation.box(extents=extents))


def revolve(profile_rz, segments=64, closed=False):
    """Surface of revolution of an (r, z) profile about the +Y axis.

    The profile point ``(r, z)`` sweeps the circle ``(r cos a, z, -r sin a)``.
    An open profile must start and end on the axis (``r == 0``); those two
    points become single pole vertices, so the surface is closed. A closed
    profile (``closed=True``) joins its last point to its first and must stay
    off the axis (a torus-like tube).

    Parameters
    ----------
    profile_rz : array_like, shape (M, 2)
        Profile points ``(r, z)``: r = distance from the axis (>= 0), z = height
        along +Y, world units. Must not cross itself.
    segments : int, default 64
        Angular subdivisions, >= 3.
    closed : bool, default False
        Whether the profile is a closed loop.

    Returns
    -------
    trimesh.Trimesh
        Watertight, consistently wound, outward normals, positive volume.
    """
    profile = np.asarray(profile_rz, dtype=np.float64)
    segments = int(segments)
    _check_profile(profile, segments, closed)
    angles = 2.0 * np.pi * np.arange(segments) / segments
    ring_index, vertices = [], []
    for r, z in profile:
        start = len(vertices)
        if r == 0.0:
            vertices.append((0.0, z, 0.0))
            ring_index.append(np.full(segments, start))
        else:
            vertices.extend(np.column_stack([r * np.cos(angles), np.full(segments, z), -r * np.sin(angles)]))
            ring_index.append(start + np.arange(segments))
    pairs = list(zip(ring_index[:-1], ring_index[1:]))
    if closed:
        pairs.append((ring_index[-1], ring_index[0]))
    faces = np.concatenate([_band(a, b) for a, b in pairs])
    mesh = trimesh.Trimesh(np.asarray(vertices), faces, process=False)
    return _outward(mesh)


def _check_profile(profile, segments, closed):
    """Raise ValueError unless ``profile`` can be revolved into a closed surface."""
    if profile.ndim != 2 or profile.shape[1] != 2 or len(profile) < 2:
        raise ValueError(f"profile_rz must have shape (M, 2) with M >= 2, got {profile.shape}")
    if not np.all(np.isfinite(profile)) or np.any(profile[:, 0] < 0):
        raise ValueError("profile_rz must be finite with r >= 0")
    if segments < 3:
        raise ValueError(f"revolve needs at least 3 segments, got {segments}")
    on_axis = profile[:, 0] == 0.0
    if closed and on_axis.any():
        raise ValueError("a closed profile must stay off the axis (r > 0 everywhere)")
    if not closed and (not on_axis[0] or not on_axis[-1] or on_axis[1:-1].any()):
        raise ValueError("an open profile must start and end on the axis (r == 0) and leave it in between")


def _band(a, b):
    """Triangles joining ring ``a`` to ring ``b``; a pole ring repeats one index."""
    a1, b1 = np.roll(a, -1), np.roll(b, -1)
    if a[0] == a[1]:
        return np.column_stack([a, b1, b])
    if b[0] == b[1]:
        return np.column_stack([a, a1, b])
    return np.concatenate([np.column_stack([a, a1, b1]), np.column_stack([a, b1, b])])


def torus(major=0.7, minor=0.3, segments=64, rings=32):
    """Torus about the +Y axis with exact analytic vertex normals.

    Parameters
    ----------
    major : float, default 0.7
        Distance from the axis to the tube centre, world units, > minor.
    minor : float, default 0.3
        Tube radius, world units, > 0.
    segments : int, default 64
        Subdivisions around the +Y axis, >= 3.
    rings : int, default 32
        Subdivisions around the tube, >= 3.

    Returns
    -------
    trimesh.Trimesh
        Genus-1, watertight; the hole (``r < major - minor``) is empty.
    """
    if not 0 < minor < major:
        raise ValueError(f"torus needs 0 < minor < major, got minor={minor}, major={major}")
    if int(rings) < 3:
        raise ValueError(f"torus needs at least 3 rings, got {rings}")
    a = 2.0 * np.pi * np.arange(int(rings)) / int(rings)
    profile = np.column_stack([major + minor * np.cos(a), minor * np.sin(a)])
    mesh = revolve(profile, segments, closed=True)
    v = mesh.vertices
    axis_dir = v * np.array([1.0, 0.0, 1.0])
    centre = major * axis_dir / np.linalg.norm(axis_dir, axis=1, keepdims=True)
    mesh.vertex_normals = (v - centre) / minor
    return mesh


def _ellipse_arc(radius, half_height, z_centre, a_from, a_to, points):
    """Points ``(radius cos a, z_centre + half_height sin a)`` for ``a`` in [a_from, a_to]."""
    a = np.linspace(a_from, a_to, points)
    return np.column_stack([radius * np.cos(a), z_centre + half_height * np.sin(a)])


def wine_glass(height=2.0, bowl_radius=0.55, bowl_height=0.9, wall=0.04, stem_radius=0.05,
               foot_radius=0.45, foot_thickness=0.05, rim_angle_deg=25.0, segments=64, profile_points=24):
    """Closed, non-convex wine glass: foot, stem and a bowl with an open cup cavity.

    The outer profile runs from the centre of the foot's underside, round the
    foot, up the stem and the elliptical bowl to the rim; a flat rim annulus
    joins it to the inner (cavity) profile, which runs down to the cavity's
    lowest point on the axis. The revolved surface is one closed, genus-0 shell
    of glass, so it is watertight although the cup is open to the air.

    Parameters
    ----------
    height : float, default 2.0
        Overall height, world units; the glass spans y in [-height/2, height/2].
    bowl_radius : float, default 0.55
        Outer radial semi-axis of the bowl ellipse, world units.
    bowl_height : float, default 0.9
        Height from the bowl's outer bottom to the rim, world units, < height - foot_thickness - 0.1.
    wall : float, default 0.04
        Wall thickness of the bowl, world units, 0 < wall < bowl_radius / 2.
    stem_radius : float, default 0.05
        Stem radius, world units, 0 < stem_radius < min(bowl_radius, foot_radius) / 2.
    foot_radius : float, default 0.45
        Foot radius, world units.
    foot_thickness : float, default 0.05
        Thickness of the foot's rim, world units.
    rim_angle_deg : float, default 25.0
        Ellipse angle of the rim above the bowl's widest point, degrees, in [0, 60);
        > 0 gives a tulip bowl that narrows toward the rim.
    segments : int, default 64
        Angular subdivisions, >= 3.
    profile_points : int, default 24
        Points on each bowl arc, >= 4.

    Returns
    -------
    trimesh.Trimesh
        Watertight, consistently wound, outward normals, volume well below its convex hull's.
    """
    _check_wine_glass(height, bowl_radius, bowl_height, wall, stem_radius, foot_radius,
                      foot_thickness, rim_angle_deg, profile_points)
    y0, y_top = -height / 2.0, height / 2.0
    a_rim = np.radians(rim_angle_deg)
    hb = bowl_height / (1.0 + np.sin(a_rim))
    zc = y_top - hb * np.sin(a_rim)
    a_stem = -np.arccos(stem_radius / bowl_radius)
    a_inner = np.arcsin(hb * np.sin(a_rim) / (hb - wall))
    foot_top = y0 + foot_thickness
    foot = [(0.0, y0), (0.5 * foot_radius, y0), (foot_radius, y0), (foot_radius, foot_top),
            (0.5 * (foot_radius + stem_radius), foot_top + 0.3 * foot_thickness),
            (2.0 * stem_radius, foot_top + 0.8 * foot_thickness), (stem_radius, foot_top + 2.0 * foot_thickness)]
    outer = _ellipse_arc(bowl_radius, hb, zc, a_stem, a_rim, profile_points)
    inner = _ellipse_arc(bowl_radius - wall, hb - wall, zc, a_inner, -np.pi / 2.0, profile_points)
    inner[-1, 0] = 0.0
    profile = np.vstack([foot, outer, inner])
    return revolve(profile, segments)


def wine(fill=0.6, overlap=0.5, height=2.0, bowl_radius=0.55, bowl_height=0.9, wall=0.04, rim_angle_deg=25.0,
         segments=64, profile_points=24):
    """The liquid in :func:`wine_glass` (same proportions): the bowl's cavity filled to ``fill``.

    Touching media (wine against glass) are modelled by the standard overlap: the liquid's
    surface lies ``overlap`` of the way into the bowl's wall, so no crack of air can open between
    the two surfaces in float32; where both overlap, the glass takes priority (the nested-dielectric
    convention: the container's medium wins inside its own solid).

    Parameters
    ----------
    fill : float, default 0.6
        Liquid level as a fraction of the cavity's depth, in (0, 1).
    overlap : float, default 0.5
        How far into the wall the liquid reaches, as a fraction of ``wall``, in [0, 1).
    height, bowl_radius, bowl_height, wall, rim_angle_deg, segments, profile_points
        As :func:`wine_glass`.

    Returns
    -------
    trimesh.Trimesh
        Closed, convex-bottomed, flat-topped; in the glass's object space.
    """
    if not 0.0 < fill < 1.0:
        raise ValueError(f"wine fill must be in (0, 1); got {fill}")
    if not 0.0 <= overlap < 1.0:
        raise ValueError(f"wine overlap must be in [0, 1); got {overlap}")
    y_top = height / 2.0
    a_rim = np.radians(rim_angle_deg)
    hb = bowl_height / (1.0 + np.sin(a_rim))
    zc = y_top - hb * np.sin(a_rim)
    a, b = bowl_radius - wall * (1.0 - overlap), hb - wall * (1.0 - overlap)
    bottom = zc - (hb - wall)
    y_f = bottom + fill * (y_top - bottom)          # the cavity runs from its bottom up to the rim
    t_f = np.arcsin(np.clip((y_f - zc) / b, -1.0, 1.0))
    arc = _ellipse_arc(a, b, zc, t_f, -np.pi / 2.0, profile_points)
    arc[-1, 0] = 0.0
    return revolve(np.vstack([[(0.0, arc[0, 1])], arc]), segments)


def _check_wine_glass(height, bowl_radius, bowl_height, wall, stem_radius, foot_radius,
                      foot_thickness, rim_angle_deg, profile_points):
    """Raise ValueError for wine-glass proportions that would make a self-intersecting profile."""
    values = dict(height=height, bowl_radius=bowl_radius, bowl_height=bowl_height, wall=wall,
                  stem_radius=stem_radius, foot_radius=foot_radius, foot_thickness=foot_thickness)
    bad = [k for k, v in values.items() if not v > 0]
    if bad:
        raise ValueError(f"wine_glass dimensions must be positive: {', '.join(bad)}")
    if not wall < bowl_radius / 2.0:
        raise ValueError(f"wine_glass wall {wall} must be < bowl_radius / 2 = {bowl_radius / 2}")
    if not stem_radius < min(bowl_radius, foot_radius) / 2.0:
        raise ValueError("wine_glass stem_radius must be < min(bowl_radius, foot_radius) / 2")
    if not bowl_height < height - 3.0 * foot_thickness - 0.05:
        raise ValueError("wine_glass bowl_height leaves no room for the foot and stem")
    if not 0.0 <= rim_angle_deg < 60.0:
        raise ValueError(f"wine_glass rim_angle_deg must be in [0, 60), got {rim_angle_deg}")
    if wall >= bowl_height / 4.0 or int(profile_points) < 4:
        raise ValueError("wine_glass wall must be < bowl_height / 4 and profile_points >= 4")


def prism(angle_deg=45.0, size=1.0, height=1.0):
    """Right-angle prism for total internal reflection, extruded along +Y.

    In the x-z plane the cross-section is a right triangle: the front leg (length
    ``size``) faces +Z, toward a default camera; the second leg is the +X face,
    and the hypotenuse makes ``angle_deg`` with the front leg. A ray entering the
    front face head-on (direction -Z) meets the hypotenuse at exactly
    ``angle_deg`` incidence: 45 deg > 41.8 deg (n = 1.5) reflects totally toward +X.

    Parameters
    ----------
    angle_deg : float, default 45.0
        Acute angle between front leg and hypotenuse, degrees, in (0, 90).
    size : float, default 1.0
        Length of the front leg, world units, > 0.
    height : float, default 1.0
        Extrusion length along +Y, world units, > 0.

    Returns
    -------
    trimesh.Trimesh
        Watertight, flat-faced, centred on its bounding box.
    """
    if not 0.0 < angle_deg < 90.0:
        raise ValueError(f"prism angle_deg must be in (0, 90), got {angle_deg}")
    if not (size > 0 and height > 0):
        raise ValueError("prism size and height must be > 0")
    depth = size * np.tan(np.radians(angle_deg))
    xz = np.array([[0.0, 0.0], [size, 0.0], [size, -depth]])
    xz -= (xz.min(axis=0) + xz.max(axis=0)) / 2.0
    y = np.array([-height / 2.0, height / 2.0])
    vertices = np.array([(x, yy, z) for yy in y for x, z in xz])
    faces = np.array([[0, 2, 1], [3, 4, 5],
                      [0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [2, 0, 3], [2, 3, 5]])
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    trimesh.repair.fix_winding(mesh)
    return _outward(mesh)


def plane(size=10.0, y=-1.0):
    """Square floor quad at height ``y``, normal +Y (open, not watertight).

    Parameters
    ----------
    size : float, default 10.0
        Edge length, world units, > 0; centred on the Y axis.
    y : float, default -1.0
        Height of the floor, world units.

    Returns
    -------
    trimesh.Trimesh
        Two triangles wound counter-clockwise seen from above.
    """
    if not size > 0:
        raise ValueError(f"plane size must be > 0, got {size}")
    h = size / 2.0
    vertices = np.array([[-h, y, -h], [h, y, -h], [h, y, h], [-h, y, h]], dtype=np.float64)
    return trimesh.Trimesh(vertices, np.array([[0, 2, 1], [0, 3, 2]]), process=False)


def _trefoil_curve(t):
    """Points and unit tangents of the trefoil knot (sin t + 2 sin 2t, cos t - 2 cos 2t, -sin 3t)."""
    c = np.column_stack([np.sin(t) + 2 * np.sin(2 * t), np.cos(t) - 2 * np.cos(2 * t), -np.sin(3 * t)])
    dc = np.column_stack([np.cos(t) + 4 * np.cos(2 * t), -np.sin(t) + 4 * np.sin(2 * t), -3 * np.cos(3 * t)])
    return c, dc / np.linalg.norm(dc, axis=1, keepdims=True)


def _rotation_minimising_frames(c, tangent):
    """Normals along a closed polyline by double reflection (Wang, Juettler, Zheng & Liu 2008,
    "Computation of rotation minimizing frames"), with the closing twist spread evenly."""
    n = len(c)
    a = np.cross(tangent[0], [0.0, 0.0, 1.0] if abs(tangent[0][2]) < 0.9 else [1.0, 0.0, 0.0])
    r = np.zeros((n + 1, 3))
    r[0] = a / np.linalg.norm(a)
    for i in range(n):
        j = (i + 1) % n
        v1 = c[j] - c[i]
        rl = r[i] - 2 * np.dot(v1, r[i]) / np.dot(v1, v1) * v1
        tl = tangent[i] - 2 * np.dot(v1, tangent[i]) / np.dot(v1, v1) * v1
        v2 = tangent[j] - tl
        r[i + 1] = rl - 2 * np.dot(v2, rl) / max(np.dot(v2, v2), 1e-300) * v2
    # the frame carried once round does not close: rotate each back by its share of the twist
    b0 = np.cross(tangent[0], r[0])
    twist = np.arctan2(np.dot(r[n], b0), np.dot(r[n], r[0]))
    ang = -twist * np.arange(n) / n
    b = np.cross(tangent, r[:n])
    return np.cos(ang)[:, None] * r[:n] + np.sin(ang)[:, None] * b


def trefoil(size=1.0, tube=0.15, segments=600, sides=32):
    """A glass tube along a trefoil knot: a non-convex test object whose strands pass in front of,
    behind and through each other's refractions (light-pipe paths by total internal reflection).

    Parameters
    ----------
    size : float, default 1.0
        Half-width of the knot's centre line, world units, > 0 (the curve
        ``(sin t + 2 sin 2t, cos t - 2 cos 2t, -sin 3t)`` scaled by ``size / 3``).
    tube : float, default 0.15
        Tube radius, world units, > 0 and below half the closest approach of two strands
        (about ``0.37 size``), so that the tube does not cut itself.
    segments : int, default 600
        Rings along the knot, >= 12.
    sides : int, default 32
        Vertices around each ring, >= 3. The default gives 38400 triangles.

    Returns
    -------
    trimesh.Trimesh
        Watertight (genus 1), outward normals, vertex normals exact for a tube; centred on its
        bounding box, the knot lies mostly in the x-y plane (facing a camera on +Z).
    """
    if not (size > 0 and tube > 0):
        raise ValueError(f"trefoil size and tube must be > 0, got size={size}, tube={tube}")
    if int(segments) < 12 or int(sides) < 3:
        raise ValueError(f"trefoil needs segments >= 12 and sides >= 3, got {segments}, {sides}")
    segments, sides = int(segments), int(sides)
    t = 2 * np.pi * np.arange(segments) / segments
    c, tan = _trefoil_curve(t)
    c *= size / 3.0
    c -= (c.min(0) + c.max(0)) / 2
    gap = _closest_strands(c, tube)
    if tube >= gap / 2:
        raise ValueError(f"trefoil tube {tube} cuts itself: two strands pass {gap:.4g} apart (centre to centre); "
                         f"use tube < {gap / 2:.4g}")
    nrm = _rotation_minimising_frames(c, tan)
    bin_ = np.cross(tan, nrm)
    a = 2 * np.pi * np.arange(sides) / sides
    radial = (np.cos(a)[None, :, None] * nrm[:, None, :] + np.sin(a)[None, :, None] * bin_[:, None, :])
    vertices = (c[:, None, :] + tube * radial).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(segments), np.arange(sides), indexing="ij")
    i1, j1 = (i + 1) % segments, (j + 1) % sides
    v00, v01, v10, v11 = i * sides + j, i * sides + j1, i1 * sides + j, i1 * sides + j1
    faces = np.concatenate([np.stack([v00, v10, v11], -1).reshape(-1, 3), np.stack([v00, v11, v01], -1).reshape(-1, 3)])
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    if mesh.volume < 0:
        mesh.invert()
    mesh.vertex_normals = radial.reshape(-1, 3)
    return mesh


def _closest_strands(c, tube):
    """Closest approach of two points of a closed polyline farther apart along it than pi tube."""
    n = len(c)
    seg = np.linalg.norm(np.roll(c, -1, 0) - c, axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)[:-1]])
    length = seg.sum()
    d = np.linalg.norm(c[:, None] - c[None], axis=-1)
    along = np.abs(s[:, None] - s[None])
    along = np.minimum(along, length - along)
    far = along > max(np.pi * tube, 4 * length / n)
    return float(d[far].min()) if far.any() else float("inf")


def capsule(radius=0.35, height=1.0, segments=48, rings=16):
    """A capsule standing along +Y: a cylinder of ``height`` between two hemispheres.

    Parameters
    ----------
    radius : float, default 0.35
        World units, > 0.
    height : float, default 1.0
        Length of the straight part, world units, >= 0 (0 is a sphere); total height
        ``height + 2 radius``, centred at the origin.
    segments : int, default 48
        Vertices around the axis, >= 3.
    rings : int, default 16
        Rings per hemisphere, >= 2.

    Returns
    -------
    trimesh.Trimesh
        Watertight, outward; vertex normals exact (from the nearest point of the axis segment).
    """
    if not radius > 0 or not height >= 0:
        raise ValueError(f"capsule needs radius > 0 and height >= 0, got radius={radius}, height={height}")
    if int(segments) < 3 or int(rings) < 2:
        raise ValueError(f"capsule needs segments >= 3 and rings >= 2, got {segments}, {rings}")
    phi = np.linspace(-np.pi / 2, 0.0, int(rings) + 1)
    bottom = np.column_stack([radius * np.cos(phi), -height / 2 + radius * np.sin(phi)])
    top = np.column_stack([radius * np.cos(-phi[::-1]), height / 2 + radius * np.sin(-phi[::-1])])
    rz = np.vstack([bottom, top[1:] if height == 0 else top])
    rz[0, 0] = rz[-1, 0] = 0.0                      # the poles lie on the axis exactly
    mesh = revolve(rz, int(segments), closed=False)
    v = np.asarray(mesh.vertices)
    axis = np.column_stack([np.zeros(len(v)), np.clip(v[:, 1], -height / 2, height / 2), np.zeros(len(v))])
    nrm = v - axis
    mesh.vertex_normals = nrm / np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-300)
    return mesh


def validate_mesh(mesh):
    """Check a mesh before rendering; drop zero-area faces with a warning.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The mesh to check. It is not modified.

    Returns
    -------
    trimesh.Trimesh
        ``mesh`` itself when nothing was dropped, otherwise a cleaned copy.

    Raises
    ------
    TypeError
        If ``mesh`` is not a ``trimesh.Trimesh``.
    ValueError
        If the mesh has no vertices or faces, has NaN/inf coordinates, has face
        indices outside the vertex array, or has only zero-area faces.
    """
    if not isinstance(mesh, trimesh.Trimesh):
        raise TypeError(f"expected a trimesh.Trimesh, got {type(mesh).__name__}")
    vertices, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    if len(vertices) == 0 or len(faces) == 0:
        raise ValueError(f"mesh is empty ({len(vertices)} vertices, {len(faces)} faces): nothing to draw")
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        raise ValueError(f"mesh has {int(bad.sum())} vertices with NaN or inf coordinates "
                         f"(first: vertex {int(np.argmax(bad))}); fix or remove them before rendering")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise ValueError(f"mesh faces index vertices outside 0..{len(vertices) - 1}")
    return _fix_orientation(_drop_duplicates(_drop_zero_area(mesh)))


def _drop_duplicates(mesh):
    """Return ``mesh`` without repeated faces (the same three vertices), warning if any were
    dropped: a doubled face would count twice in thickness and peeling."""
    key = np.sort(np.asarray(mesh.faces), axis=1)
    _, first = np.unique(key, axis=0, return_index=True)
    if len(first) == len(key):
        return mesh
    keep = np.sort(first)
    warnings.warn(f"validate_mesh: dropped {len(key) - len(keep)} duplicated face(s) of {len(key)} "
                  "(each would be crossed twice by thickness and peeling)", stacklevel=4)
    cleaned = trimesh.Trimesh(mesh.vertices.copy(), mesh.faces[keep], process=False)
    cleaned.metadata.update(mesh.metadata)
    return cleaned


def _fix_orientation(mesh):
    """Make the winding consistent and, for a closed mesh, outward (positive volume), warning
    when it changes: absorbing glass tells entering from leaving by the facing of each face."""
    fixed = mesh
    if not mesh.is_winding_consistent:
        fixed = mesh.copy()
        trimesh.repair.fix_winding(fixed)
        if fixed.is_winding_consistent:
            warnings.warn("validate_mesh: the mesh's faces were wound inconsistently; they were made consistent "
                          "(trimesh.repair.fix_winding)", stacklevel=4)
        else:
            warnings.warn("validate_mesh: the mesh's faces are wound inconsistently and it is not a manifold glfx "
                          "can repair; absorbing glass may be wrong where faces face inward", stacklevel=4)
    if fixed.is_watertight and fixed.is_winding_consistent and fixed.volume < 0:
        fixed = fixed.copy() if fixed is mesh else fixed
        fixed.invert()
        warnings.warn("validate_mesh: the closed mesh was wound inside out (negative volume); its faces were "
                      "flipped to face outward", stacklevel=4)
    return fixed


def _drop_zero_area(mesh):
    """Return ``mesh`` without faces of (numerically) zero area, warning if any were dropped."""
    scale = float(np.ptp(mesh.vertices, axis=0).max()) or 1.0
    area = np.linalg.norm(np.cross(mesh.triangles[:, 1] - mesh.triangles[:, 0],
                                   mesh.triangles[:, 2] - mesh.triangles[:, 0]), axis=1) / 2.0
    keep = area > (1e-10 * scale) ** 2
    if keep.all():
        return mesh
    if not keep.any():
        raise ValueError("every face of the mesh has zero area: nothing to draw")
    warnings.warn(f"validate_mesh: dropped {int((~keep).sum())} zero-area face(s) of {len(keep)}",
                  stacklevel=3)
    cleaned = trimesh.Trimesh(mesh.vertices.copy(), mesh.faces[keep], process=False)
    cleaned.remove_unreferenced_vertices()
    return cleaned


_BUILDERS = {"sphere": sphere, "box": box, "torus": torus, "wine_glass": wine_glass, "prism": prism,
             "trefoil": trefoil, "capsule": capsule, "wine": wine}
BUILTIN_NAMES = tuple(_BUILDERS)


def load(path_or_name, **kwargs):
    """Build a named mesh or read a mesh file, then validate it.

    Parameters
    ----------
    path_or_name : str or os.PathLike
        One of ``BUILTIN_NAMES`` ("sphere", "box", "torus", "wine_glass", "prism"),
        or the path of any file ``trimesh.load`` reads (OBJ, STL, PLY, GLB, ...).
    **kwargs
        Passed to the builder for a built-in name (e.g. ``radius=2``).

    Returns
    -------
    trimesh.Trimesh
        A validated mesh (see :func:`validate_mesh`); scenes in a file are merged into one mesh.

    Raises
    ------
    FileNotFoundError
        If the argument is neither a built-in name nor an existing file.
    """
    name = os.fspath(path_or_name)
    if name in _BUILDERS and not os.path.exists(name):
        return validate_mesh(_BUILDERS[name](**kwargs))
    if kwargs:
        raise TypeError(f"keyword arguments apply only to built-in meshes {BUILTIN_NAMES}")
    if not os.path.isfile(name):
        raise FileNotFoundError(f"no mesh file {name!r}, and it is not a built-in mesh {BUILTIN_NAMES}")
    return validate_mesh(_read_mesh_file(name))


def _read_mesh_file(name):
    """``trimesh.load`` of an untrusted file: whatever goes wrong is a ValueError naming the file."""
    ext = os.path.splitext(name)[1].lower().lstrip(".")
    known = set(trimesh.available_formats())
    if ext not in known:
        raise ValueError(f"{name}: cannot read a mesh from it: unknown mesh format {ext or '(none)'!r}; "
                         f"known: {', '.join(sorted(known))}")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mesh = trimesh.load(name, force="mesh")
    except Exception as e:  # noqa: BLE001 - trimesh's readers raise anything (IndexError, ModuleNotFoundError...)
        raise ValueError(f"{name}: cannot read a mesh from it: not a valid .{ext} file, or a damaged one "
                         f"({type(e).__name__}: {str(e).strip()[:120]})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError(f"{name}: no triangles could be read from it: not a valid .{ext} file, or one without "
                         "faces")
    return mesh
