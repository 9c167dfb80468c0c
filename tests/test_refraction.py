"""Refraction direction on the GPU and in rendered images (slides "Refraction", "Refraction Shader").

GLSL level (``glfx.glsl.evaluate``): the corrected Bec97 L-form equals GLSL ``refract``; the
slide's printed form is not unit length and points the wrong way; Snell's law, unit length and
coplanarity hold for float32 ``refract``.

Image level, against float64 twins of the same shading (direction-encoding environment, whose
radiance is ``0.5 + 0.5 d``, so a pixel shows the direction it looked up): a camera inside a
glass sphere sees a ring of total internal reflection; a camera inside a 45 degree prism sees
total internal reflection on the hypotenuse, exactly the mirror image, and no NaN; a glass of
ior 1 vanishes; per-vertex and per-fragment shading agree up to interpolation.
"""
import math

import numpy as np
import pytest

import glfx
from glfx import envmap, glsl, meshes, metrics, optics
from glfx.ladders.fresnel import sphere_shader_twin
from glfx.reference.multiple_refraction import first_hits

SEED = 7


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def f32(a):
    return np.asarray(a, np.float64).astype(np.float32).astype(np.float64)


def random_rays(n=20000, seed=SEED):
    rng = np.random.default_rng(seed)
    I = unit(rng.normal(size=(n, 3)))
    N = unit(rng.normal(size=(n, 3)))
    N = np.where((np.sum(N * I, -1) > 0)[:, None], -N, N)
    eta = np.exp(rng.uniform(math.log(0.25), math.log(4.0), n))
    return f32(I), f32(N), f32(eta)


def direction_env(height=256):
    """Lat-long map storing each texel's own direction as 0.5 + 0.5 d (linear RGB)."""
    tex = (0.5 + 0.5 * envmap.latlong_texel_dirs(height, 2 * height)).astype(np.float32)
    return glfx.Environment.latlong(tex, name="directions")


# ----------------------------------------------------------------------------- GLSL level

def test_bec97_corrected_equals_glsl_refract(gl):
    I, N, eta = random_rays()
    t_bec = glsl.evaluate("refract_bec97", L=-I, N=N, n=eta)
    t_glsl = glsl.evaluate("refract", I=I, N=N, eta=eta)
    k = 1.0 - eta ** 2 * (1.0 - np.sum(N * I, -1) ** 2)
    clear = np.abs(k) > 1e-3 * np.maximum(eta ** 2, 1.0)      # float32 may flip TIR right at critical
    assert np.abs(t_bec - t_glsl)[clear].max() < 2e-5
    tir = k < 0
    assert tir[clear].sum() > 1000
    assert np.all(t_bec[tir & clear] == 0.0), "total internal reflection must give vec3(0), as refract()"


def test_bec97_slide_is_not_unit_and_points_wrong(gl):
    theta = np.radians(np.linspace(0.0, 89.0, 90))
    L = np.stack([-np.sin(theta), np.cos(theta), 0 * theta], -1)
    N = np.broadcast_to([0.0, 1.0, 0.0], L.shape)
    n = 1 / 1.5
    slide = glsl.evaluate("refract_bec97_slide", L=L, N=N, n=n)
    right = glsl.evaluate("refract_bec97", L=L, N=N, n=n)
    length = np.linalg.norm(slide, axis=-1)
    assert length.max() < 0.84 and length.min() > 0.66          # PHYSICS.md statement 2: |t| != 1
    assert np.abs(np.linalg.norm(right, axis=-1) - 1).max() < 1e-6
    cos_err = np.sum(slide * right, -1) / length
    angle = np.degrees(np.arccos(np.clip(cos_err, -1, 1)))
    assert angle[0] < 0.05                                      # normal incidence: right direction, wrong length
    assert angle[45:].min() > 5.0 and angle.max() > 11.0        # oblique: the direction is wrong too
    same = glsl.evaluate("refract_bec97_slide", L=L, N=N, n=1.0)
    np.testing.assert_allclose(same, -L, atol=5e-6)             # n = 1: both forms give the straight ray


def test_glsl_refract_obeys_snell_unit_and_coplanar(gl):
    I, N, eta = random_rays()
    t = glsl.evaluate("refract", I=I, N=N, eta=eta).astype(np.float64)
    k = 1.0 - eta ** 2 * (1.0 - np.sum(N * I, -1) ** 2)
    ok = k > 1e-3 * np.maximum(eta ** 2, 1.0)
    I, N, eta, t = I[ok], N[ok], eta[ok], t[ok]
    sin_i = np.linalg.norm(np.cross(I, N), axis=-1)
    sin_t = np.linalg.norm(np.cross(t, N), axis=-1) / np.linalg.norm(t, axis=-1)
    assert np.abs(eta * sin_i - sin_t).max() < 2e-5, "Snell's law residual"
    assert np.abs(np.linalg.norm(t, axis=-1) - 1.0).max() < 2e-6, "directions are unit"
    assert np.abs(np.sum(t * np.cross(I, N), -1)).max() < 2e-6, "t lies in the plane of I and N"
    assert np.all(np.sum(t * N, -1) < 0.0), "t crosses to the far side"


def test_inside_to_outside_flips_normal_and_inverts_eta(gl):
    """Leaving glass at 30 degrees: N flipped to face I and eta = 1.5 bends the ray away from N."""
    theta = math.radians(30.0)
    I = np.array([math.sin(theta), math.cos(theta), 0.0])       # inside, travelling up through y = 0
    N_out = np.array([0.0, 1.0, 0.0])                           # outward normal faces away from I
    N = glsl.evaluate("faceforward", N=N_out, I=I, Nref=N_out)
    np.testing.assert_array_equal(N, -N_out)
    t = glsl.evaluate("refract", I=I, N=N, eta=1.5)
    assert math.degrees(math.asin(t[0])) == pytest.approx(math.degrees(math.asin(1.5 * math.sin(theta))), abs=1e-3)
    tir = glsl.evaluate("refract", I=np.array([math.sin(0.8), math.cos(0.8), 0.0]), N=N, eta=1.5)
    np.testing.assert_array_equal(tir, 0.0)                     # 45.8 deg > 41.8 deg: TIR


# ----------------------------------------------------------------------------- image level

def test_camera_inside_sphere_sees_tir_ring(gl):
    W = H = 96
    env = direction_env()
    cam = glfx.Camera(eye=(0.0, 0.0, 0.9), target=(0.0, 0.0, -1.0), fov_y=120.0)
    scene = glfx.Scene(camera=cam, environment=env,
                       objects=[glfx.Object(meshes.sphere(1.0, subdivisions=5), glfx.Glass(ior=1.5))])
    img = glfx.render(scene, W, H, envmap_size=256)
    expected = sphere_shader_twin(cam, W, H, env, 1.5)
    d = cam.rays(W, H)
    o = np.asarray(cam.eye)
    b = d @ o
    P = o + (-b + np.sqrt(b * b - (o @ o - 1.0)))[..., None] * d
    ci = np.sum(P * d, -1)                                      # N = -P faces the ray from inside
    k = 1.0 - 1.5 ** 2 * (1.0 - ci ** 2)
    tir, clear = k < 0.0, np.abs(k) > 0.05
    centre = (np.hypot(*np.meshgrid(np.arange(W) - W / 2 + 0.5, np.arange(H) - H / 2 + 0.5)) < W / 4)
    assert not tir[centre].any() and tir[0].all() and tir[:, 0].all(), "TIR is a ring around the centre"
    err = np.abs(img - expected).max(-1)
    assert err[clear].max() < 6e-3
    assert np.median(err) < 5e-4
    mirror = envmap.latlong_bilinear(env.data, optics.reflect(d, -P))
    assert np.abs(img - mirror).max(-1)[tir & clear].max() < 6e-3, "inside the ring R = 1: the mirror image"


def test_prism_tir_from_inside_is_exact_mirror_and_finite(gl):
    W = H = 96
    env = direction_env()
    prism = meshes.prism(45.0, size=1.0, height=1.0)
    xz = np.unique(prism.vertices[:, [0, 2]], axis=0).mean(0)
    eye = np.array([xz[0], 0.0, xz[1]])                          # the centroid of the cross-section
    cam = glfx.Camera(eye=tuple(eye), target=tuple(eye + [0.0, 0.0, -1.0]), fov_y=60.0)
    scene = glfx.Scene(camera=cam, environment=env, objects=[glfx.Object(prism, glfx.Glass(ior=1.5))])
    img = glfx.render(scene, W, H, envmap_size=256)             # raises on any NaN pixel
    d = cam.rays(W, H).reshape(-1, 3)
    hit, tri, _ = first_hits(prism, np.broadcast_to(eye, d.shape), d)
    assert hit.all()
    N = -prism.face_normals[tri]                                # from inside: the flipped face normal
    ci = -np.sum(N * d, -1)
    R = optics.fresnel_exact(ci, 1.5, 1.0)
    t = optics.refract(d, N, 1.5)
    tir = ~np.any(t != 0, -1)
    refl = envmap.latlong_bilinear(env.data, optics.reflect(d, N))
    trans = envmap.latlong_bilinear(env.data, np.where(tir[:, None], d, t))
    expected = (R[:, None] * refl + (1 - R[:, None]) * trans).reshape(H, W, 3)
    k = (1.0 - 1.5 ** 2 * (1.0 - ci ** 2)).reshape(H, W)
    clear = np.abs(k) > 0.04                                    # mip blur where t turns grazing
    tir = tir.reshape(H, W)
    assert 0.3 < tir.mean() < 0.9, "the view holds both TIR and refraction"
    err = np.abs(img - expected).max(-1)
    assert err[tir].max() < 1e-5, "TIR on the hypotenuse: exactly the reflection, weight 1"
    assert err[clear].max() < 1e-3


@pytest.mark.parametrize("fresnel", ["exact", "schlick"])
def test_prism_scene_all_options_finite(gl, fresnel):
    scene = glfx.Scene(camera=glfx.Camera(eye=(1.6, 0.9, 2.6), fov_y=38.0),
                       objects=[glfx.Object(meshes.prism(45.0, size=1.2, height=1.2), glfx.Glass(ior="sf11"))])
    for shading in ("fragment", "vertex"):
        for disp in ("none", "rgb", "spectral"):
            img = glfx.render(scene, 48, 48, fresnel=fresnel, shading=shading, dispersion=disp, wavelengths=8)
            assert np.isfinite(img).all() and img.min() >= 0.0 and img.max() > 0.1


def test_ior_one_vanishes(gl):
    W = H = 96
    cam = glfx.Camera(eye=(0.0, 0.3, 4.0), fov_y=40.0)
    env = glfx.Environment.procedural("studio")
    empty = glfx.Scene(camera=cam, environment=env)
    ghost = glfx.Scene(camera=cam, environment=env,
                       objects=[glfx.Object(meshes.sphere(1.0, subdivisions=4), glfx.Glass(ior=1.0))])
    for envmap in ("procedural", "latlong"):
        a = glfx.render(empty, W, H, envmap=envmap)
        for fresnel in ("exact", "schlick"):
            b = glfx.render(ghost, W, H, envmap=envmap, fresnel=fresnel)
            assert (np.abs(a - b) / np.maximum(a, 1e-2)).max() < 1e-4, (envmap, fresnel)
        # per vertex the view vector itself is interpolated: measured max 0.013, mean 8e-5 (latlong)
        v = glfx.render(ghost, W, H, envmap=envmap, shading="vertex")
        assert np.abs(a - v).mean() < 2e-4 and metrics.ssim(a, v) > 0.999


def test_single_interface_render_matches_float64_twin(gl):
    W = H = 96
    cam = glfx.Camera(eye=(0.0, 0.0, 4.0), fov_y=40.0)
    env = glfx.Environment.procedural("studio")
    scene = glfx.Scene(camera=cam, environment=env,
                       objects=[glfx.Object(meshes.sphere(1.0, subdivisions=5), glfx.Glass(ior=1.5))])
    img = glfx.render(scene, W, H, envmap="procedural")
    twin = sphere_shader_twin(cam, W, H, env, 1.5)
    d = cam.rays(W, H)
    b = d @ np.asarray(cam.eye)
    disc = b * b - (16.0 - 1.0)
    P = cam.eye + (-b - np.sqrt(np.maximum(disc, 0)))[..., None] * d
    away_from_rim = (disc > 0) & (-np.sum(P * d, -1) > 0.3)
    # tessellation (icosphere, 5 subdivisions) is the floor: measured RMSE 2e-3 there
    assert np.sqrt(np.mean((img - twin)[away_from_rim] ** 2)) < 3e-3
    assert np.abs(img - twin)[disc < -0.5].max() < 1e-4, "outside the sphere: the environment itself"


def test_vertex_and_fragment_shading_agree_up_to_interpolation(gl):
    """SSIM bound measured at 128 x 128, studio environment: 0.9992 (procedural), 0.9978 (lat-long)
    for 4 subdivisions; per-vertex error falls with tessellation (RMSE 0.051, 0.0026, 0.0008 for
    3, 4, 5 subdivisions, procedural)."""
    cam = glfx.Camera(eye=(0.0, 0.0, 4.0), fov_y=40.0)
    rmse = []
    for sub in (3, 4, 5):
        scene = glfx.Scene(camera=cam, objects=[glfx.Object(meshes.sphere(1.0, subdivisions=sub), glfx.Glass(ior=1.5))])
        a = glfx.render(scene, 96, 96, envmap="procedural")
        b = glfx.render(scene, 96, 96, envmap="procedural", shading="vertex")
        rmse.append(metrics.rmse(a, b))
        if sub == 4:
            assert metrics.ssim(a, b) > 0.998
            lat_a = glfx.render(scene, 96, 96)
            lat_b = glfx.render(scene, 96, 96, shading="vertex")
            assert metrics.ssim(lat_a, lat_b) > 0.99
    assert rmse[0] > rmse[1] > rmse[2], f"per-vertex error must fall with tessellation: {rmse}"


# ----------------------------------------------------------------------------- the medium around an object

def _nested(inner_ior=1.333, inside=True, outer=None):
    outer_obj = glfx.Object(meshes.box(1.6), outer or glfx.Glass(ior=1.333), name="water cube")
    inner = glfx.Object(meshes.sphere(0.45, 3), glfx.Glass(ior=inner_ior), name="ball",
                        inside=outer_obj if inside else None)
    return glfx.Scene(camera=glfx.Camera(eye=(0.3, 0.5, 4.0), fov_y=35.0), objects=[outer_obj, inner])


def test_object_inside_is_validated():
    water = glfx.Object(meshes.box(1.6), glfx.Glass(ior=1.333))
    ball = glfx.Object(meshes.sphere(0.45, 2), glfx.Glass(), inside=water)
    with pytest.raises(TypeError, match="inside"):
        glfx.Object(meshes.sphere(0.45, 2), glfx.Glass(), inside="water")
    with pytest.raises(ValueError, match="not in this scene"):
        glfx.Scene(objects=[ball])
    wall = glfx.Object(meshes.box(1.6), glfx.Diffuse())
    with pytest.raises(ValueError, match="transmissive"):
        glfx.Scene(objects=[wall, glfx.Object(meshes.sphere(0.45, 2), glfx.Glass(), inside=wall)])
    far = glfx.Object(meshes.sphere(0.45, 2), glfx.Glass(), glfx.scenes.translate(3.0, 0, 0), inside=water)
    with pytest.raises(ValueError, match="containment"):
        glfx.Scene(objects=[water, far])
    a = glfx.Object(meshes.box(1.0), glfx.Glass())
    b = glfx.Object(meshes.box(1.0), glfx.Glass(), inside=a)
    a.inside = b                                  # set after the fact: the scene finds the cycle
    with pytest.raises(ValueError, match="cycle"):
        glfx.Scene(objects=[a, b])
    s = glfx.Scene(objects=[water, ball])
    assert (s.container(0), s.container(1)) == (None, 0)
    assert (s.outside_ior(0), s.outside_ior(1)) == (1.0, pytest.approx(1.333))


def test_outside_index_reaches_the_surface_pass():
    p = glfx.plan(_nested(inner_ior=1.5))
    u = {q.object: q.params["u_ior_outside"] for q in p.find("surface")}
    assert u == {0: 1.0, 1: pytest.approx(1.333)}


def test_tracer_refracts_with_the_index_around_the_object(gl):
    """An index-matched ball inside the water vanishes in the traced render (n1 = n2 at its
    surface); a ball of another index refracts visibly. The tracer keeps a set of media per ray
    (nested dielectrics, tests/test_nested_media.py), so the water around the ball is found along
    the ray whether or not ``inside`` is declared: ``inside`` ranks the media where they overlap
    (the ball, inside the water, wins). (Before the medium stack an undeclared ball was taken to
    be in air even where it lies within the water, and refracted visibly.)"""
    opts = dict(refraction="traced", trace_depth=16, envmap="procedural", dynamic_cube="off")
    cube_only = glfx.Scene(camera=_nested().camera, objects=[_nested().objects[0]])
    alone = glfx.render(cube_only, 48, 48, **opts)
    matched = glfx.render(_nested(inside=True), 48, 48, **opts)
    undeclared = glfx.render(_nested(inside=False), 48, 48, **opts)
    glass_ball = glfx.render(_nested(inner_ior=1.5, inside=True), 48, 48, **opts)
    assert metrics.rmse(matched, alone) < 0.02 * float(np.mean(alone))
    assert metrics.rmse(undeclared, alone) < 0.02 * float(np.mean(alone))
    assert metrics.rmse(glass_ball, alone) > 10 * metrics.rmse(matched, alone)
