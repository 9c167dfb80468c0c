"""Multiple refractions (slide "Multiple Refractions", PHYSICS.md sections 6 and 11).

Wyman 2005, Oliveira & Brauwers 2007 (``two-interface``), Davis & Wyman 2007 and the traced
reference, held to float64 oracles: the analytic glass sphere, ``glfx.reference.trace_glass`` and
``glfx.multiple_refraction.strongest_exit``. Every tolerance and SSIM floor below was measured on llvmpipe
(Mesa, 2 cores) and is written next to the value it was measured at.
"""
import numpy as np
import pytest
import trimesh

import glfx
from glfx import envmap, meshes, metrics
from glfx.passes.multiple_refraction import (coverage, gpu_normal_distances, normal_distances, read_layer,
                                   refraction_exits)
from glfx.passes.multiple_refraction_traced import build_bvh
from glfx.reference import (camera_rays, descartes_deviation, glass_sphere, sphere_exit_direction,
                            trace_glass, wyman_distance_error)
from glfx.multiple_refraction import strongest_exit

MODES = ("single", "wyman", "two-interface", "davis-wyman", "traced")
N = 1.5


def _rotation(axis, degrees):
    return trimesh.transformations.rotation_matrix(np.radians(degrees), axis)


def sphere_scene(env="sky", glass=None, eye=(0.0, 0.0, 4.0), fov=40.0):
    return glfx.Scene(camera=glfx.Camera(eye=eye, fov_y=fov), environment=glfx.Environment.procedural(env),
                      objects=[glfx.Object(meshes.sphere(1.0, 4), glass or glfx.Glass(N))])


def prism_scene(env="sky"):
    return glfx.Scene(camera=glfx.Camera(eye=(-1.2, 0.4, 3.0), fov_y=35.0),
                      environment=glfx.Environment.procedural(env),
                      objects=[glfx.Object(meshes.prism(45.0, 1.0, 1.0), glfx.Glass(N))])


def cube_scene(env="studio"):
    return glfx.Scene(camera=glfx.Camera(eye=(0.0, 0.3, 4.0), fov_y=35.0),
                      environment=glfx.Environment.procedural(env),
                      objects=[glfx.Object(meshes.box((1.3, 1.3, 1.3)), glfx.Glass(N),
                                           transform=_rotation([1, 1, 0], 35.0))])


def torus_scene(env="studio"):
    return glfx.Scene(camera=glfx.Camera(eye=(0.0, 1.5, 3.5), fov_y=35.0),
                      environment=glfx.Environment.procedural(env),
                      objects=[glfx.Object(meshes.torus(), glfx.Glass(N))])


def pixel_rays(scene, size):
    c = scene.camera
    return np.asarray(c.eye, float), camera_rays(c.eye, c.target, c.up, c.fov_y, size, size)


def sphere_incidence(scene, size):
    """Per pixel incidence angle (degrees) on the unit sphere at the origin; NaN where it misses."""
    eye, d = pixel_rays(scene, size)
    b = d @ eye
    disc = b * b - (eye @ eye - 1.0)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    P = eye + t[..., None] * d
    cos_i = np.clip(-(d * P).sum(-1), 0.0, 1.0)
    return np.where(disc > 0, np.degrees(np.arccos(cos_i)), np.nan)


def angle_deg(a, b):
    return np.degrees(np.arccos(np.clip((a * b).sum(-1), -1.0, 1.0)))


# ----------------------------------------------------------------------------- the plan

def test_plan_lists_the_passes_of_each_mode():
    scene = sphere_scene(glass=glfx.Glass(N, absorption_color=(0.8, 0.6, 0.4)))
    names = {m: glfx.plan(scene, refraction=m).names() for m in MODES}
    assert "thickness[0]" in names["single"]
    for m in MODES[1:]:             # these modes know the refracted path: no view-ray thickness
        assert not any(n.startswith("thickness") for n in names[m]), (m, names[m])
    assert {"backfaces[0]", "normal-distance[0]"} <= set(names["wyman"])
    assert "backfaces[0]" in names["two-interface"] and "frontfaces[0]" not in names["two-interface"]
    assert {"backfaces[0]", "frontfaces[0]"} <= set(names["davis-wyman"])
    assert "trace-scene[0]" in names["traced"] and "backfaces[0]" not in names["traced"]
    dw = glfx.plan(scene, refraction="davis-wyman", tir_bounces=3, march_steps=8).find("surface")[0].defines
    assert dw["TIR_BOUNCES"] == 3 and dw["MARCH_STEPS"] == 8 and dw["REFRACTION_DAVIS_WYMAN"]
    assert glfx.plan(scene, refraction="traced", trace_depth=5).find("surface")[0].defines["TRACE_DEPTH"] == 5
    with pytest.raises(ValueError, match="march_steps"):
        glfx.plan(scene, refraction="two-interface", march_steps=0)


def test_bvh_partitions_the_triangles():
    rng = np.random.default_rng(7)
    c = rng.uniform(-1, 1, (1000, 3))
    lo, hi = c - rng.uniform(0, 0.1, c.shape), c + rng.uniform(0, 0.1, c.shape)
    nlo, nhi, first, count, order, depth = build_bvh(lo, hi, leaf_size=4)
    assert sorted(order.tolist()) == list(range(1000))
    assert np.all(count <= 4) and count.sum() == 1000
    assert depth <= 10                                   # median splits: ceil(log2(1000 / 4)) + 1
    for i in np.flatnonzero(count == 0):                 # inner boxes enclose their children
        for k in (first[i], first[i] + 1):
            assert np.all(nlo[k] >= nlo[i]) and np.all(nhi[k] <= nhi[i])
    for i in np.flatnonzero(count > 0):                  # leaf boxes enclose their triangles
        idx = order[first[i]:first[i] + count[i]]
        assert np.all(lo[idx] >= nlo[i]) and np.all(hi[idx] <= nhi[i])
    assert build_bvh(lo[:3], hi[:3])[3].tolist() == [3]  # a small mesh is one leaf: brute force
    with pytest.raises(ValueError):
        build_bvh(np.zeros((0, 3)), np.zeros((0, 3)))


@pytest.mark.parametrize("mesh", [meshes.sphere(1.0, 2), meshes.torus(), meshes.box((1.0, 2.0, 3.0))],
                         ids=["sphere", "torus", "box"])
def test_wyman_normal_distances_gpu_match_float64(gl, mesh):
    from glfx import context
    from glfx.renderer import GpuMesh
    with context.use(gl):
        gm = GpuMesh(gl, mesh)
        gpu = gpu_normal_distances(gl, gm)
    cpu = normal_distances(gm.shaded)
    assert np.abs(gpu - cpu).max() < 1e-5               # measured <= 6.5e-7 (float32 casts, no cracks)
    assert cpu.min() > 0.0


def test_back_face_layer_holds_normals_and_distances(gl):
    scene = sphere_scene()
    size = 64
    glfx.render(scene, size, size, refraction="two-interface", envmap="procedural")
    layer = read_layer("backfaces[0]")
    eye, d = pixel_rays(scene, size)
    b = d @ eye
    disc = b * b - (eye @ eye - 1.0)
    far = -b + np.sqrt(np.maximum(disc, 0.0))           # the sphere's far side along each pixel ray
    inner = disc > 0.05                                  # away from the silhouette's pixel steps
    assert np.all(layer["mask"][inner]) and not layer["mask"][disc < -0.05].any()
    err = np.abs(layer["distance"] - far)[inner]
    assert np.median(err) < 2e-3 and err.max() < 8e-3   # measured 1.1e-3, 3.9e-3: facets lie inside
    normal = eye + far[..., None] * d
    assert angle_deg(layer["normal"], normal)[inner].max() < 1.0        # measured 0.3 deg
    with pytest.raises(ValueError, match="frontfaces"):
        read_layer("frontfaces[0]")                      # two-interface renders no front layer


def test_back_face_layer_falls_back_to_outward_face_normals(gl):
    """A zero-length vertex normal falls back to the screen-space face normal, flipped outward
    on back faces: forced here on a box, whose face normals are the true ones."""
    from glfx import shaderlib
    t = np.eye(4)
    t[:3, :3] = trimesh.transformations.euler_matrix(0.4, 0.7, 0.0)[:3, :3]
    scene = glfx.Scene(camera=glfx.Camera(eye=(0, 0, 4)),
                       objects=[glfx.Object(meshes.box((1.2, 1.2, 1.2)), glfx.Glass(1.5), transform=t)])
    glfx.render(scene, 64, 64, refraction="two-interface", envmap="procedural")
    want = read_layer("backfaces[0]")
    text = (shaderlib.SHADER_ROOT / "programs/heightfield.frag").read_text()
    forced = text.replace("float len = length(v_normal);", "float len = 0.0;")
    assert forced != text
    with shaderlib.overridden({"programs/heightfield.frag": forced}):
        glfx.render(scene, 64, 64, refraction="two-interface", envmap="procedural")
        got = read_layer("backfaces[0]")
    m = want["mask"] & got["mask"]
    assert m.sum() > 500 and np.all(np.isfinite(got["normal"][m]))
    agree = angle_deg(got["normal"], want["normal"])[m] < 1.0
    assert agree.mean() > 0.97     # all but the pixels along the box's edges


# ----------------------------------------------------------------------------- exit directions

@pytest.fixture(scope="module")
def sphere_exits(gl):
    scene = sphere_scene()
    size = 96
    eye, d = pixel_rays(scene, size)
    ref = sphere_exit_direction(eye, d, n=N)
    theta = sphere_incidence(scene, size)
    out = {m: refraction_exits(scene, size, size, refraction=m) for m in MODES}
    return scene, ref, theta, out


# (median, p95, max) exit-direction error in degrees for theta_i < 60, 96x96; measured
# traced 0.025/0.086/0.111, two-interface 0.035/0.084/0.114 (4 steps), davis-wyman 0.041/0.089/0.125,
# wyman 0.69/5.8/7.9 (its distance estimate is short: the exit point is wrong), single 13.9/23.3/24.7.
EXIT_LIMITS = {"traced": (0.05, 0.15, 0.25), "two-interface": (0.08, 0.15, 0.3),
               "davis-wyman": (0.08, 0.15, 0.3), "wyman": (1.2, 8.0, 12.0)}


@pytest.mark.parametrize("mode", sorted(EXIT_LIMITS))
def test_exit_directions_through_a_sphere(sphere_exits, mode):
    _, ref, theta, out = sphere_exits
    e = out[mode]
    assert np.array_equal(e["glass"], np.isfinite(theta))
    inner = e["glass"] & (theta < 60.0)
    err = angle_deg(e["direction"], ref)[inner]
    med, p95, mx = EXIT_LIMITS[mode]
    assert np.median(err) < med and np.percentile(err, 95) < p95 and err.max() < mx, \
        (mode, np.median(err), np.percentile(err, 95), err.max())
    assert e["covered"][e["glass"]].all()


def test_traced_exit_follows_descartes_deviation(sphere_exits):
    scene, _, theta, out = sphere_exits
    e = out["traced"]
    _, d = pixel_rays(scene, 96)
    sel = e["glass"] & (theta < 70.0)
    deviation = angle_deg(e["direction"], d)[sel]
    expected = np.degrees(descartes_deviation(np.radians(theta[sel]), N, k=0))
    assert np.abs(deviation - expected).max() < 0.3     # measured 0.18 deg (tessellation, float32)
    single = angle_deg(out["single"]["direction"], d)[sel]
    assert np.abs(single - expected).mean() > 5.0        # one interface bends far too little


# ----------------------------------------------------------------------------- Wyman 2005

def test_wyman_distance_underestimates_of_a_sphere(sphere_exits):
    angles = np.array([10.0, 30.0, 45.0, 60.0, 75.0])
    known = np.array([0.003, 0.032, 0.074, 0.135, 0.211])            # PHYSICS.md section 6
    np.testing.assert_allclose(wyman_distance_error(angles, N), known, atol=6e-4)
    th = np.radians(angles)
    tt = np.arcsin(np.sin(th) / N)
    glsl_d = glfx.glsl.evaluate("wyman_distance", theta_i=th, theta_t=tt, eta=np.full(5, 1 / N),
                                d_v=2 * np.cos(th), d_n=np.full(5, 2.0))
    np.testing.assert_allclose((2 * np.cos(tt) - glsl_d) / (2 * np.cos(tt)), known, atol=6e-4)
    # the same underestimates, end to end: the rendered path lengths of Wyman's mode
    _, _, theta, out = sphere_exits
    L = out["wyman"]["path_length"]
    true = 2.0 * np.cos(np.arcsin(np.sin(np.radians(theta)) / N))
    for a, k in zip(angles, known):
        band = np.abs(theta - a) < 2.5
        measured = np.median(((true - L) / true)[band])
        assert abs(measured - k) < 0.006, (a, measured, k)    # measured within 0.0034 (d_N, pixels)
    # and the marched mode is right: Oliveira & Brauwers' path is the true chord
    L2 = out["two-interface"]["path_length"]
    sel = np.isfinite(theta) & (theta < 75)
    assert np.abs((true - L2) / true)[sel].max() < 0.01          # measured 0.2 % (tessellation)


# ----------------------------------------------------------------------------- total internal reflection

def test_total_internal_reflection_in_a_prism(gl):
    scene = prism_scene()
    size = 64
    eye, d = pixel_rays(scene, size)
    ref, inside, hit, tir = strongest_exit(scene.objects[0].mesh, N, eye, d.reshape(-1, 3))
    ref = ref.reshape(d.shape)
    inside, hit, tir = (a.reshape(size, size) for a in (inside, hit, tir))
    sel = hit & (tir > 0)
    assert sel.sum() > 1000                              # every ray that enters reflects totally
    err = {}
    for mode, opts in (("two-interface", {}), ("davis-wyman", {"tir_bounces": 2}), ("traced", {})):
        e = refraction_exits(scene, size, size, refraction=mode, **opts)
        assert np.array_equal(e["glass"], hit)
        err[mode] = angle_deg(e["direction"], ref)[sel]
        if mode != "two-interface":
            np.testing.assert_allclose(np.median(e["path_length"][sel]), np.median(inside[sel]), rtol=2e-3)
    assert np.percentile(err["traced"], 99.9) < 0.1       # measured max 0.014 deg
    assert (err["davis-wyman"] < 1.0).mean() > 0.8        # measured 0.848: creases blur layer normals
    assert np.median(err["two-interface"]) > 5.0          # measured 9.7: no TIR handling
    assert np.median(err["davis-wyman"]) < 0.05


def test_total_internal_reflection_from_inside_an_object(gl):
    mesh = meshes.box((3.0, 3.0, 3.0))
    cam = glfx.Camera(eye=(0.3, 0.2, 0.5), target=(1.0, 0.4, -1.0), fov_y=100.0)
    scene = glfx.Scene(camera=cam, environment=glfx.Environment.procedural("studio"),
                       objects=[glfx.Object(mesh, glfx.Glass(N))])
    size = 64
    eye, d = pixel_rays(scene, size)
    ref = trace_glass(mesh, N, eye, d, envmap.env_studio, max_depth=8)
    img = glfx.render(scene, size, size, refraction="traced", envmap="procedural")
    err = np.abs(img - ref).max(-1)
    assert metrics.ssim(img, ref) > 0.999                 # measured 1.0000
    assert np.median(err) < 1e-5 and np.percentile(err, 99) < 1e-3   # measured 1e-7, 6e-5
    exits = refraction_exits(scene, size, size, refraction="traced")
    assert exits["tir"].sum() > 1000                      # measured 1387 of 4096 pixels reflect totally
    single = glfx.render(scene, size, size, refraction="single", envmap="procedural")
    for mode in ("wyman", "two-interface", "davis-wyman"):  # from inside, one interface is all they see
        np.testing.assert_allclose(glfx.render(scene, size, size, refraction=mode, envmap="procedural"),
                                   single, atol=1e-6)


def test_camera_inside_absorbing_glass_absorbs_from_the_eye(gl):
    """The eye-to-surface segment lies in the glass: it absorbs the reflected and refracted light."""
    from glfx.passes.thickness import raycast_thickness_map
    glass = glfx.Glass(N, absorption_color=(0.5, 0.7, 0.9), absorption_depth=1.0)
    cam = glfx.Camera(eye=(0.3, 0.2, 0.5), target=(1.0, 0.4, -1.0), fov_y=100.0)
    size = 48

    def scene(env):
        return glfx.Scene(camera=cam, environment=glfx.Environment.procedural(env),
                          objects=[glfx.Object(meshes.box((3.0, 3.0, 3.0)), glass)])
    eye, d = pixel_rays(scene("studio"), size)
    ref = trace_glass(scene("studio").objects[0].mesh, N, eye, d, envmap.env_studio, sigma=glass.sigma())
    img = glfx.render(scene("studio"), size, size, refraction="traced", envmap="procedural")
    assert metrics.ssim(img, ref) > 0.999 and abs(img.mean() / ref.mean() - 1.0) < 1e-3  # was 1.77x
    # white furnace: the image-space modes see one interface from inside, so every pixel is
    # (R + 1 - R) exp(-sigma d) with d the eye-to-wall distance (reflection absorbed too)
    white = np.exp(-glass.sigma() * raycast_thickness_map(scene("white"), 0, size, size)[..., None])
    for mode in ("single", "wyman", "two-interface", "davis-wyman"):
        for shading in ("fragment", "vertex"):
            got = glfx.render(scene("white"), size, size, refraction=mode, envmap="procedural", shading=shading)
            assert np.abs(got - white).max() < 1e-5, (mode, shading)      # measured 1.9e-7


# ----------------------------------------------------------------------------- energy

@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("make", [sphere_scene, prism_scene, torus_scene], ids=["sphere", "prism", "torus"])
def test_white_furnace(gl, make, mode):
    img = glfx.render(make("white"), 64, 64, refraction=mode, envmap="procedural")
    assert np.abs(img - 1.0).max() < 2e-3, np.abs(img - 1.0).max()    # measured <= 2.4e-7


# ----------------------------------------------------------------------------- the traced reference

def test_traced_matches_the_analytic_sphere(gl):
    glass = glfx.Glass(N, absorption_color=(0.9, 0.6, 0.3))
    scene = sphere_scene(glass=glass)
    size = 64
    eye, d = pixel_rays(scene, size)
    ref = glass_sphere(eye, d, envmap.env_sky, radius=1.0, ior=N, sigma=glass.sigma())
    img = glfx.render(scene, size, size, refraction="traced", envmap="procedural")
    err = np.abs(img - ref).max(-1)
    assert metrics.ssim(img, ref) > 0.999                 # measured 0.99982
    assert np.median(err) < 1e-5                          # measured 7e-8
    assert np.percentile(err, 95) < 0.005                 # measured 0.0014
    assert np.percentile(err, 99) < 0.02                  # measured 0.008 (sun edges, tessellation)
    assert abs(img.mean() - ref.mean()) < 2e-3 * ref.mean()


def test_absorption_follows_the_refracted_path(gl):
    """White environment: the two-interface pixel is R1 + (1 - R1) exp(-sigma 2R cos theta_t)."""
    glass = glfx.Glass(N, absorption_color=(0.5, 0.5, 0.5), absorption_depth=1.0)
    scene = sphere_scene("white", glass=glass)
    size = 64
    theta = np.radians(sphere_incidence(scene, size))
    sel = np.isfinite(theta) & (theta < np.radians(70))
    from glfx.reference import fresnel_exact
    R1 = fresnel_exact(np.cos(theta[sel]), 1.0, N)
    chord = 2.0 * np.cos(np.arcsin(np.sin(theta[sel]) / N))
    expected = R1 + (1 - R1) * np.exp(-glass.sigma()[0] * chord)
    img = glfx.render(scene, size, size, refraction="two-interface", envmap="procedural")[..., 0][sel]
    assert np.abs(img - expected).max() < 4e-3           # measured 1.9e-3
    view = 2.0 * np.cos(theta[sel])                       # the view-ray chord is too short
    single = glfx.render(scene, size, size, refraction="single", envmap="procedural")[..., 0][sel]
    np.testing.assert_allclose(single, R1 + (1 - R1) * np.exp(-glass.sigma()[0] * view), atol=5e-3)
    assert (single - expected)[theta[sel] > np.radians(40)].min() > 0.01


# ----------------------------------------------------------------------------- images against traced

# SSIM against the traced image (96x96, procedural studio environment); measured values in the
# comments. Each mode's floor sits a little below its measurement; the ladder's order holds.
SSIM_FLOORS = {
    "sphere": {"single": (0.62, 0.644), "wyman": (0.82, 0.855), "two-interface": (0.96, 0.982),
               "davis-wyman": (0.96, 0.982)},
    "cube": {"single": (0.52, 0.556), "wyman": (0.68, 0.715), "two-interface": (0.73, 0.764),
             "davis-wyman": (0.83, 0.864)},
    "prism": {"single": (0.65, 0.685), "wyman": (0.73, 0.765), "two-interface": (0.72, 0.749),
              "davis-wyman": (0.92, 0.951)},
}
SCENES = {"sphere": lambda: sphere_scene("studio"), "cube": cube_scene, "prism": lambda: prism_scene("studio")}


@pytest.fixture(scope="module")
def traced_images(gl):
    return {k: glfx.render(make(), 96, 96, refraction="traced", envmap="procedural") for k, make in SCENES.items()}


@pytest.mark.parametrize("scene_name", sorted(SSIM_FLOORS))
def test_modes_against_traced(traced_images, scene_name):
    ref = traced_images[scene_name]
    got = {}
    for mode, (floor, measured) in SSIM_FLOORS[scene_name].items():
        img = glfx.render(SCENES[scene_name](), 96, 96, refraction=mode, envmap="procedural")
        got[mode] = metrics.ssim(img, ref)
        assert got[mode] > floor, (scene_name, mode, got[mode], measured)
    assert got["single"] < got["wyman"] and got["single"] < got["two-interface"] <= got["davis-wyman"] + 1e-3


# ----------------------------------------------------------------------------- fallbacks

def test_exits_off_screen_fall_back_to_the_single_interface(gl):
    plate = glfx.Object(meshes.box((4.0, 4.0, 1.0)), glfx.Glass(N), transform=_rotation([0, 1, 0], 45.0))
    scene = glfx.Scene(camera=glfx.Camera(eye=(0.0, 0.0, 3.5), fov_y=30.0),     # the plate overfills the frame
                       environment=glfx.Environment.procedural("studio"), objects=[plate])
    size = 64
    single = glfx.render(scene, size, size, refraction="single", envmap="procedural")
    for mode in ("wyman", "two-interface", "davis-wyman"):
        img = glfx.render(scene, size, size, refraction=mode, envmap="procedural")
        flagged = coverage() < 0.5
        assert 300 < flagged.sum() < 1200, (mode, flagged.sum())        # measured 576, 520, 520
        np.testing.assert_allclose(img[flagged], single[flagged], atol=1e-5)
        assert np.abs(img - single)[~flagged].max() > 0.1               # elsewhere the second interface
        assert np.all(img.max(-1) > 0.01)                 # nothing black, no NaN (render raises on NaN)
        assert np.array_equal(refraction_exits(scene, size, size, refraction=mode)["covered"], ~flagged)


# ----------------------------------------------------------------------------- the tracer in a scene

def test_traced_sees_other_objects_and_disperses(gl):
    floor = glfx.Object(meshes.box((12.0, 0.1, 12.0)), glfx.Diffuse((0.9, 0.1, 0.1)),
                        transform=trimesh.transformations.translation_matrix([0, -1.15, 0]))
    base = sphere_scene("studio")
    with_floor = glfx.Scene(camera=base.camera, environment=base.environment, objects=base.objects + [floor])
    ball = np.isfinite(sphere_incidence(base, 64))
    a = glfx.render(base, 64, 64, refraction="traced", envmap="procedural")
    b = glfx.render(with_floor, 64, 64, refraction="traced", envmap="procedural")
    redder = (b[..., 0] - b[..., 1]) - (a[..., 0] - a[..., 1])
    assert (redder[ball] > 0.05).mean() > 0.15            # measured 0.23: the floor, upside down
    blind = glfx.render(with_floor, 64, 64, refraction="two-interface", envmap="procedural", dynamic_cube="off")
    np.testing.assert_allclose(blind[ball], glfx.render(base, 64, 64, refraction="two-interface",
                                                          envmap="procedural")[ball], atol=1e-6)
    disp = glfx.Scene(camera=base.camera, environment=base.environment,
                      objects=[glfx.Object(base.objects[0].mesh, glfx.Glass("sf11"))])
    c = glfx.render(disp, 64, 64, refraction="traced", envmap="procedural")
    assert np.abs(c - a)[ball].max() > 0.1                # one index per dispersion sample
