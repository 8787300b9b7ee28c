"""Rendering the tasks' declarative :class:`~grader.tasks.result.Figure` specs to PNG.

Matplotlib's object API on the Agg canvas (no pyplot, so no global figure registry to
leak, no GUI backend, safe in worker processes). One width, one dpi, for every plot
so a report is uniform and fast: a figure costs tens of milliseconds.

Styles carry meaning: the reference is always dashed grey, the student's lines solid
and coloured, anything else (sensor readings) thinner in other colours. On the
top-down path, water is shaded blue, land (kind "ground") sand-coloured, walls and
obstacles (kind "polygon", the default) grey, and each
path starts at a hollow circle and ends at a cross.
"""

from __future__ import annotations

import io
import math
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure as MplFigure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from grader.tasks.result import Figure, Series

DPI = 80
WIDTH_IN = 10.0
ROW_HEIGHT_IN = 1.9
PATH_HEIGHT_IN = 5.5
#: room above the axes for the title and the legend
TOP_MARGIN_IN = 0.8
#: Longer series are thinned before plotting (a 20 s run has ~625 control steps).
MAX_POINTS = 2500

STUDENT_COLOURS = ("#1f5fbf", "#c0392b", "#1e8449", "#8e44ad")
OTHER_COLOURS = ("#e67e22", "#16a085", "#7f6000", "#d35400")
REFERENCE_STYLE = {"color": "0.45", "linestyle": "--", "linewidth": 1.6}
WATER_COLOUR = "#9fc9eb"
WALL_COLOUR = "0.55"
GROUND_COLOUR = "#e9dfc4"


def render_png(spec: Figure) -> bytes:
    """PNG bytes of one figure spec."""
    frame = _frame(spec)
    fig = frame.figure
    fig.text(
        0.5,
        1 - 0.08 / fig.get_figheight(),
        spec.title,
        ha="center",
        va="top",
        fontsize=12,
        fontweight="bold",
    )
    if spec.kind == "path":
        _draw_path(frame, spec)
    else:
        _draw_timeseries(frame, spec)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    finally:
        frame.reset()
    return buf.getvalue()


class _Frame:
    """A figure with its axes laid out, reused from one plot to the next.

    Creating axes and their ticks is most of matplotlib's cost; a report draws many
    figures of the same shape (six body joints...), so each shape is built once per
    process and only the data artists are replaced (≈40% faster per plot).
    """

    def __init__(self, kind: str, n_panels: int) -> None:
        if kind == "path":
            width, height, top = WIDTH_IN, PATH_HEIGHT_IN, 0.45
            rows = cols = 1
        else:
            rows, cols = _grid(n_panels)
            width, height, top = WIDTH_IN, TOP_MARGIN_IN + 0.5 + ROW_HEIGHT_IN * rows, TOP_MARGIN_IN
        self.figure = MplFigure(figsize=(width, height), dpi=DPI)
        FigureCanvasAgg(self.figure)
        # fixed margins in inches instead of a layout engine: halves the rendering time
        self.figure.subplots_adjust(
            left=0.75 / width,
            right=1 - 0.2 / width,
            bottom=0.5 / height,
            top=1 - top / height,
            hspace=0.42,
            wspace=0.16,
        )
        self.rows, self.cols = rows, cols
        self.axes = self.figure.subplots(rows, cols, sharex=kind != "path", squeeze=False).ravel()
        for i, ax in enumerate(self.axes):
            ax.grid(True, linewidth=0.4, alpha=0.5)
            ax.tick_params(labelsize=8)
            if kind != "path" and (i // cols == rows - 1 or i + cols >= n_panels):
                ax.tick_params(labelbottom=True)
            ax.set_visible(kind == "path" or i < n_panels)

    def reset(self) -> None:
        """Remove everything one plot added, keeping the axes and their ticks."""
        for artist in [*self.figure.texts, *self.figure.legends]:
            artist.remove()
        for ax in self.axes:
            for artist in [*ax.lines, *ax.patches, *ax.texts]:
                artist.remove()
            if ax.get_legend() is not None:
                ax.get_legend().remove()
            ax.set_title("", loc="left")
            ax.set_xlabel("")
            ax.set_ylabel("")


_FRAMES: dict[tuple[str, int], _Frame] = {}


def _frame(spec: Figure) -> _Frame:
    key = ("path", 1) if spec.kind == "path" else ("timeseries", max(len(spec.panels), 1))
    if key not in _FRAMES:
        _FRAMES[key] = _Frame(*key)
    return _FRAMES[key]


def _grid(n_panels: int) -> tuple[int, int]:
    """Up to 3 panels stacked; more in two columns (6 body joints -> 3 x 2)."""
    n = max(n_panels, 1)
    cols = 1 if n <= 3 else 2
    return math.ceil(n / cols), cols


def _thin(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    n = min(len(x), len(y))
    x, y = x[:n], y[:n]
    if n > MAX_POINTS:
        step = math.ceil(n / MAX_POINTS)
        x, y = x[::step], y[::step]
    return x, y


class _Styler:
    """Hands out line styles by role, the same label getting the same style everywhere."""

    def __init__(self) -> None:
        self._by_label: dict[tuple[str, str], dict[str, Any]] = {}
        self._counts = {"student": 0, "other": 0}

    def style(self, s: Series) -> dict[str, Any]:
        key = (s.role, s.label)
        if key not in self._by_label:
            if s.role == "reference":
                style = dict(REFERENCE_STYLE)
            else:
                role = "student" if s.role == "student" else "other"
                palette = STUDENT_COLOURS if role == "student" else OTHER_COLOURS
                colour = palette[self._counts[role] % len(palette)]
                self._counts[role] += 1
                width = 1.5 if role == "student" else 1.1
                style = {"color": colour, "linestyle": "-", "linewidth": width}
            self._by_label[key] = style
        return self._by_label[key]


def _draw_timeseries(frame: _Frame, spec: Figure) -> None:
    fig, cols = frame.figure, frame.cols
    styler = _Styler()
    slots = _slot_labels(spec)
    shared = _shared(slots)
    handles: dict[str, Line2D] = {}
    for i, (ax, panel) in enumerate(zip(frame.axes, spec.panels, strict=False)):
        own: dict[str, Line2D] = {}
        # reference first so the student's line is drawn on top of it
        for slot, s in sorted(_slots(panel), key=lambda item: item[1].role != "reference"):
            x, y = _thin(s.x, s.y)
            label = slots[slot] or s.label
            # style by slot, not by label: "motor_1 (yours)" and "motor_2 (yours)" in
            # two panels are the same kind of line and get one colour and one legend entry
            (line,) = ax.plot(x, y, label=label, **styler.style(Series(label, x, y, s.role)))
            handles.setdefault(label, line)
            own.setdefault(label, line)
        if not shared and own:  # labels of its own: the panel's legend sits inside it
            ax.legend(list(own.values()), list(own), loc="best", fontsize=8,
                      framealpha=0.85, ncol=min(len(own), 3))
        if not panel or all(len(np.asarray(s.x)) == 0 for s in panel):
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center")
        if i < len(spec.panel_titles):
            # an explicit y skips matplotlib's costly automatic title placement
            ax.set_title(spec.panel_titles[i], fontsize=10, loc="left", y=1.0, pad=3)
        if i % cols == 0 and spec.y_label:
            ax.set_ylabel(spec.y_label, fontsize=9)
        if i // cols == frame.rows - 1 or i + cols >= len(spec.panels):
            ax.set_xlabel(spec.x_label, fontsize=9)
    for ax in frame.axes:
        ax.relim()
        ax.autoscale_view()
    if handles and shared:
        fig.legend(
            list(handles.values()),
            list(handles),
            loc="upper center",
            bbox_to_anchor=(0.5, 1 - 0.35 / fig.get_figheight()),
            ncol=min(len(handles), 5),
            frameon=False,
            fontsize=9,
        )


Slot = tuple[str, int]
_ROLE_NAMES = {"student": "yours", "reference": "reference", "other": "signal"}


def _slots(panel: list[Series]) -> list[tuple[Slot, Series]]:
    """(role, k-th series of that role in the panel) for each series of a panel."""
    seen: dict[str, int] = {}
    out = []
    for s in panel:
        k = seen.get(s.role, 0)
        seen[s.role] = k + 1
        out.append(((s.role, k), s))
    return out


def _slot_labels(spec: Figure) -> dict[Slot, str | None]:
    """A shared legend label per slot, or None to keep each series' own label.

    Shared when the panels agree once the panel title is taken out of the label
    ("motor_1 (yours)", "motor_2 (yours)" -> "yours"); the role name when the labels
    are only the panel titles; otherwise (a label that is not its panel's title with a
    word added) the series keep their own labels, whole.
    """
    generic: dict[Slot, set[str | None]] = {}
    for i, panel in enumerate(spec.panels):
        title = spec.panel_titles[i] if i < len(spec.panel_titles) else ""
        for slot, s in _slots(panel):
            generic.setdefault(slot, set()).add(_without_title(s.label, title))
    out: dict[Slot, str | None] = {}
    for (role, k), names in generic.items():
        if names == {""}:
            out[(role, k)] = _ROLE_NAMES.get(role, role) + (f" {k + 1}" if k else "")
        elif len(names) == 1 and None not in names:
            out[(role, k)] = next(iter(names))
        else:
            out[(role, k)] = None
    return out


def _without_title(label: str, title: str) -> str | None:
    """``label`` less its panel's ``title`` ("motor_1 (yours)" -> "yours"); the label
    whole when it does not hold the title; None when what is left would not be whole
    (its brackets unbalanced)."""
    if not title or title not in label:
        return label.strip()
    rest = label.replace(title, "", 1).strip(" -:,")
    if rest.startswith("(") and rest.endswith(")") and _balanced(rest[1:-1]):
        rest = rest[1:-1].strip()
    return rest if _balanced(rest) else None


def _balanced(text: str) -> bool:
    depth = 0
    for ch in text:
        depth += {"(": 1, ")": -1, "[": 1, "]": -1}.get(ch, 0)
        if depth < 0:
            return False
    return depth == 0


#: the most entries a legend above the panels holds: one row of the figure's width
SHARED_LEGEND_MAX = 5


def _shared(slots: dict[Slot, str | None]) -> bool:
    """One legend above the panels: every slot has one label, and they fit one row.
    Otherwise each panel's legend sits inside it."""
    labels = set(slots.values())
    return None not in labels and len(labels) <= SHARED_LEGEND_MAX


def legend_labels(spec: Figure) -> list[list[str]]:
    """The legend entries of a time-series figure: one list for the whole figure when the
    panels share their labels (drawn above the panels), else one list per panel (drawn
    inside it), in drawing order."""
    slots = _slot_labels(spec)
    shared = _shared(slots)
    per_panel = []
    for panel in spec.panels:
        ordered = sorted(_slots(panel), key=lambda item: item[1].role != "reference")
        per_panel.append([slots[slot] or s.label for slot, s in ordered])
    if shared:
        return [list(dict.fromkeys(label for labels in per_panel for label in labels))]
    return per_panel


def _draw_path(frame: _Frame, spec: Figure) -> None:
    (ax,) = frame.axes
    legend: dict[str, Any] = {}
    for shape in spec.shapes:
        artist = _draw_shape(ax, shape)
        if artist is not None:
            legend.setdefault(*artist)
    styler = _Styler()
    for s in (s for panel in spec.panels for s in panel):
        x, y = _thin(s.x, s.y)
        style = styler.style(s)
        (line,) = ax.plot(x, y, label=s.label, zorder=3, **style)
        legend.setdefault(s.label, line)
        finite = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
        if finite.size:
            a, b = finite[0], finite[-1]
            ax.plot(x[a], y[a], "o", ms=8, mfc="white", mec=style["color"], mew=2, zorder=4)
            ax.plot(x[b], y[b], "X", ms=9, color=style["color"], zorder=4)
    legend["start"] = Line2D([], [], ls="", marker="o", ms=8, mfc="white", mec="k", mew=2)
    legend["end"] = Line2D([], [], ls="", marker="X", ms=9, color="k")
    _frame_on_path(ax, spec)
    ax.set_xlabel(spec.x_label if spec.x_label != "time (s)" else "x (m)", fontsize=9)
    ax.set_ylabel(spec.y_label or "y (m)", fontsize=9)
    ax.legend(list(legend.values()), list(legend), loc="best", fontsize=8, framealpha=0.85)


#: the smallest square a path is framed in (m), and the margin around the path (share of
#: its extent): a robot that moved a few centimetres still shows its surroundings
PATH_MIN_SPAN_M = 1.0
PATH_MARGIN = 0.25


def _frame_on_path(ax: Any, spec: Figure) -> None:
    """Frame the axes on the path (equal scale), not on the arena: walls and water are
    drawn where they fall inside the frame and clipped beyond it."""
    xs = [np.asarray(s.x, float) for panel in spec.panels for s in panel]
    ys = [np.asarray(s.y, float) for panel in spec.panels for s in panel]
    x = np.concatenate(xs) if xs else np.zeros(0)
    y = np.concatenate(ys) if ys else np.zeros(0)
    keep = np.isfinite(x) & np.isfinite(y)
    if not keep.any():
        ax.set_aspect("equal", adjustable="datalim")
        ax.autoscale_view()
        return
    x, y = x[keep], y[keep]
    span = max(float(np.ptp(x)), float(np.ptp(y)))
    half = max(span * (0.5 + PATH_MARGIN), PATH_MIN_SPAN_M / 2)
    cx, cy = (float(x.min()) + float(x.max())) / 2, (float(y.min()) + float(y.max())) / 2
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal", adjustable="box")


def _draw_shape(ax: Any, shape: dict[str, Any]) -> tuple[str, Any] | None:
    """Draw one arena outline; returns (legend label, artist) for the legend."""
    kind = shape.get("kind", "polygon")
    label = str(shape.get("label", ""))
    if kind == "circle":
        centre = tuple(float(c) for c in shape.get("center", (0.0, 0.0)))[:2]
        patch = Circle(centre, float(shape.get("radius", 0.1)), fc=WALL_COLOUR, ec="0.25")
        ax.add_patch(patch)
        return (label or "walls / obstacles", patch)
    xy = np.asarray(shape.get("xy", []), dtype=float)
    if xy.ndim != 2 or xy.shape[0] < 2 or xy.shape[1] < 2:
        return None
    xy = xy[:, :2]
    if kind == "water":
        patch = Polygon(xy, closed=True, fc=WATER_COLOUR, ec="none", alpha=0.5, zorder=0.5)
        ax.add_patch(patch)
        return (label or "water", Patch(fc=WATER_COLOUR, alpha=0.5))
    if kind == "ground":  # walkable land (ramps, beaches): not an obstacle
        patch = Polygon(xy, closed=True, fc=GROUND_COLOUR, ec="0.6", lw=0.6, zorder=0)
        ax.add_patch(patch)
        return (label or "land", Patch(fc=GROUND_COLOUR, ec="0.6"))
    if kind == "line":
        (line,) = ax.plot(xy[:, 0], xy[:, 1], color="0.2", lw=1.2, zorder=1)
        return (label or "edge", line) if label else None
    patch = Polygon(xy, closed=True, fc=WALL_COLOUR, ec="0.25", lw=0.8, zorder=2)
    ax.add_patch(patch)
    return (label or "walls / obstacles", Patch(fc=WALL_COLOUR, ec="0.25"))
