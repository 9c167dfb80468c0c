"""Tests of glfx.meshes and the float64 oracles in glfx.reference (PHYSICS.md sections 5, 6, 11)."""

import warnings

import numpy as np
import pytest
import trimesh

from glfx import meshes
from glfx import reference as ref

EYE = np.array([0.0, 0.0, 4.0])
ORIGIN = np.zeros(3)
UP = np.array([0.0, 1.0, 0.0])


def white(d):
    """Constant white environment (the furnace)."""
    return np.ones(np.shape(d))


def smooth_env(d):
    """Smooth, coloured, everywhere-positive procedural environment."""
    d = np.asarray(d)
    return np.stack([0.5 + 0.5 * d[..., 1],
                     0.5 + 0.3 * d[..., 0],
                     0.6 - 0.4 * d[..., 2] * d[..., 1]], axis=-1)


def axis_env(d):
    """Channel 0: light leaving toward +X, channel 1: toward -Z, channel 2: toward +Z."""
    d = np.asarray(d)
    return np.stack([np.maximum(d[..., 0], 0), np.maximum(-d[..., 2], 0), np.maximum(d[..., 2], 0)], axis=-1)


def impact_parameter(dirs, eye=EYE, centre=ORIGIN):
    """Distance from ``centre`` to each ray from ``eye``."""
    return np.linalg.norm(np.cross(dirs, centre - eye), axis=-1)


# --------------------------------------------------------------------------- meshes

@pytest.mark.parametrize("name", meshes.BUILTIN_NAMES)
def test_builtin_meshes_are_closed_and_outward(name):
    mesh = meshes.load(name)
    assert mesh.is_watertight
    assert mesh.is_winding_consistent
    assert mesh.is_volume
    assert mesh.volume > 0
    assert np.all(np.isfinite(mesh.vertex_normals))


def test_sphere_and_torus_have_exact_smooth_normals():
    s = meshes.sphere(radius=2.0, subdivisions=2)
    np.testing.assert_allclose(s.vertex_normals, s.vertices / 2.0, atol=1e-12)
    t = meshes.torus(major=0.7, minor=0.3)
    np.testing.assert_allclose(np.linalg.norm(t.vertex_normals, axis=1), 1.0, atol=1e-12)
    radial = t.vertices * [1, 0, 1]
    tube_centre = 0.7 * radial / np.linalg.norm(radial, axis=1, keepdims=True)
    np.testing.assert_allclose(t.vertex_normals, (t.vertices - tube_centre) / 0.3, atol=1e-12)


def test_topology_euler_numbers():
    assert meshes.sphere().euler_number == 2
    assert meshes.wine_glass().euler_number == 2
    assert meshes.torus().euler_number == 0


def test_wine_glass_is_non_convex_and_stands_on_y():
    glass = meshes.wine_glass(height=2.0)
    assert glass.volume < 0.5 * glass.convex_hull.volume
    np.testing.assert_allclose(glass.bounds[:, 1], [-1.0, 1.0], atol=1e-12)
    # the cavity is open air: a point on the axis just below the rim is outside the glass
    assert not glass.contains([[0.0, 0.9, 0.0]])[0]
    assert glass.contains([[0.0, -0.5, 0.0]])[0]  # inside the stem


def test_prism_faces_for_total_internal_reflection():
    p = meshes.prism(angle_deg=45.0)
    normals = p.face_normals
    assert any(np.allclose(n, [0, 0, 1], atol=1e-12) for n in normals)
    assert any(np.allclose(n, [1, 0, 0], atol=1e-12) for n in normals)
    hyp = [n for n in normals if abs(n[0]) > 1e-6 and abs(n[2]) > 1e-6]
    assert len(hyp) == 2  # two triangles
    cos_incidence = np.dot(hyp[0], [0.0, 0.0, -1.0])
    assert cos_incidence == pytest.approx(np.cos(np.radians(45.0)), abs=1e-12)


def test_plane_faces_up():
    p = meshes.plane(size=4.0, y=-1.0)
    np.testing.assert_allclose(p.face_normals, [[0, 1, 0]] * 2, atol=1e-15)
    np.testing.assert_allclose(p.area, 16.0)
    assert np.all(p.vertices[:, 1] == -1.0)


def test_revolve_rejects_open_profiles():
    with pytest.raises(ValueError, match="axis"):
        meshes.revolve([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    with pytest.raises(ValueError, match="closed profile"):
        meshes.revolve([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], closed=True)
    cone = meshes.revolve([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], segments=128)
    assert cone.is_watertight and cone.volume == pytest.approx(np.pi / 3.0, rel=1e-3)


def test_validate_mesh_errors_and_cleaning():
    with pytest.raises(ValueError, match="empty"):
        meshes.validate_mesh(trimesh.Trimesh())
    bad = meshes.box()
    bad.vertices[3] = [np.nan, 0.0, 0.0]
    with pytest.raises(ValueError, match="NaN"):
        meshes.validate_mesh(bad)
    with pytest.raises(TypeError):
        meshes.validate_mesh("box")
    box = meshes.box()
    faces = np.vstack([box.faces, [[0, 0, 1], [0, 1, 1]]])
    dirty = trimesh.Trimesh(box.vertices, faces, process=False)
    with pytest.warns(UserWarning, match="2 zero-area"):
        clean = meshes.validate_mesh(dirty)
    assert len(clean.faces) == 12 and clean.is_watertight
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert meshes.validate_mesh(box) is box


def test_load_names_and_files(tmp_path):
    assert meshes.load("sphere", subdivisions=2).is_watertight
    path = tmp_path / "torus.stl"
    meshes.torus(segments=16, rings=8).export(path)
    loaded = meshes.load(path)
    assert loaded.is_watertight
    assert loaded.volume == pytest.approx(meshes.torus(segments=16, rings=8).volume, rel=1e-6)
    with pytest.raises(FileNotFoundError, match="built-in"):
        meshes.load("teapot")


# --------------------------------------------------------------------------- camera

def test_camera_centre_pixel_is_forward_and_orientation():
    dirs = ref.camera_rays(EYE, ORIGIN, UP, 40.0, 65, 33)
    assert dirs.shape == (33, 65, 3) and dirs.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(dirs, axis=-1), 1.0, atol=1e-15)
    np.testing.assert_allclose(dirs[16, 32], [0.0, 0.0, -1.0], atol=1e-15)
    assert dirs[0, 32, 1] > 0 and dirs[-1, 32, 1] < 0  # row 0 at the top
    assert dirs[16, 0, 0] < 0 and dirs[16, -1, 0] > 0  # column 0 at the left


def test_camera_corner_matches_conventions_formula():
    W, H, fov = 8, 4, 60.0
    dirs = ref.camera_rays([1.0, 2.0, 3.0], [0.0, 0.0, 0.0], UP, fov, W, H)
    forward = -np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
    right = np.cross(forward, UP)
    right /= np.linalg.norm(right)
    up_cam = np.cross(right, forward)
    i, j, th = 3, 1, np.tan(np.radians(fov) / 2)
    x, y = (2 * (j + 0.5) / W - 1) * (W / H) * th, (1 - 2 * (i + 0.5) / H) * th
    expected = x * right + y * up_cam + forward
    np.testing.assert_allclose(dirs[i, j], expected / np.linalg.norm(expected), atol=1e-15)


@pytest.mark.parametrize("kwargs, message", [
    (dict(eye=(0, 0, 1), target=(0, 0, 1)), "equals target"),
    (dict(up=(0, 0, 3)), "parallel"),
    (dict(fov_y=0.0), "fov_y"),
    (dict(fov_y=180.0), "fov_y"),
])
def test_camera_rejects_degenerate_input(kwargs, message):
    args = dict(eye=(0, 0, 4), target=(0, 0, 0), up=(0, 1, 0), fov_y=40.0, width=4, height=4)
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        ref.camera_rays(**args)


# --------------------------------------------------------------------------- thickness

def convex_polyhedron_thickness(mesh, origin, dirs):
    """Independent oracle: clip each ray against every face plane of a convex mesh (Cyrus-Beck)."""
    d = dirs.reshape(-1, 3)
    denom = d @ mesh.face_normals.T
    num = np.einsum("fj,fj->f", mesh.triangles[:, 0] - origin, mesh.face_normals)[None, :]
    t = num / denom
    t_in = np.where(denom < 0, t, -np.inf).max(axis=1)
    t_out = np.where(denom > 0, t, np.inf).min(axis=1)
    return np.maximum(t_out - np.maximum(t_in, 0.0), 0.0).reshape(dirs.shape[:-1])


def test_sphere_thickness_matches_exact_polyhedron_and_chord():
    sphere = meshes.sphere(radius=1.0, subdivisions=3)
    dirs = ref.camera_rays(EYE, ORIGIN, UP, 40.0, 48, 48)
    thick = ref.raycast_thickness(sphere, EYE, dirs)
    b = impact_parameter(dirs)
    interior = b < 0.9
    exact = convex_polyhedron_thickness(sphere, EYE, dirs)
    np.testing.assert_allclose(thick[interior], exact[interior], rtol=1e-9)
    # the tessellated sphere lies between its inscribed sphere and the true one
    r_in = np.einsum("fj,fj->f", sphere.triangles[:, 0], sphere.face_normals).min()
    chord = ref.sphere_chord(b, 1.0)
    assert np.all(thick[interior] <= chord[interior] * (1 + 1e-12))
    assert np.all(thick[interior] >= ref.sphere_chord(b[interior], r_in) * (1 - 1e-12))
    assert np.max(np.abs(thick - chord)[interior] / chord[interior]) < 3e-2
    assert np.all(thick[b > 1.0 + 1e-9] == 0.0)


def test_sphere_chord_formula():
    np.testing.assert_allclose(ref.sphere_chord([0.0, 0.6, 1.0, 2.0], 1.0), [2.0, 1.6, 0.0, 0.0])


def test_box_thickness_along_axes_including_shared_diagonals():
    size = np.array([1.0, 2.0, 0.5])
    box = meshes.box(size)
    rng = np.random.default_rng(1)
    for axis in range(3):
        others = [a for a in range(3) if a != axis]
        pts = rng.uniform(-0.45, 0.45, (64, 2)) * size[others]
        # rays through the diagonal every box face is split along hit two triangles at once
        diag = np.linspace(-0.4, 0.4, 9)[:, None] * size[others] * np.array([[1, 1], [1, -1]])[:, None]
        pts = np.vstack([pts, diag.reshape(-1, 2)])
        origins = np.zeros((len(pts), 3))
        origins[:, others] = pts
        origins[:, axis] = 5.0
        dirs = np.zeros_like(origins)
        dirs[:, axis] = -1.0
        thick = ref.raycast_thickness(box, origins, dirs)
        np.testing.assert_allclose(thick, size[axis], rtol=1e-12)


def test_thickness_from_inside_counts_the_first_segment():
    box = meshes.box()
    thick = ref.raycast_thickness(box, [[0.0, 0.0, 0.0], [0.25, 0.0, 0.0]], [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    np.testing.assert_allclose(thick, [0.5, 0.75], rtol=1e-12)


def test_torus_thickness_hole_and_tube():
    torus = meshes.torus(major=0.7, minor=0.3, segments=64, rings=32)
    origins = np.array([[0.0, 3.0, 0.0], [0.7, 3.0, 0.0], [-3.0, 0.0, 0.0]])
    dirs = np.array([[0.0, -1.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    thick = ref.raycast_thickness(torus, origins, dirs)
    # hole: nothing; tube top to bottom through ring vertices: 2 minor; across: two tubes
    np.testing.assert_allclose(thick, [0.0, 0.6, 1.2], atol=1e-12)
    layers = ref.raycast_layers(torus, origins, dirs, max_layers=6)
    np.testing.assert_allclose(layers[2, :4], [2.0, 2.6, 3.4, 4.0], atol=1e-12)
    assert np.all(np.isnan(layers[0])) and np.all(np.isnan(layers[2, 4:]))


def test_layers_even_sorted_and_consistent_with_thickness():
    glass = meshes.wine_glass()
    eye = np.array([0.0, 0.6, 4.0])
    dirs = ref.camera_rays(eye, ORIGIN, UP, 40.0, 48, 48)
    layers = ref.raycast_layers(glass, eye, dirs, max_layers=8)
    count = np.isfinite(layers).sum(axis=-1)
    assert np.all(count % 2 == 0)
    assert count.max() >= 4  # the bowl's two walls
    both = np.isfinite(layers[..., 1:]) & np.isfinite(layers[..., :-1])
    assert np.all((layers[..., 1:] - layers[..., :-1])[both] > 0)
    assert not np.any(np.isfinite(layers[..., 1:]) & ~np.isfinite(layers[..., :-1]))  # NaN only at the end
    paired = np.nan_to_num(layers[..., 1::2] - layers[..., 0::2]).sum(axis=-1)
    np.testing.assert_allclose(ref.raycast_thickness(glass, eye, dirs), paired, atol=1e-12)


def test_thickness_image_transform():
    sphere = meshes.sphere(subdivisions=2)
    plain = ref.thickness_image(sphere, EYE, ORIGIN, UP, 40.0, 16, 12)
    assert plain.shape == (12, 16) and plain.max() > 1.9
    same = ref.thickness_image(sphere, EYE, ORIGIN, UP, 40.0, 16, 12, transform=np.eye(4))
    np.testing.assert_array_equal(plain, same)
    away = trimesh.transformations.translation_matrix([10.0, 0.0, 0.0])
    assert np.all(ref.thickness_image(sphere, EYE, ORIGIN, UP, 40.0, 16, 12, transform=away) == 0.0)


def test_thickness_rejects_bad_rays():
    with pytest.raises(ValueError, match="finite"):
        ref.raycast_thickness(meshes.box(), EYE, [[np.nan, 0.0, -1.0]])


# --------------------------------------------------------------------------- optics and the sphere oracle

def test_fresnel_and_refract_hard_cases():
    assert ref.fresnel_exact(1.0, 1.0, 1.5) == pytest.approx(0.04, abs=1e-15)
    assert ref.fresnel_exact(0.0, 1.0, 1.5) == 1.0
    assert ref.fresnel_exact(0.3, 1.5, 1.5) == 0.0
    crit = np.sin(np.arcsin(1 / 1.5))
    assert ref.fresnel_exact(np.cos(np.arcsin(crit) + 1e-6), 1.5, 1.0) == 1.0
    t, tir = ref.refract([[0.0, -np.sqrt(0.5), -np.sqrt(0.5)]], [[0.0, 0.0, 1.0]], 1.5)
    assert tir[0] and np.all(t == 0.0)
    I = np.array([[np.sin(0.5), 0.0, -np.cos(0.5)]])
    t, tir = ref.refract(I, [[0.0, 0.0, 1.0]], 1 / 1.5)
    assert not tir[0]
    assert np.linalg.norm(t) == pytest.approx(1.0, abs=1e-15)
    assert (1 / 1.5) * np.sin(0.5) == pytest.approx(t[0, 0], abs=1e-15)


@pytest.mark.parametrize("ior", [1.5, (1.49, 1.5, 1.52), 2.4])
def test_sphere_oracle_white_furnace(ior):
    img = ref.sphere_image(EYE, ORIGIN, UP, 40.0, 64, 64, white, ior=ior, radius=1.2)
    assert np.all(np.isfinite(img))
    np.testing.assert_allclose(img, 1.0, atol=1e-9)


def test_sphere_oracle_energy_decreases_with_sigma():
    dirs = ref.camera_rays(EYE, ORIGIN, UP, 40.0, 32, 32)
    hit = impact_parameter(dirs) < 1.0 - 1e-9
    images = [ref.glass_sphere(EYE, dirs, white, sigma=s) for s in (0.0, 0.2, 1.0, 5.0)]
    for brighter, darker in zip(images, images[1:]):
        assert np.all(darker[hit] < brighter[hit])
        np.testing.assert_array_equal(darker[~hit], 1.0)
    coloured = ref.glass_sphere(EYE, dirs, white, sigma=(0.1, 1.0, 3.0))
    assert np.all(coloured[hit, 0] > coloured[hit, 1]) and np.all(coloured[hit, 1] > coloured[hit, 2])


def test_sphere_oracle_normal_incidence_reflection_and_absorbed_series():
    centre_ray = np.array([[0.0, 0.0, -1.0]])
    opaque = ref.glass_sphere(EYE, centre_ray, white, sigma=1e3)
    np.testing.assert_allclose(opaque, 0.04, atol=1e-15)
    sigma, R = 0.7, 0.04
    tinted = ref.glass_sphere(EYE, centre_ray, white, sigma=sigma, tol=1e-15)
    a = np.exp(-2.0 * sigma)
    np.testing.assert_allclose(tinted, R + (1 - R) ** 2 * a / (1 - R * a), rtol=1e-12)


def test_sphere_oracle_misses_and_inside_origin():
    dirs = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(ref.glass_sphere(EYE, dirs, smooth_env), smooth_env(dirs))
    with pytest.raises(ValueError, match="outside"):
        ref.glass_sphere(ORIGIN, dirs, white)


@pytest.mark.parametrize("k", [0, 1, 2])
def test_sphere_exit_direction_matches_descartes(k):
    rng = np.random.default_rng(k)
    n, R, centre = 1.5, 0.8, np.array([0.2, -0.1, 0.3])
    dirs = ref.camera_rays(EYE, centre, UP, 30.0, 24, 24).reshape(-1, 3)
    b = impact_parameter(dirs, EYE, centre)
    sel = (b > 0.02 * R) & (b < 0.98 * R)
    dirs = dirs[sel][rng.permutation(sel.sum())[:200]]
    out = ref.sphere_exit_direction(EYE, dirs, centre, R, n, k=k)
    t = -np.einsum("ij,j->i", dirs, EYE - centre) - np.sqrt(
        np.einsum("ij,j->i", dirs, EYE - centre) ** 2 - (np.sum((EYE - centre) ** 2) - R * R))
    N1 = (EYE + t[:, None] * dirs - centre) / R
    theta_i = np.arccos(np.clip(-np.einsum("ij,ij->i", dirs, N1), -1, 1))
    toward_centre = -N1 - np.einsum("ij,ij->i", -N1, dirs)[:, None] * dirs
    toward_centre /= np.linalg.norm(toward_centre, axis=1, keepdims=True)
    D = ref.descartes_deviation(theta_i, n, k)
    expected = np.cos(D)[:, None] * dirs + np.sin(D)[:, None] * toward_centre
    np.testing.assert_allclose(out, expected, atol=1e-9)


def test_rainbow_minimum_deviation():
    theta = np.linspace(0.0, np.pi / 2, 200001)
    deviation = ref.descartes_deviation(theta, 1.333, k=1)
    assert np.degrees(np.pi - deviation.min()) == pytest.approx(42.0, abs=0.2)


def test_wyman_distance_error_table():
    errors = ref.wyman_distance_error([10.0, 30.0, 45.0, 60.0, 75.0], 1.5)
    np.testing.assert_array_equal(np.round(100 * errors, 1), [0.3, 3.2, 7.4, 13.5, 21.1])
    assert ref.wyman_distance_error(0.0, 1.5) == pytest.approx(0.0, abs=1e-15)


# --------------------------------------------------------------------------- glass ray tracer

def test_trace_glass_sphere_agrees_with_oracle():
    sphere = meshes.sphere(subdivisions=3)
    dirs = ref.camera_rays(EYE, ORIGIN, UP, 40.0, 48, 48)
    sigma = (0.1, 0.3, 0.6)
    traced = ref.trace_glass(sphere, 1.5, EYE, dirs, smooth_env, sigma=sigma, min_weight=1e-5)
    oracle = ref.glass_sphere(EYE, dirs, smooth_env, sigma=sigma)
    assert np.all(np.isfinite(traced))
    interior = impact_parameter(dirs) < 0.9
    error = np.abs(traced - oracle).max(axis=-1)
    assert error[interior].max() < 5e-3
    assert error[interior].mean() < 2e-3
    miss = impact_parameter(dirs) > 1.0
    np.testing.assert_allclose(traced[miss], smooth_env(dirs[miss]), atol=1e-15)


@pytest.mark.parametrize("name, size", [("sphere", 24), ("wine_glass", 16), ("prism", 16), ("torus", 16)])
def test_trace_glass_white_furnace(name, size):
    mesh = meshes.load(name, **({"subdivisions": 2} if name == "sphere" else {}))
    eye = np.array([0.4, 0.8, 4.0])
    dirs = ref.camera_rays(eye, ORIGIN, UP, 35.0, size, size)
    img = ref.trace_glass(mesh, (1.45, 1.5, 1.55), eye, dirs, white)
    assert np.all(np.isfinite(img))
    np.testing.assert_allclose(img, 1.0, atol=1e-12)


def test_prism_total_internal_reflection():
    prism = meshes.prism(angle_deg=45.0)
    origins = np.array([[0.0, 0.0, 3.0], [0.2, 0.3, 3.0], [-0.3, -0.2, 3.0]])
    dirs = np.tile([0.0, 0.0, -1.0], (3, 1))
    out = ref.trace_glass(prism, 1.5, origins, dirs, axis_env, max_depth=24, min_weight=0.0)
    R0 = 0.04
    toward_x = (1 - R0) ** 2 / (1 - R0 ** 2)          # face-on in, TIR at the hypotenuse, out of +X
    back = R0 + (1 - R0) ** 2 * R0 / (1 - R0 ** 2)
    np.testing.assert_allclose(out, np.tile([toward_x, 0.0, back], (3, 1)), atol=1e-9)
    below_critical = ref.trace_glass(prism, 1.2, origins, dirs, axis_env)  # 45 deg < 56.4 deg: escapes
    assert np.all(below_critical[:, 1] > 0.5)


def test_trace_glass_slab_absorption():
    box = meshes.box()
    origins = np.array([[0.1, -0.2, 3.0], [-0.3, 0.25, 3.0]])
    dirs = np.tile([0.0, 0.0, -1.0], (2, 1))
    sigma = np.array([0.0, 0.5, 2.0])
    through = ref.trace_glass(box, 1.5, origins, dirs, lambda d: np.tile(np.maximum(-d[:, 2:3], 0), 3),
                              sigma=sigma, max_depth=16, min_weight=0.0)
    R0, a = 0.04, np.exp(-sigma)
    expected = (1 - R0) ** 2 * a / (1 - R0 ** 2 * a ** 2)
    np.testing.assert_allclose(through, np.tile(expected, (2, 1)), rtol=1e-9)


def test_trace_glass_rejects_bad_options():
    with pytest.raises(ValueError, match="normals"):
        ref.trace_glass(meshes.box(), 1.5, EYE, [[0.0, 0.0, -1.0]], white, normals="phong")
    with pytest.raises(ValueError, match="ior"):
        ref.trace_glass(meshes.box(), -1.0, EYE, [[0.0, 0.0, -1.0]], white)
