"""Environment maps: conventions, direction-encoding maps on the GPU, seams and poles, the
procedural environment against its twin, conversions, dynamic cube maps, bad input."""
import numpy as np
import pytest

import glfx
from glfx import envmap as E
from glfx import meshes, shaderlib, twin_specs
from glfx.passes import envmap_bake as gpu


def encode(d):
    """Direction-encoding texel value: (d + 1) / 2 (radiance must be >= 0)."""
    return ((np.asarray(d) + 1) / 2).astype(np.float32)


def decode(c):
    d = 2 * np.asarray(c, np.float64) - 1
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def angle_deg(a, b):
    return np.degrees(np.arccos(np.clip(np.sum(a * b, -1), -1, 1)))


def unit(rng, n):
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


#: explicit directions at the lat-long seam (+Z, u = 0 = 1) and the poles
SEAM_AND_POLES = np.array([[0, 0, 1], [1e-4, 0, 1], [-1e-4, 0, 1], [1e-3, 0.7, 1], [-1e-3, -0.7, 1],
                           [0, 1, 0], [0, -1, 0], [1e-5, 1, 0], [0, -1, 1e-5], [0.01, 1, 0.01]], float)
SEAM_AND_POLES /= np.linalg.norm(SEAM_AND_POLES, axis=-1, keepdims=True)


# ----------------------------------------------------------------------------- numpy conventions

def test_latlong_round_trip(rng):
    d = np.concatenate([unit(rng, 2000), SEAM_AND_POLES])
    assert np.allclose(E.latlong_dir(E.latlong_uv(d)), d, atol=1e-12)
    uv = rng.uniform([0, 0.01], [1, 0.99], (2000, 2))
    assert np.allclose(E.latlong_uv(E.latlong_dir(uv)), uv, atol=1e-12)


def test_latlong_convention_of_conventions_md():
    uv = E.latlong_uv(np.array([[0, 0, -1], [1, 0, 0], [0, 1, 0], [0, -1, 0], [-1, 0, 0]], float))
    assert np.allclose(uv, [[0.5, 0.5], [0.75, 0.5], [0.5, 0.0], [0.5, 1.0], [0.25, 0.5]])
    seam = E.latlong_uv(SEAM_AND_POLES[:3])[:, 0]
    assert seam[0] == 1.0 and seam[1] > 0.9999 and seam[2] < 1e-4   # +Z is the seam, u = 1 (or 0)


def test_sphere_map_round_trip_and_rim_singularity(rng):
    r = unit(rng, 2000)
    assert np.allclose(E.sphere_dir(E.sphere_uv(r)), r, atol=1e-6)
    st = E.sphere_uv(np.array([[0, 0, -1.0], [0, 0, 1.0], [1, 0, 0.0]]))
    assert np.allclose(st[0], [1.0, 0.5])                 # the singular direction: a rim point
    assert np.allclose(st[1], [0.5, 0.5])                 # toward the viewer: the centre
    assert np.allclose(st[2], [0.5 + 0.5 / np.sqrt(2), 0.5])
    assert np.allclose(E.sphere_dir([[1.0, 1.0], [0.0, 0.5]]), [[0, 0, -1], [0, 0, -1]])


def test_cube_face_table_of_physics_md():
    axes = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    fst = E.cube_face_uv(axes)
    assert np.array_equal(fst[:, 0], np.arange(6)) and np.allclose(fst[:, 1:], 0.5)
    # (sc, tc) per face from the table: +X: (-rz, -ry); -X: (+rz, -ry); +Y: (+rx, +rz); -Y: (+rx, -rz);
    # +Z: (+rx, -ry); -Z: (-rx, -ry)
    p = np.array([0.3, 0.2, 0.1])
    for face, (sign_axis, sc, tc) in enumerate([((0, 1), -p[2], -p[1]), ((0, -1), p[2], -p[1]),
                                                ((1, 1), p[0], p[2]), ((1, -1), p[0], -p[2]),
                                                ((2, 1), p[0], -p[1]), ((2, -1), -p[0], -p[1])]):
        d = p.copy()
        d[sign_axis[0]] = sign_axis[1]
        assert np.allclose(E.cube_face_uv(d), [face, (sc + 1) / 2, (tc + 1) / 2])


def test_cube_round_trip_and_ties(rng):
    d = unit(rng, 3000)
    fst = E.cube_face_uv(d)
    assert np.allclose(E.cube_dir(fst[:, 0].astype(int), fst[:, 1:]), d, atol=1e-12)
    ties = E.cube_face_uv(np.array([[1, 1, 0], [1, 1, 1], [-1, 0, 1], [1, -1, 0], [0, 1, -1]], float))
    assert list(ties[:, 0]) == [2, 4, 4, 3, 5]           # Z before Y before X
    with pytest.raises(ValueError, match="0..5"):
        E.cube_dir(6, [0.5, 0.5])


def test_texel_solid_angles_cover_the_sphere():
    for kind, size in (("latlong", 32), ("cube", 16), ("sphere", 64)):
        sa = E.texel_solid_angles(kind, size)
        assert abs(sa.sum() - 4 * np.pi) < 0.02, kind
    ll = E.texel_solid_angles("latlong", 32)
    theta = np.pi * (np.arange(32) + 0.5) / 32
    assert np.allclose(ll[:, 0] / ll[16, 0], np.sin(theta) / np.sin(theta[16]), rtol=1e-9)   # poles shrink
    cube = E.texel_solid_angles("cube", 16)
    assert 4.5 < cube[0, 8, 8] / cube[0, 0, 0] < 5.3       # ~3^1.5 centre to corner
    sph = E.texel_solid_angles("sphere", 64)
    inner = sph[16:48, 16:48]
    assert np.allclose(inner, 16 / 64 ** 2, rtol=1e-9)     # the sphere map is equal-area inside the disc
    longest, shortest = E.texel_extent("sphere", 64)
    assert longest[32, 62] / shortest[32, 62] > 5 > longest[32, 32] / shortest[32, 32]   # but stretched at the rim


# ----------------------------------------------------------------------------- GPU: direction-encoding maps

def _views():
    """Camera views that look at the seam, both poles, -Z, and random directions."""
    rng = np.random.default_rng(7)
    views = [((0, 0.3, 1), (0, 1, 0)), ((0, 1, 0), (0, 0, -1)), ((0, -1, 0), (0, 0, 1)), ((0, 0, -1), (0, 1, 0))]
    for _ in range(3):
        views.append((tuple(unit(rng, 1)[0]), (0, 1, 0)))
    return [glfx.Camera(eye=(0, 0, 0), target=t, up=u, fov_y=90.0) for t, u in views]


CASES = {  # kind: (environment of texel directions, one texel in degrees)
    "latlong": (lambda: glfx.Environment.latlong(encode(E.latlong_texel_dirs(64))), 180 / 64),
    "cube": (lambda: glfx.Environment.cube(encode(E.cube_texel_dirs(32))), 90 / 32),
}


@pytest.mark.parametrize("kind", sorted(CASES))
def test_direction_maps_on_the_gpu_within_a_texel(gl, rng, kind):
    make, texel = CASES[kind]
    env = make()
    d = np.concatenate([unit(rng, 4000), SEAM_AND_POLES])
    err = angle_deg(decode(gpu.lookup(env, d)), d)
    assert err.max() <= texel, f"{kind}: worst {err.max():.3f} deg at {d[np.argmax(err)]}"
    assert np.percentile(err, 99) <= 0.1 * texel       # a half-texel offset would give ~0.5 texel
    seam_poles = err[-len(SEAM_AND_POLES):]
    assert seam_poles.max() <= 0.5 * texel, f"seam/pole errors {np.round(seam_poles, 3)}"


@pytest.mark.parametrize("kind", sorted(CASES))
def test_direction_maps_through_the_background_pass(gl, kind):
    """The full fragment path (implicit derivatives, mip selection) in camera views that look at
    the seam, the poles and random directions."""
    make, texel = CASES[kind]
    env = make()
    for cam in _views():
        img = glfx.render(glfx.Scene(camera=cam, environment=env), 49, 49, envmap=kind)
        err = angle_deg(decode(img), cam.rays(49, 49))
        assert err.max() <= texel, f"{kind} view {cam.target}: {err.max():.3f} deg"
        assert err[24, 24] <= 0.5 * texel           # the centre pixel: exactly the pole / the seam


def test_sphere_direction_map_within_the_local_texel(gl, rng):
    """A sphere-map texel is stretched radially by 2 / sqrt(1 - rho^2) toward the rim."""
    n = 128
    env = glfx.Environment.sphere(encode(E.sphere_texel_dirs(n)))
    r = unit(rng, 4000)
    rho = np.linalg.norm(2 * E.sphere_uv(r) - 1, axis=-1)
    local = np.degrees(4 / (n * np.sqrt(np.maximum(1 - rho ** 2, 1e-12))))
    err = angle_deg(decode(gpu.lookup(env, r)), r)
    inside = rho < 0.95
    assert np.max(err[inside] / local[inside]) <= 1.0
    rim = gpu.lookup(env, np.array([[0, 0, -1.0], [0, 1e-7, -1.0]]))
    assert np.all(np.isfinite(rim))
    assert np.allclose(rim, E.sphere_sample_bilinear(env.data, [[0, 0, -1.0], [0, 1e-7, -1.0]]), atol=1e-5)


def test_sphere_map_in_camera_view_space(gl):
    """An uploaded sphere map is read in the camera's view space: r_view = V d. Seen directly,
    every view looks into the rim (view rays point away from the viewer, r_view.z < 0), and the
    centre pixel is the singular point itself: large errors, but finite."""
    n = 128
    env = glfx.Environment.sphere(encode(E.sphere_texel_dirs(n)))
    cam = glfx.Camera(eye=(1, 2, 3), target=(0, 0.5, 0), fov_y=60.0)
    img = glfx.render(glfx.Scene(camera=cam, environment=env), 48, 48, envmap="sphere")
    want = cam.rays(48, 48) @ cam.view_matrix()[:3, :3].T
    rho = np.linalg.norm(2 * E.sphere_uv(want) - 1, axis=-1)
    local = np.degrees(4 / (n * np.sqrt(np.maximum(1 - rho ** 2, 1e-12))))
    err = angle_deg(decode(img), want)
    away = rho < 0.99
    assert away.sum() > 1000 and np.max(err[away] / local[away]) <= 1.25   # trilinear: ~1 texel
    assert np.all(np.isfinite(img)) and err.max() > 10     # the singularity costs accuracy, not NaN


def test_hardware_breaks_cube_ties_like_the_twin(gl):
    faces = np.zeros((6, 4, 4, 3), np.float32)
    faces[..., 0] = np.arange(6)[:, None, None]
    env = glfx.Environment.cube(faces)
    ties = np.array([[1, 1, 0], [1, -1, 0], [-1, 1, 0], [1, 0, 1], [-1, 0, -1], [0, 1, 1], [0, -1, -1],
                     [1, 1, 1], [-1, -1, -1]], float)
    got = gpu.lookup(env, ties, nearest=True)[:, 0]
    assert np.array_equal(got, E.cube_face_uv(ties)[:, 0])


def test_cube_filtering_is_seamless(gl, rng):
    """moderngl enables GL_TEXTURE_CUBE_MAP_SEAMLESS for every context: bilinear filtering at a
    face edge blends the neighbouring face (clamped per-face filtering would return +X alone)."""
    faces = np.zeros((6, 4, 4, 3), np.float32)
    faces[0] = (1, 0, 0)      # +X red
    faces[4] = (0, 0, 1)      # +Z blue
    env = glfx.Environment.cube(faces)
    on_edge = np.array([[1.0, 0.2, 1.0 - 1e-4], [1.0, -0.3, 0.98]])
    got = gpu.lookup(env, on_edge)
    assert got[0, 2] > 0.45 and got[0, 0] > 0.45          # half a texel from each face
    assert got[1, 2] > 0.05                               # still blending inside +X's last half-texel
    assert np.allclose(got, E.cube_sample_bilinear(faces, on_edge), atol=1e-5)


def test_cube_twin_matches_the_gpu_everywhere(gl, rng):
    faces = rng.random((6, 8, 8, 3)).astype(np.float32)
    d = unit(rng, 4000)
    got = gpu.lookup(glfx.Environment.cube(faces), d)
    assert np.abs(got - E.cube_sample_bilinear(faces, d)).max() < 1e-5   # edges and corners included


def test_cube_mipmaps_are_box_filtered(gl, rng):
    faces = rng.random((6, 8, 8, 3)).astype(np.float32)
    env = glfx.Environment.cube(faces)
    centre = E.cube_dir(4, [0.25, 0.25])                  # texel (0, 0) of level 2 on +Z
    assert np.allclose(gpu.lookup(env, centre, lod=2.0), faces[4, :4, :4].mean((0, 1)), atol=1e-5)


def test_latlong_and_sphere_twins_match_the_gpu(gl, rng):
    img = rng.random((16, 32, 3)).astype(np.float32)
    d = np.concatenate([unit(rng, 3000), SEAM_AND_POLES])
    got = gpu.lookup(glfx.Environment.latlong(img), d)
    assert np.abs(got - E.latlong_bilinear(img, d)).max() < 2e-5
    ball = rng.random((16, 16, 3)).astype(np.float32)
    got = gpu.lookup(glfx.Environment.sphere(ball), d)
    assert np.abs(got - E.sphere_sample_bilinear(ball, d)).max() < 2e-5


# ----------------------------------------------------------------------------- seam and poles

SMOOTH = lambda d: np.stack([0.5 + 0.4 * d[..., 1], 0.5 + 0.3 * d[..., 0] * d[..., 1],  # noqa: E731
                             0.6 - 0.3 * d[..., 1] ** 2], -1)

NAIVE_LATLONG = """#include "envmap/latlong.glsl"
vec3 latlong_sample(sampler2D tex, vec3 d) { return texture(tex, latlong_uv(d)).rgb; }
vec3 latlong_sample_lod(sampler2D tex, vec3 d, float lod) { return textureLod(tex, latlong_uv(d), lod).rgb; }
"""


def _seam_errors(env, targets):
    out = []
    for t in targets:
        cam = glfx.Camera(eye=(0, 0, 0), target=t, up=(0, 1, 0), fov_y=60.0)
        img = glfx.render(glfx.Scene(camera=cam, environment=env), 64, 64)
        out.append(np.abs(img - E.latlong_bilinear(env.data, cam.rays(64, 64))).max(-1).max(0))
    return np.array(out)


def test_no_seam_line_from_mip_selection(gl):
    """Across u = 0/1 the implicit derivative of u jumps by ~1; without the fix the pixel quads
    that straddle the seam pick the coarsest mip, a line of the map's average colour."""
    env = glfx.Environment.latlong(SMOOTH(E.latlong_texel_dirs(64)).astype(np.float32))
    targets = [(0.02, 0.3, 1.0), (0.05, -0.2, 1.0)]          # the seam inside a 2x2 pixel quad
    per_column = _seam_errors(env, targets)
    assert per_column.max() < 1e-3, f"outlier columns: {np.argwhere(per_column > 1e-3)}"
    with shaderlib.overridden({"envmap/latlong_sample.glsl": NAIVE_LATLONG}):
        naive = _seam_errors(env, targets)
    assert all((row > 0.1).sum() in (1, 2) for row in naive)  # the naive lookup draws the line


def test_poles_are_not_over_blurred(gl):
    """Near a pole du/dx is huge; the fix scales it by sin(theta) so the LOD stays small."""
    env = glfx.Environment.latlong(SMOOTH(E.latlong_texel_dirs(64)).astype(np.float32))
    for t, up in (((0, 1, 0), (0, 0, -1)), ((0, -1, 0), (0, 0, 1))):
        cam = glfx.Camera(eye=(0, 0, 0), target=t, up=up, fov_y=60.0)
        img = glfx.render(glfx.Scene(camera=cam, environment=env), 64, 64)
        assert np.abs(img - E.latlong_bilinear(env.data, cam.rays(64, 64))).max() < 1e-3
        with shaderlib.overridden({"envmap/latlong_sample.glsl": NAIVE_LATLONG}):
            naive = glfx.render(glfx.Scene(camera=cam, environment=env), 64, 64)
        assert np.abs(naive - E.latlong_bilinear(env.data, cam.rays(64, 64))).max() > 0.02


# ----------------------------------------------------------------------------- procedural environment

@pytest.mark.parametrize("name", ["studio", "sky", "white"])
def test_procedural_background_matches_its_twin(gl, name):
    env = glfx.Environment.procedural(name)
    for t in ((0, 0, -1), (0.4, 0.5, -0.6), (0, -1, 0.3), (0, 0.1, 1)):
        cam = glfx.Camera(eye=(0, 0, 0), target=t, fov_y=80.0)
        img = glfx.render(glfx.Scene(camera=cam, environment=env), 48, 48, envmap="procedural")
        want = E.PROCEDURAL_FUNCS[name](cam.rays(48, 48))
        assert np.all(np.abs(img - want) <= 2e-3 + 2e-3 * want), f"{name} toward {t}"


def test_studio_has_a_sun_panels_and_ground():
    up, down, sun = E.env_studio(np.array([[0, 1, 0], [0, -1, 0], E.SUN_DIR], float))
    assert sun.min() > 30 and up[2] > up[0] and down.max() < 1.0
    for col, az, el, _, _ in E.STUDIO_PANELS:
        d = np.array([np.cos(el) * np.sin(az), np.sin(el), -np.cos(el) * np.cos(az)])
        assert np.allclose(E.env_studio(d), col)


SPECS = twin_specs.load("envmap").TWIN_SPECS


def test_twin_registry_covers_the_hard_cases():
    """tests/test_twins.py runs the registry; here: every mapping and procedural chunk function is
    in it, with poles, the seam, -Z and the sphere map's singular point among its hard cases."""
    for name in ("latlong_uv", "latlong_dir", "sphere_uv", "sphere_dir", "cube_face_uv", "cube_dir",
                 "env_studio", "env_sky", "env_white", "env_panel"):
        assert name in SPECS and callable(getattr(E, name)), name
    labels = " ".join(SPECS["latlong_uv"]["hard_labels"] + SPECS["sphere_uv"]["hard_labels"])
    for must in ("pole", "seam", "-Z", "r = (0, 0, -1)"):
        assert must in labels
    hard = SPECS["sphere_uv"]["hard"]()["r"]
    assert np.all(np.isfinite(E.sphere_uv(hard))) and np.any(np.all(hard == [0, 0, -1], -1))


# ----------------------------------------------------------------------------- conversions

def test_latlong_to_cube_orientation_and_values(gl):
    n = 16
    faces = gpu.latlong_to_cube(encode(E.latlong_texel_dirs(64)), n)
    assert faces.shape == (6, n, n, 3) and faces.dtype == np.float32
    err = angle_deg(decode(faces), E.cube_texel_dirs(n))
    assert err.max() < 180 / 64                           # within one lat-long texel
    smooth = gpu.latlong_to_cube(glfx.Environment.latlong(SMOOTH(E.latlong_texel_dirs(64)).astype(np.float32)), n)
    assert np.abs(smooth - SMOOTH(E.cube_texel_dirs(n))).max() < 0.01


def test_latlong_to_cube_of_the_procedural_studio_is_exact_per_texel(gl):
    faces = gpu.latlong_to_cube(glfx.Environment.procedural("studio"), 16)
    want = E.env_studio(E.cube_texel_dirs(16))
    assert np.all(np.abs(faces - want) <= 2e-3 + 2e-3 * want)


def test_make_sphere_map_photographs_a_mirrored_ball(gl):
    n, h = 64, 128
    cam = glfx.Camera(eye=(1, 2, 3), target=(0, 0, 0))
    view = cam.view_matrix()
    ball = gpu.make_sphere_map(encode(E.latlong_texel_dirs(h)), n, view=view)
    assert ball.shape == (n, n, 3) and ball.dtype == np.float32 and np.all(np.isfinite(ball))
    world = E.sphere_texel_dirs(n) @ view[:3, :3]          # view to world: V^T r
    err = angle_deg(decode(ball), world)
    assert err.max() < 180 / h                             # rim included: within a lat-long texel
    outside = np.linalg.norm(2 * (np.indices((n, n)).transpose(1, 2, 0) + 0.5) / n - 1, axis=-1) >= 1
    assert angle_deg(decode(ball[outside]), -view[2, :3]).max() < 180 / h   # the rim direction -Z_view
    studio = gpu.make_sphere_map(glfx.Environment.procedural("studio"), n)
    want = E.env_studio(E.sphere_texel_dirs(n))
    assert np.all(np.abs(studio - want) <= 2e-3 + 2e-3 * want)


def test_sphere_map_glass_render_has_no_nan(gl):
    """Refracted rays point away from the viewer, into the rim singularity: guarded, finite."""
    scene = glfx.Scene(objects=[glfx.Object(meshes.sphere(), glfx.Glass())])
    img = glfx.render(scene, 64, 64, envmap="sphere", envmap_size=64)
    assert np.all(np.isfinite(img)) and img.min() >= 0 and img.mean() > 0.1


def test_evaluate_every_kind(gl, rng):
    d = unit(rng, 500)
    ll = SMOOTH(E.latlong_texel_dirs(32)).astype(np.float32)
    assert np.allclose(E.evaluate(glfx.Environment.latlong(ll), d), E.latlong_bilinear(ll, d))
    faces = gpu.latlong_to_cube(ll, 16)
    assert np.abs(E.evaluate(glfx.Environment.cube(faces), d) - SMOOTH(d)).max() < 0.02
    view = glfx.Camera(eye=(0, 1, 3)).view_matrix()
    ball = gpu.make_sphere_map(ll, 64, view=view)
    front = (d @ view[:3, :3].T)[:, 2] > -0.5              # away from the rim
    got = E.evaluate(glfx.Environment.sphere(ball), d, view=view)
    assert np.abs(got - SMOOTH(d))[front].max() < 0.02
    assert np.allclose(glfx.Environment.procedural("sky").evaluate(d), E.env_sky(d))


# ----------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("make, match", [
    (lambda: glfx.Environment.latlong(np.ones((8, 16))), "shape"),
    (lambda: glfx.Environment.latlong(np.ones((8, 16, 2))), "shape"),
    (lambda: glfx.Environment.latlong(np.ones((8, 16, 3), np.uint8)), "integer"),
    (lambda: glfx.Environment.latlong(np.full((8, 16, 3), np.nan)), "NaN"),
    (lambda: glfx.Environment.latlong(-np.ones((8, 16, 3))), "negative"),
    (lambda: glfx.Environment.cube(np.ones((5, 4, 4, 3))), "6 square faces"),
    (lambda: glfx.Environment.sphere(np.ones((8, 6, 3))), "square"),
    (lambda: glfx.Environment.procedural("beach"), "studio"),
    (lambda: gpu.make_sphere_map(glfx.Environment.procedural("sky"), 0), "size"),
    (lambda: gpu.make_sphere_map(glfx.Environment.procedural("sky"), 8, view=2 * np.eye(4)), "rotation"),
    (lambda: gpu.latlong_to_cube(np.ones((8, 16, 3), np.float32), 8.5), "size"),
    (lambda: gpu.lookup(glfx.Environment.procedural("sky"), np.zeros((2, 3))), "non-zero"),
])
def test_bad_environment_input_is_a_value_error(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_procedural_option_needs_a_procedural_environment(gl):
    scene = glfx.Scene(environment=glfx.Environment.latlong(np.ones((8, 16, 3), np.float32)))
    with pytest.raises(ValueError, match="procedural"):
        glfx.render(scene, 8, 8, envmap="procedural")


# ----------------------------------------------------------------------------- dynamic cube maps

def _glass_and_box(material=None, box_at=(-0.7, 0.0, -2.5)):
    t = np.eye(4)
    t[:3, 3] = box_at
    box = glfx.Object(meshes.box(1.0), glfx.Diffuse((0.9, 0.05, 0.9)), transform=t, name="box")
    ball = glfx.Object(meshes.sphere(), material or glfx.Glass(), name="ball")
    return glfx.Scene(camera=glfx.Camera(eye=(0, 0, 4), target=(0, 0, 0)), objects=[ball, box])


def _magenta(img):
    return (img[..., 0] > 0.25) & (img[..., 2] > 0.25) & (img[..., 1] < 0.4 * np.minimum(img[..., 0], img[..., 2]))


def _ball_pixels(cam, n):
    rays, e = cam.rays(n, n), np.asarray(cam.eye)
    b = rays @ e
    return b * b - (e @ e - 1.0) > 0


def test_plan_adds_a_dynamic_cube_only_when_something_can_be_seen():
    lone = glfx.Scene(objects=[glfx.Object(meshes.sphere(), glfx.Glass())])
    assert "dynamic_cube" not in glfx.plan(lone).kinds
    assert "dynamic_cube" in glfx.plan(lone, dynamic_cube="on").kinds
    scene = _glass_and_box()
    p = glfx.plan(scene)
    assert p.names()[-3:] == ["dynamic_cube[0]", "surface[0]", "surface[1]"]
    surf = p.passes[-2]
    assert surf.defines.get("ENVMAP_TYPE_CUBE") and "ENVMAP_TYPE_LATLONG" not in surf.defines
    assert "env_dynamic[0]" in surf.reads and surf.params["env_resource"] == "env_dynamic[0]"
    assert "ENVMAP_TYPE_LATLONG" in p.passes[-1].defines   # the diffuse box reads the scene's map
    assert "dynamic_cube" not in glfx.plan(scene, dynamic_cube="off").kinds
    assert "cube map from object 0's centre" in p.explain()


def test_dynamic_cube_shows_the_other_object_in_the_glass(gl):
    scene = _glass_and_box()
    ball = _ball_pixels(scene.camera, 64)
    on = glfx.render(scene, 64, 64, dynamic_cube="on", cube_size=64)
    off = glfx.render(scene, 64, 64, dynamic_cube="off")
    assert (_magenta(on) & ball).sum() > 30                # the box, refracted, inside the ball
    assert (_magenta(off) & ball).sum() == 0
    assert np.abs(on - off)[~ball].max() < 1e-4            # the rest of the image is unchanged


def test_dynamic_cube_in_a_mirror(gl):
    scene = _glass_and_box(glfx.Mirror(), box_at=(1.6, 0.0, 1.5))
    ball = _ball_pixels(scene.camera, 64)
    on = glfx.render(scene, 64, 64, cube_size=64)         # auto: the box is there to be seen
    off = glfx.render(scene, 64, 64, dynamic_cube="off")
    assert (_magenta(on) & ball).sum() > 20 and (_magenta(off) & ball).sum() == 0


def test_dynamic_cube_faces_follow_the_face_table(gl):
    """Render the dynamic cube of a tiny mirror at the origin in a direction-encoding world:
    the cube map it reads must hold each texel's own direction."""
    env = glfx.Environment.latlong(encode(E.latlong_texel_dirs(64)))
    t = np.eye(4)
    t[:3, 3] = (0, -5, 0)
    floor = glfx.Object(meshes.box(0.1), glfx.Diffuse(), transform=t)
    mirror = glfx.Object(meshes.sphere(0.01, subdivisions=1), glfx.Mirror())
    scene = glfx.Scene(camera=glfx.Camera(eye=(0, 0, 3)), environment=env, objects=[mirror, floor])
    r = glfx.renderer.Renderer()
    r.render(scene, 16, 16, cube_size=16)
    faces = gpu.read_texture(r.last_frame.res["env_dynamic[0]"]["tex"])
    err = angle_deg(decode(faces), E.cube_texel_dirs(16))
    below = E.cube_texel_dirs(16)[..., 1] < -0.95          # where the little box is seen
    assert err[~below].max() < 180 / 64


# ----------------------------------------------------------------------------- ladder and figures

def test_envmap_ladder_orders_the_map_kinds(gl):
    from glfx import bench, metrics
    from glfx.ladders import envmap as ladder
    assert "envmap" in bench.load_ladders()
    ref, rungs = ladder.build(96, 96, quick=True)
    assert ref.shape == (96, 96, 3) and ref.dtype == np.float32
    err = {r.name: metrics.relative_rmse(glfx.render(r.scene, 96, 96, **r.options), ref) for r in rungs}
    for kind, (_, _, (small, large)) in ladder.SIZES.items():
        assert err[f"{kind} {large}"] < err[f"{kind} {small}"], kind   # resolution helps
    assert err["sphere 256"] > max(err["latlong 256"], err["cube 128"])  # the rim costs the sphere map
    assert 0 < err["procedural, 1 ray/pixel"] < err["sphere 256"]


def test_lesson_figures_render(gl):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from glfx import tour
    figs = [f for f in tour.load_figures() if f.lesson == "01_environment_maps"]
    assert len(figs) >= 8
    for f in figs:
        out = f.make()
        if hasattr(out, "savefig"):
            assert out.axes, f.key
            plt.close(out)
        else:
            assert out.ndim == 3 and max(out.shape[:2]) <= 256 and np.all(np.isfinite(out)) and out.max() > 0, f.key
