"""Interactive views: turn a knob in the lecture and see the physics change.

``glfx.live(scene, **options)`` returns a notebook widget (:class:`glfx.live.widget.LiveView`)
streaming frames from the headless renderer, with controls generated from the planner's
options and the scene's materials, a readout of the plan, the frame time and the error
against a reference rung, and a split view of two rungs. ``glfx view SCENE --window``
(:mod:`glfx.live.window`) is the same for the lecture room's projector, in a desktop window.

The engine (:class:`glfx.live.session.LiveSession`) needs no browser; the widget needs
``ipywidgets`` and, for mouse interaction, ``anywidget`` (``pip install 'glfx[lab]'``).
"""
from __future__ import annotations

import sys
import types

from .session import LiveFrame, LiveSession

__all__ = ["live", "LiveSession", "LiveFrame"]


def live(scene, *, width=512, height=512, compare=None, reference=None, split="divider", budget_ms=20.0,
         exposure=0.0, controls=None, transport="auto", **options):
    """An interactive view of ``scene`` for a notebook (CONVENTIONS.md, "The public surface").

    Parameters
    ----------
    scene : glfx.Scene or glfx.caustics.WaterCaustics
        What to show. Its materials get controls; the view edits ``view.scene`` in place.
    width, height : int, default 512
        Full-quality frame size in pixels, [16, 4096].
    compare : dict, optional
        Options of a second rung shown in a split view with the same camera, e.g.
        ``{"refraction": "traced"}``. The view's own "compare" controls change it.
    reference : dict, optional
        Options of the rung the error readout (SSIM, relative RMSE) is measured against;
        default: ``compare``.
    split : {"divider", "side"}, default "divider"
        A draggable divider over one image, or the two panes side by side.
    budget_ms : float, default 20
        While a knob or the camera moves, frames render at the resolution whose measured cost
        fits this budget; full resolution follows when the motion stops. 20 ms leaves room in a
        50 ms frame (20 frames a second) for the browser's round trip, about 25 ms here (a
        slider sends its next value only once the kernel is idle again).
    exposure : float, default 0
        Stops before the tone map (display only).
    controls : iterable of str, optional
        Show only these controls (option names such as ``"refraction"``, material parameter
        labels such as ``"ior"``); default: all.
    transport : {"auto", "anywidget", "image"}, default "auto"
        ``"image"`` forces the plain ``ipywidgets.Image`` fallback (no mouse; camera sliders).
    **options
        Render options of the main rung (``refraction="single"``, ``fresnel="schlick"``, ...).

    Returns
    -------
    glfx.live.widget.LiveView
        ``view.options`` (a dict: assigning to it re-renders), ``view.scene`` and ``view.frame``
        (the last frame displayed, (H, W, 3) float32 linear).
    """
    try:
        from .widget import LiveView
    except ImportError as e:  # pragma: no cover - ipywidgets is missing
        raise ImportError(f"glfx.live needs ipywidgets ({e}); install the notebook extra: pip install 'glfx[lab]'") \
            from None
    return LiveView(scene, width=width, height=height, compare=compare, reference=reference, split=split,
                    budget_ms=budget_ms, exposure=exposure, controls=controls, transport=transport, **options)


class _CallableModule(types.ModuleType):
    """``glfx.live`` is this package and the function at once: ``glfx.live(scene)`` calls
    :func:`live`, ``glfx.live.LiveSession`` is the engine."""

    def __call__(self, *args, **kwargs):
        return live(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
