"""Nested and touching media in the traced mode (issue 13 item 1; CONVENTIONS.md ``Object(..., inside=)``).

The traced mode and its float64 twin ``glfx.reference.trace_media`` keep a set of media per ray
(nested dielectrics by priority, Schmidt & Budge 2002), held here to the exact float64 ray cast
through concentric spheres (``glfx.reference.concentric_spheres``: quadratic hit distances,
Snell and Fresnel at each interface with the two layers' indices, Beer-Lambert per layer).
Tolerances were measured on llvmpipe and are written next to the value measured.
"""
import numpy as np
import pytest
import trimesh

import glfx
from glfx import envmap, meshes, metrics
from glfx.reference import camera_rays, concentric_spheres, glass_sphere, trace_media, trace_scene

SIZE = 48
EYE = (0.0, 0.0, 4.0)
OPTS = dict(refraction="traced", envmap="procedural", dynamic_cube="off")


def _rays(size=SIZE, fov=32.0):
    return np.asarray(EYE, float), camera_rays(EYE, (0, 0, 0), (0, 1, 0), fov, size, size)


def _scene(objects, env="studio", fov=32.0):
    return glfx.Scene(camera=glfx.Camera(eye=EYE, fov_y=fov), environment=glfx.Environment.procedural(env),
                      objects=objects)


def _nested(outer_glass, inner_glass, r_inner=0.5):
    outer = glfx.Object(meshes.sphere(1.0, 4), outer_glass, name="outer")
    inner = glfx.Object(meshes.sphere(r_inner, 4), inner_glass, inside=outer, name="inner")
    return _scene([outer, inner])


def _shell(r_outer, r_inner):
    """A closed glass shell: an outer sphere and an inward-facing inner one (a cavity)."""
    cavity = meshes.sphere(r_inner, 4)
    cavity.invert()
    return trimesh.util.concatenate([meshes.sphere(r_outer, 4), cavity])


GLASS = glfx.Glass(1.5, absorption_color=(0.9, 0.7, 0.5), absorption_depth=1.0)
WATER = glfx.Glass(1.333, absorption_color=(0.4, 0.6, 0.9), absorption_depth=1.0)


# ----------------------------------------------------------------------------- float64 oracles

def test_concentric_oracle_of_one_layer_is_the_glass_sphere():
    eye, d = _rays(24)
    sigma = GLASS.sigma()
    a = concentric_spheres(eye, d, envmap.env_studio, [1.0], [1.5], [sigma], max_depth=40, min_weight=1e-9)
    b = glass_sphere(eye, d, envmap.env_studio, ior=1.5, sigma=sigma, tol=1e-9)
    assert np.abs(a - b).max() < 1e-6                       # measured 3e-9 (series remainder)
    # an interface of equal indices vanishes; an inner layer of air is a bubble
    same = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.5], [1.5, 1.5], [sigma, sigma], max_depth=40,
                              min_weight=1e-9)
    assert np.abs(same - b).max() < 1e-6
    bubble = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.5], [1.5, 1.0], [sigma, (0, 0, 0)])
    assert np.abs(bubble - b).max() > 0.05


def test_trace_media_matches_concentric_spheres():
    """The float64 mesh tracer against the analytic cast: tessellation is the only difference."""
    eye, d = _rays(12)
    scene = _nested(GLASS, WATER)
    got = trace_scene(scene, eye, d, envmap.env_studio, normals="smooth", min_weight=1e-4)
    ref = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.5], [1.5, 1.333], [GLASS.sigma(), WATER.sigma()])
    err = np.abs(got - ref).max(-1)
    assert np.median(err) < 1e-3 and np.percentile(err, 90) < 0.02   # measured 3e-4, 8e-3 (tessellation)
    # and each medium absorbs with its own sigma: swapping them changes the picture
    swapped = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.5], [1.5, 1.333], [WATER.sigma(), GLASS.sigma()])
    assert np.abs(swapped - ref).max(-1).mean() > 5 * err.mean()


def test_trace_media_rejects_bad_nesting():
    with pytest.raises(ValueError, match="cycle"):
        trace_media([meshes.sphere(1.0, 1)] * 2, [1.5, 1.3], [EYE], [[0, 0, -1.0]], envmap.env_studio,
                    inside=[1, 0])
    with pytest.raises(ValueError, match="one ior"):
        trace_media([meshes.sphere(1.0, 1)], [1.5, 1.3], [EYE], [[0, 0, -1.0]], envmap.env_studio)


# ----------------------------------------------------------------------------- the traced mode

@pytest.fixture(scope="module")
def rays():
    return _rays()


def test_sphere_in_sphere_matches_the_analytic_cast(gl, rays):
    eye, d = rays
    img = glfx.render(_nested(GLASS, WATER), SIZE, SIZE, **OPTS)
    ref = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.5], [1.5, 1.333], [GLASS.sigma(), WATER.sigma()])
    err = np.abs(img - ref).max(-1)
    assert metrics.ssim(img, ref) > 0.99                  # measured 0.9961
    assert np.median(err) < 2e-3 and np.percentile(err, 95) < 0.03   # measured 3.7e-4, 0.013 (tessellation)
    assert abs(img.mean() / ref.mean() - 1.0) < 5e-3      # measured 1.2e-4
    # the float64 twin on the same meshes (its vertex normals are trimesh's, not the drawn mesh's)
    twin = trace_scene(_nested(GLASS, WATER), eye, d[1::4, 1::4], envmap.env_studio, normals="smooth",
                       min_weight=1e-4)                   # the GPU's TRACE_MIN_WEIGHT; every 4th pixel
    terr = np.abs(img[1::4, 1::4] - twin).max(-1)
    assert metrics.ssim(img[1::4, 1::4], twin) > 0.995    # measured 0.9986
    assert np.median(terr) < 5e-4 and np.percentile(terr, 90) < 5e-3   # measured 1.1e-4, 1.7e-3
    # the inner medium is seen: without it the picture differs by far more than the error
    alone = glfx.render(_scene([glfx.Object(meshes.sphere(1.0, 4), GLASS)]), SIZE, SIZE, **OPTS)
    assert np.abs(alone - ref).max(-1).mean() > 3 * err.mean()


def test_index_matched_sphere_inside_vanishes(gl):
    """eta = 1: a glass sphere inside a glass sphere of the same index and absorption is one sphere."""
    one = glfx.render(_scene([glfx.Object(meshes.sphere(1.0, 4), GLASS)]), SIZE, SIZE, trace_depth=8, **OPTS)
    two = glfx.render(_nested(GLASS, GLASS), SIZE, SIZE, trace_depth=8, **OPTS)    # (auto would give 16)
    assert np.abs(two - one).max() < 1e-4                 # measured 2e-6 (spawn offsets)


def test_air_bubble_in_glass(gl, rays):
    eye, d = rays
    air = glfx.Glass(1.0)
    img = glfx.render(_nested(GLASS, air, r_inner=0.45), SIZE, SIZE, **OPTS)
    ref = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.45], [1.5, 1.0], [GLASS.sigma(), (0, 0, 0)])
    solid = concentric_spheres(eye, d, envmap.env_studio, [1.0], [1.5], [GLASS.sigma()])
    err = np.abs(img - ref).max(-1)
    assert metrics.ssim(img, ref) > 0.99                  # measured 0.9941
    assert np.median(err) < 2e-3                          # measured 2.7e-4
    assert np.abs(solid - ref).max(-1).mean() > 3 * err.mean()    # the bubble is seen


def test_liquid_touching_glass_with_the_overlap_trick(gl, rays):
    """A glass shell (r 1 .. 0.7) filled with water modelled 1 % larger than the cavity: the water,
    inside the glass, outranks it in the overlap, so the interface is 1.5 -> 1.333 (no air crack)."""
    eye, d = rays
    shell = glfx.Object(_shell(1.0, 0.7), GLASS, name="glass")
    water = glfx.Object(meshes.sphere(0.707, 4), WATER, inside=shell, name="water")
    img = glfx.render(_scene([shell, water]), SIZE, SIZE, trace_depth=12, **OPTS)
    ref = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.707], [1.5, 1.333], [GLASS.sigma(), WATER.sigma()],
                             max_depth=12)
    err = np.abs(img - ref).max(-1)
    assert metrics.ssim(img, ref) > 0.99                  # measured 0.9933
    assert np.median(err) < 2e-3                          # measured 3.3e-4
    # without the water the cavity is air: a visibly different (and wrong) glass of water
    empty = glfx.render(_scene([glfx.Object(_shell(1.0, 0.7), GLASS)]), SIZE, SIZE, trace_depth=12, **OPTS)
    assert np.abs(empty - ref).max(-1).mean() > 3 * err.mean()
    # the crack the trick avoids: water exactly on the cavity is missed after the glass's spawn
    # offset, so the ray crosses a film of air (SSIM 0.23: speckled)
    coincident = glfx.Object(meshes.sphere(0.7, 4), WATER, inside=shell)
    cracked = glfx.render(_scene([shell, coincident]), SIZE, SIZE, trace_depth=12, **OPTS)
    exact = concentric_spheres(eye, d, envmap.env_studio, [1.0, 0.7], [1.5, 1.333], [GLASS.sigma(), WATER.sigma()],
                               max_depth=12)
    assert metrics.ssim(cracked, exact) < 0.8


def test_white_furnace_with_nested_media(gl):
    clear, water = glfx.Glass(1.5), glfx.Glass(1.333)
    shell = glfx.Object(_shell(1.0, 0.7), clear)
    inner = glfx.Object(meshes.sphere(0.707, 4), water, inside=shell)
    bubble = glfx.Object(meshes.sphere(0.25, 3), glfx.Glass(1.0), inside=inner)
    objects = [shell, inner, bubble]
    white = glfx.render(_scene(objects, "white"), SIZE, SIZE, **OPTS)
    assert np.abs(white - 1.0).max() < 2e-3               # measured 3.0e-7
    studio = glfx.render(_scene(objects), SIZE, SIZE, **OPTS)
    background = glfx.render(_scene([]), SIZE, SIZE, **OPTS)
    assert (np.abs(studio - background).max(-1) > 0.02).mean() > 0.3   # the objects are drawn (measured 0.64)


# ----------------------------------------------------------------------------- the depth from the scene

def test_trace_depth_auto_follows_the_scene():
    one = _scene([glfx.Object(meshes.sphere(1.0, 2), GLASS)])
    two = _nested(GLASS, WATER)
    mirror = glfx.Object(meshes.box(0.5), glfx.Mirror(), transform=glfx.scenes.translate(3.0, 0, 0))
    three = _scene(two.objects + [mirror])

    def depth(scene, **kw):
        p = glfx.plan(scene, refraction="traced", **kw)
        return p.find("surface")[0].defines["TRACE_DEPTH"], p.explain()
    assert depth(one)[0] == 8 and "trace_depth auto = 8: 1 glass object(s)" in depth(one)[1]
    assert depth(two)[0] == 16 and depth(three)[0] == 18
    assert depth(two, trace_depth=5)[0] == 5 and "trace_depth = 5" in depth(two, trace_depth=5)[1]
    assert depth(two, trace_depth="auto")[0] == 16
    with pytest.raises(ValueError, match="trace_depth"):
        glfx.plan(two, refraction="traced", trace_depth="deep")
