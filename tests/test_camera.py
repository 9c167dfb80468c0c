"""The rasteriser agrees with the camera rays of CONVENTIONS.md (glfx.reference.camera_rays).

Three views of the same convention: the environment seen through each pixel (a direction-
encoding lat-long map), the world position the rasteriser writes at each pixel centre (it must
lie on that pixel's ray), and a sphere's silhouette against analytic ray-sphere intersection.
"""
import math

import numpy as np
import pytest

import glfx
from glfx.passes.gbuffer import render_gbuffer
from glfx.reference import camera_rays

CAMERAS = [  # eye, target, up, fov_y, width, height
    ((0.0, 0.0, 4.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 40.0, 64, 64),
    ((2.5, 1.5, 2.0), (0.1, -0.2, 0.0), (0.0, 1.0, 0.0), 55.0, 96, 48),
    ((-1.0, 3.0, -2.5), (0.0, 0.0, 0.3), (0.3, 0.2, 1.0), 30.0, 40, 80),
]


def direction_map(h):
    """Lat-long (h, 2h) map whose texel centres store (direction + 1) / 2."""
    w = 2 * h
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    phi, theta = 2 * np.pi * (u[None] - 0.5), np.pi * v[:, None]
    d = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta) * np.ones_like(phi), -np.sin(theta) * np.cos(phi)], -1)
    return ((d + 1) / 2).astype(np.float32)


def pixel_angle_deg(fov_y, height):
    return fov_y / height


@pytest.mark.parametrize("eye,target,up,fov,w,h", CAMERAS)
def test_background_follows_the_camera_rays(gl, eye, target, up, fov, w, h):
    env = glfx.Environment.latlong(direction_map(512))
    scene = glfx.Scene(camera=glfx.Camera(eye=eye, target=target, up=up, fov_y=fov), environment=env)
    img = glfx.render(scene, w, h)
    got = img.astype(np.float64) * 2 - 1
    got /= np.linalg.norm(got, axis=-1, keepdims=True)
    want = camera_rays(eye, target, up, fov, w, h)
    ang = np.degrees(np.arccos(np.clip(np.sum(got * want, -1), -1, 1)))
    texel = 180.0 / 512
    # bilinear interpolation of a smooth direction map is exact to well under a texel (measured:
    # 0.003 deg at most); a half-pixel offset of the rasteriser would show as 0.2-0.6 deg
    assert np.percentile(ang, 99) < 0.25 * texel, np.percentile(ang, 99)
    assert ang.max() < 0.1 * pixel_angle_deg(fov, h), ang.max()


@pytest.mark.parametrize("eye,target,up,fov,w,h", CAMERAS)
def test_rasterised_positions_lie_on_the_pixel_rays(gl, eye, target, up, fov, w, h):
    sphere = glfx.meshes.sphere(1.0, 3)
    box = glfx.meshes.box((3.0, 0.4, 3.0))
    t = np.eye(4)
    t[:3, 3] = (0.0, -1.2, 0.0)
    scene = glfx.Scene(camera=glfx.Camera(eye=eye, target=target, up=up, fov_y=fov),
                       objects=[glfx.Object(sphere, glfx.Glass()), glfx.Object(box, glfx.Diffuse(), t)])
    g = render_gbuffer(scene, w, h)
    m = g["mask"]
    assert m.sum() > 0.1 * w * h
    d = g["position"].astype(np.float64) - np.asarray(eye)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    want = camera_rays(eye, target, up, fov, w, h)
    ang = np.degrees(np.arccos(np.clip(np.sum(d * want, -1), -1, 1)))[m]
    # the fragment at a pixel centre lies on that pixel's ray: float32 error only (measured 1e-4 px)
    assert ang.max() < 0.01 * pixel_angle_deg(fov, h), ang.max() / pixel_angle_deg(fov, h)
    # and the depth buffer holds the distance along the forward axis
    f = np.asarray(target, float) - eye
    f /= np.linalg.norm(f)
    along = (g["position"].astype(np.float64) - eye) @ f
    np.testing.assert_allclose(g["depth"][m], along[m], rtol=1e-5, atol=1e-5)


def corner_rays(eye, target, up, fov, w, h):
    """Rays through the pixel corners, (h + 1, w + 1, 3)."""
    r, u, f = glfx.reference.camera_basis(eye, target, up)
    th = math.tan(math.radians(fov) / 2)
    j, i = np.meshgrid(np.arange(w + 1), np.arange(h + 1))
    x = (2 * j / w - 1) * (w / h) * th
    y = (1 - 2 * i / h) * th
    d = x[..., None] * r + y[..., None] * u + f
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def hits_sphere(eye, dirs, centre, radius):
    oc = np.asarray(eye, float) - centre
    b = dirs @ oc
    disc = b * b - (oc @ oc - radius * radius)
    return (disc >= 0) & (-b + np.sqrt(np.maximum(disc, 0)) > 0)


@pytest.mark.parametrize("eye,target,up,fov,w,h", CAMERAS)
def test_sphere_silhouette_matches_ray_sphere_intersection(gl, eye, target, up, fov, w, h):
    centre, radius = np.array([0.2, 0.1, -0.1]), 0.9
    t = np.eye(4)
    t[:3, :3] *= radius
    t[:3, 3] = centre
    scene = glfx.Scene(camera=glfx.Camera(eye=eye, target=target, up=up, fov_y=fov),
                       objects=[glfx.Object(glfx.meshes.sphere(1.0, 5), glfx.Glass(), t)])
    got = render_gbuffer(scene, w, h)["mask"]
    want = hits_sphere(eye, camera_rays(eye, target, up, fov, w, h), centre, radius)
    c = hits_sphere(eye, corner_rays(eye, target, up, fov, w, h), centre, radius)
    corners = np.stack([c[:-1, :-1], c[:-1, 1:], c[1:, :-1], c[1:, 1:]], -1)
    edge = ~(np.all(corners == want[..., None], -1))      # the silhouette crosses this pixel
    assert want.sum() > 50
    wrong = got != want
    assert not np.any(wrong & ~edge), f"{int((wrong & ~edge).sum())} interior pixels disagree"
    # on the silhouette itself the inscribed icosphere may lose a pixel, but not many
    assert wrong.sum() <= 0.1 * edge.sum()
