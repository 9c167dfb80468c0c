"""Layout checks of a matplotlib figure: text that overlaps other text, panels nobody labelled,
colour scales without a colour bar, and legends drawn over the data.

The tour runs :func:`problems` on every matplotlib figure before it saves it, and counts a bare
image (an array, not a Figure) as a problem of its own (``tests/test_tour.py`` requires none), so
a figure cannot ship with tick labels running into each other, a panel that says nothing about
what it shows, a colour scale nobody can read, or a legend hiding a curve.
"""
from __future__ import annotations

import itertools

#: Pixels two text boxes may share before they count as overlapping (antialiased glyph edges).
SLACK = 1.0


def _visible(t) -> bool:
    return t.get_visible() and bool(t.get_text().strip()) and t.get_alpha() != 0


def _tick_labels(axis):
    lo, hi = sorted(axis.get_view_interval())
    span = (hi - lo) or 1.0
    out = []
    for tick in axis.get_major_ticks() + axis.get_minor_ticks():
        loc = tick.get_loc()
        if loc is None or not lo - 1e-9 * span <= loc <= hi + 1e-9 * span:
            continue
        out += [lab for lab in (tick.label1, tick.label2) if tick.get_visible() and _visible(lab)]
    return out


def texts(fig):
    """``[(where, Text)]``: every visible, non-empty text of ``fig`` (titles, axis labels, tick
    labels inside the view, legends, annotations, figure texts)."""
    out = [("figure", t) for t in fig.texts if _visible(t)]
    if fig._suptitle is not None and _visible(fig._suptitle) and fig._suptitle not in fig.texts:
        out.append(("suptitle", fig._suptitle))
    for leg in fig.legends:
        if leg.get_visible():
            out += [("figure legend", t) for t in leg.get_texts() if _visible(t)]
    for i, ax in enumerate(fig.axes):
        if not ax.get_visible():
            continue
        name = f"axes {i}" + (f" ({ax.get_title()!r})" if ax.get_title() else "")
        for t in (ax.title, ax._left_title, ax._right_title):
            if _visible(t):
                out.append((f"{name} title", t))
        if ax.axison:
            for axis, which in ((ax.xaxis, "x"), (ax.yaxis, "y")):
                if _visible(axis.label):
                    out.append((f"{name} {which}label", axis.label))
                out += [(f"{name} {which} tick", t) for t in _tick_labels(axis)]
        out += [(f"{name} text", t) for t in ax.texts if _visible(t)]
        leg = ax.get_legend()
        if leg is not None and leg.get_visible():
            out += [(f"{name} legend", t) for t in leg.get_texts() if _visible(t)]
    return out


def overlaps(fig) -> list:
    """``["a" overlaps "b", ...]``: pairs of text boxes that overlap by more than :data:`SLACK` px."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [(w, t, t.get_window_extent(renderer)) for w, t in texts(fig)]
    found = []
    for (wa, ta, a), (wb, tb, b) in itertools.combinations(boxes, 2):
        dx = min(a.x1, b.x1) - max(a.x0, b.x0)
        dy = min(a.y1, b.y1) - max(a.y0, b.y0)
        if dx > SLACK and dy > SLACK:
            found.append(f"{wa} {ta.get_text()!r} overlaps {wb} {tb.get_text()!r}")
    return found


def unlabelled(fig) -> list:
    """Panels that show something (lines, images, collections) but have no title, no axis label,
    no legend and no text: a reader cannot tell what they are. Colour bars are held to having a
    label (their quantity and units)."""
    found = []
    for i, ax in enumerate(fig.axes):
        if not ax.get_visible():
            continue
        if ax.get_label() == "<colorbar>":
            if not (ax.get_ylabel().strip() or ax.get_xlabel().strip() or ax.get_title().strip()):
                found.append(f"axes {i}: a colour bar without a label")
            continue
        shows = ax.lines or ax.images or ax.collections or ax.patches
        if not shows:
            continue
        said = (ax.get_title().strip() or ax.get_title(loc="left").strip() or ax.get_title(loc="right").strip()
                or (ax.axison and (ax.get_xlabel().strip() or ax.get_ylabel().strip()))
                or ax.get_legend() is not None or any(_visible(t) for t in ax.texts))
        if not said:
            found.append(f"axes {i}: a panel with no title, axis label, legend or text")
    return found


def _scales(fig):
    """``{(cmap name, clim)}`` of every mappable a colour bar was made for."""
    out = set()
    for ax in fig.axes:
        for m in list(ax.images) + list(ax.collections):
            if getattr(m, "colorbar", None) is not None:
                out.add((m.get_cmap().name, tuple(float(v) for v in m.get_clim())))
    return out


def missing_colour_bars(fig) -> list:
    """Colour-mapped images (a 2-D array shown through a colour map) whose scale no colour bar
    of the figure shows: one colour bar serves every image with the same colour map and limits."""
    fig.canvas.draw()                    # autoscaled limits are set when the image is drawn
    bars = _scales(fig)
    found = []
    for i, ax in enumerate(fig.axes):
        if not ax.get_visible() or ax.get_label() == "<colorbar>":
            continue
        for im in ax.images:
            if not im.get_visible() or im.get_array() is None or im.get_array().ndim != 2:
                continue
            key = (im.get_cmap().name, tuple(float(v) for v in im.get_clim()))
            if key not in bars:
                found.append(f"axes {i}: a colour-mapped image ({key[0]}, {key[1][0]:.3g}..{key[1][1]:.3g}) "
                             "without a colour bar")
    return found


#: Pixels a legend box is shrunk by before data under it counts (its antialiased frame).
LEGEND_SLACK = 2.0


def _data_paths(ax):
    """``[(name, Path in display coordinates, points_only)]``: what ``ax`` plots (lines, line and
    scatter collections, filled areas' outlines), clipped to nothing (the caller clips)."""
    from matplotlib.collections import LineCollection, PathCollection, PolyCollection
    out = []
    for ln in ax.lines:
        if not ln.get_visible() or len(ln.get_xydata()) == 0:
            continue
        path = ln.get_transform().transform_path(ln.get_path())
        points_only = ln.get_linestyle() in ("None", "none", "", " ") or ln.get_linewidth() == 0
        out.append((ln.get_label(), path, points_only))
    for c in ax.collections:
        if not c.get_visible():
            continue
        if isinstance(c, PathCollection):            # scatter: markers at offsets
            from matplotlib.path import Path
            pts = c.get_offset_transform().transform(c.get_offsets())
            if len(pts):
                out.append((c.get_label(), Path(pts), True))
        elif isinstance(c, (LineCollection, PolyCollection)):
            t = c.get_transform()
            out += [(c.get_label(), t.transform_path(p), False) for p in c.get_paths()]
    return out


def legends_over_data(fig) -> list:
    """Legends whose box (inside its axes) covers a plotted line, marker, collection or filled
    area's edge of the same axes, in display coordinates: the legend hides the data it explains."""
    from matplotlib.transforms import Bbox
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    found = []
    for i, ax in enumerate(fig.axes):
        leg = ax.get_legend()
        if not ax.get_visible() or leg is None or not leg.get_visible():
            continue
        box = leg.get_window_extent(renderer)
        frame = ax.get_window_extent(renderer)
        x0, y0 = max(box.x0, frame.x0) + LEGEND_SLACK, max(box.y0, frame.y0) + LEGEND_SLACK
        x1, y1 = min(box.x1, frame.x1) - LEGEND_SLACK, min(box.y1, frame.y1) - LEGEND_SLACK
        if x1 <= x0 or y1 <= y0:
            continue                                   # the legend sits outside the axes
        inner = Bbox([[x0, y0], [x1, y1]])
        for name, path, points_only in _data_paths(ax):
            v = path.vertices
            inside = ((v[:, 0] > x0) & (v[:, 0] < x1) & (v[:, 1] > y0) & (v[:, 1] < y1)).any()
            if inside or (not points_only and path.intersects_bbox(inner, filled=False)):
                found.append(f"axes {i}: the legend covers {name!r}")
                break
    return found


def problems(fig) -> list:
    """Every overlap, unlabelled panel, colour scale without a bar and legend over the data of
    ``fig`` (an empty list: it reads well)."""
    return overlaps(fig) + unlabelled(fig) + missing_colour_bars(fig) + legends_over_data(fig)


def bare_image(shape) -> str:
    """The problem of a figure returned as a bare image: nothing in it says what it shows."""
    return (f"a bare image {tuple(shape)}: no title, panel labels or colour bar inside the PNG "
            "(return a matplotlib Figure)")


def place_labels(ax, points, names, fontsize=7):
    """Label each point where its text box overlaps no other label and stays inside the axes: the
    first free place among offsets around it, at growing distance (a leader line when far).

    Returns ``(ok, texts)``: ``ok`` is False when some label found no free place (it is drawn at
    its point anyway, so it may overlap); ``texts`` are the annotations drawn."""
    import numpy as np
    from matplotlib.transforms import Bbox
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    leg = ax.get_legend()
    placed = [leg.get_window_extent(renderer)] if leg is not None else []
    r = 0.5 * 6.0 * fig.dpi / 72.0 + 1.0         # the markers (6 pt) are obstacles too: no label hides one
    placed += [Bbox([[px - r, py - r], [px + r, py + r]]) for px, py in ax.transData.transform(np.asarray(points, float))]
    dirs = [(1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1),
            (1, 2), (1, -2), (-1, 2), (-1, -2), (0.3, 2), (0.3, -2)]
    ok, texts = True, []
    for (x, y), name in sorted(zip(points, names), key=lambda t: t[0][0]):
        chosen = None
        for dist in (4, 10, 18, 28, 40, 55, 75, 100, 130, 165):
            for dx, dy in dirs:
                t = ax.annotate(name, (x, y), xytext=(dx * dist, dy * dist), textcoords="offset points",
                                fontsize=fontsize, ha="left" if dx > 0 else "right" if dx < 0 else "center",
                                va="bottom" if dy > 0 else "top" if dy < 0 else "center",
                                arrowprops=dict(arrowstyle="-", color="0.6", lw=0.5) if dist > 10 else None)
                bb = t.get_window_extent(renderer).expanded(1.05, 1.1)
                free = all(not bb.overlaps(o) for o in placed)
                within = inside.x0 <= bb.x0 and bb.x1 <= inside.x1 and inside.y0 <= bb.y0 and bb.y1 <= inside.y1
                if free and within:
                    chosen = bb
                    break
                t.remove()
            if chosen is not None:
                break
        if chosen is None:      # no free place: the nearest one, drawn anyway
            ok = False
            t = ax.annotate(name, (x, y), xytext=(4, 4), textcoords="offset points", fontsize=fontsize)
            chosen = t.get_window_extent(renderer)
        texts.append(t)
        placed.append(chosen)
    return ok, texts


def pareto_front(x, y) -> list:
    """Indices of the points no other point beats in both x and y (smaller is better), by x."""
    order = sorted(range(len(x)), key=lambda k: (x[k], y[k]))
    front, best = [], float("inf")
    for k in order:
        if y[k] < best:
            front.append(k)
            best = y[k]
    return front


def numbered_key(names, x, y, width: int) -> tuple:
    """A number for each point in order of x, and the key under a crowded panel saying which name
    each number is and which numbers are the Pareto front (:func:`pareto_front`), wrapped at
    ``width`` characters.

    Returns
    -------
    (list of str, str)
        Each point's number, and the key.
    """
    import textwrap
    order = sorted(range(len(names)), key=lambda i: (x[i], i))
    number = {i: k for k, i in enumerate(order, 1)}
    front = sorted(number[i] for i in pareto_front(x, y))
    key = "; ".join(f"{number[i]}: {names[i]}" for i in order)
    key += f". Pareto front: {', '.join(map(str, front))}."
    return [str(number[i]) for i in range(len(names))], textwrap.fill(key, width)
