"""A debug G-buffer: linear eye depth, world normals and world positions of a scene's meshes.

Not part of a render's plan: :func:`render_gbuffer` runs a plan of one ``gbuffer`` pass through
:meth:`glfx.renderer.Renderer.run`, which draws every object's front-most surface with the same
vertex stage, camera and mesh buffers as the surface pass, so the buffers show exactly what the
rasteriser covers. Tests hold it against pyrender's depth (tests/test_pyrender_crosscheck.py)
and against the camera rays of CONVENTIONS.md (tests/test_camera.py).
"""
from __future__ import annotations

import numpy as np

from ..planner import Pass, Plan
from ..renderer import default_renderer, executor

OUTPUTS = ("gbuffer-normal-depth", "gbuffer-position")


def render_gbuffer(scene, width: int = 256, height: int = 256, *, ctx=None) -> dict:
    """Rasterise ``scene``'s objects into depth, normal and position buffers.

    Parameters
    ----------
    scene : Scene
    width, height : int, default 256
        Pixels, > 0 and within the GL maximum.
    ctx : moderngl.Context, optional
        Defaults to glfx's context.

    Returns
    -------
    dict
        ``depth`` (H, W) float32: linear eye depth in world units (distance along the camera's
        forward axis), 0 where no object covers the pixel centre (pyrender's convention);
        ``normal`` (H, W, 3) float32: unit world-space shading normal (interpolated vertex
        normals, as the surface pass sees them), 0 where uncovered;
        ``position`` (H, W, 3) float32: world position, 0 where uncovered;
        ``mask`` (H, W) bool: covered pixels. Row 0 is the top of the image.
    """
    p = Pass("gbuffer", "gbuffer", "every object's front-most surface: eye depth, world normal and position",
             writes=OUTPUTS)
    out = default_renderer(ctx).run(Plan([p], {}, scene), width, height, read=OUTPUTS)
    a, pos = out["gbuffer-normal-depth"], out["gbuffer-position"]
    mask = pos[..., 3] > 0.5
    return {"depth": np.where(mask, a[..., 3], 0.0).astype(np.float32),
            "normal": np.where(mask[..., None], a[..., :3], 0.0).astype(np.float32),
            "position": np.where(mask[..., None], pos[..., :3], 0.0).astype(np.float32),
            "mask": mask}


@executor("gbuffer")
def run_gbuffer(frame, p):
    """Draw every object with programs/gbuffer.frag into two RGBA32F targets sharing one depth."""
    c, width, height = frame.ctx, frame.width, frame.height
    nd = frame.target("gbuffer-normal-depth")
    pos = frame.cache.get(("target", frame.prefix + "gbuffer-position", width, height),
                          lambda: c.texture((width, height), 4, dtype="f4"))
    fbo = frame.cache.get(("gbuffer-fbo", width, height, id(nd["tex"]), id(pos)),
                          lambda: c.framebuffer([nd["tex"], pos], nd["depth"]))
    fbo.use()
    c.viewport = (0, 0, width, height)
    fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    c.enable(c.DEPTH_TEST)
    c.disable(c.CULL_FACE | c.BLEND)
    prog = frame.program("programs/surface.vert", "programs/gbuffer.frag")
    for i, obj in enumerate(frame.scene.objects):
        nm = np.linalg.inv(obj.transform[:3, :3]).T
        frame.set_uniforms(prog, u_model=obj.transform, u_normal_matrix=nm)
        frame.mesh(i).vao(c, prog).render(c.TRIANGLES)
    c.disable(c.DEPTH_TEST)
    frame.res["gbuffer-normal-depth"], frame.res["gbuffer-position"] = nd, pos
