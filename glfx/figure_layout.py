"""Layout checks of a matplotlib figure: text that overlaps other text, and panels nobody labelled.

The tour runs :func:`problems` on every matplotlib figure before it saves it
(``tests/test_tour.py`` requires none), so a figure cannot ship with tick labels running into
each other or a panel that says nothing about what it shows.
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


def problems(fig) -> list:
    """Every overlap and unlabelled panel of ``fig`` (an empty list: it reads well)."""
    return overlaps(fig) + unlabelled(fig)
