from __future__ import annotations

import io

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure as MplFigure
from PIL import Image
from sample_reports import body_wave_figure, eyes_figure, path_figure

from grader.reports import plots
from grader.tasks.result import Figure, Series


def draw(spec: Figure) -> MplFigure:
    """Draw into a fresh frame (not the shared cache) and return the figure to inspect."""
    frame = plots._Frame(spec.kind, max(len(spec.panels), 1))
    (plots._draw_path if spec.kind == "path" else plots._draw_timeseries)(frame, spec)
    return frame.figure


def test_reference_is_dashed_grey_and_student_solid_colour() -> None:
    fig = draw(body_wave_figure())
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 6
    for ax in axes:
        styles = {line.get_label(): line for line in ax.get_lines()}
        ref, stu = styles["reference"], styles["your controller"]
        assert ref.get_linestyle() == "--"
        r, g, b = to_rgb(ref.get_color())
        assert r == g == b  # grey
        assert stu.get_linestyle() == "-"
        r, g, b = to_rgb(stu.get_color())
        assert len({r, g, b}) > 1  # a colour


def test_path_draws_arena_shapes_and_start_end_markers() -> None:
    spec = path_figure()
    fig = draw(spec)
    (ax,) = fig.axes
    assert len(ax.patches) == sum(s["kind"] in {"polygon", "water", "ground"} for s in spec.shapes)
    markers = [line.get_marker() for line in ax.get_lines()]
    n_series = sum(len(p) for p in spec.panels)
    assert markers.count("o") == n_series and markers.count("X") == n_series
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"water", "land", "walls / obstacles", "start", "end"} <= set(legend)


def test_png_has_the_fixed_width_and_empty_panels_do_not_fail() -> None:
    spec = Figure(
        title="empty",
        kind="timeseries",
        panels=[[], [Series("s", np.array([]), np.array([]))]],
    )
    image = Image.open(io.BytesIO(plots.render_png(spec)))
    assert image.width == round(plots.WIDTH_IN * plots.DPI)


def test_long_series_are_thinned_before_plotting() -> None:
    n = 50 * plots.MAX_POINTS
    t = np.linspace(0, 100, n)
    spec = Figure("long", "timeseries", panels=[[Series("s", t, np.sin(t))]])
    (line,) = draw(spec).axes[0].get_lines()
    assert len(line.get_xdata()) <= plots.MAX_POINTS
    assert line.get_xdata()[-1] >= 99.0  # still spans the whole run


def test_reused_frames_carry_nothing_over_from_the_previous_plot(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    first = body_wave_figure(freq=2.5)
    first.panel_titles = ["something else"] * 6
    second = body_wave_figure()
    monkeypatch.setattr(plots, "_FRAMES", {})
    fresh = plots.render_png(second)
    monkeypatch.setattr(plots, "_FRAMES", {})
    plots.render_png(first)
    plots.render_png(path_figure())
    assert plots.render_png(second) == fresh


def test_per_panel_labels_share_one_style_and_one_legend_entry() -> None:
    t = np.linspace(0, 2, 50)
    names = [f"motor_{j}" for j in range(1, 7)]
    spec = Figure(
        "joints",
        "timeseries",
        panels=[
            [Series(f"{n} (yours)", t, t, "student"), Series(f"{n} (reference)", t, t, "reference")]
            for n in names
        ],
        panel_titles=names,
    )
    fig = draw(spec)
    colours = {
        line.get_color()
        for ax in fig.axes
        for line in ax.get_lines()
        if line.get_linestyle() == "-"
    }
    assert len(colours) == 1
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == ["reference", "yours"]


def _inside(fig: MplFigure, legend) -> bool:
    box, b = fig.bbox, legend.get_window_extent(fig.canvas.get_renderer())
    return box.x0 <= b.x0 and b.x1 <= box.x1 and box.y0 <= b.y0 and b.y1 <= box.y1


def test_different_signals_in_one_slot_keep_their_own_labels_inside_their_panel() -> None:
    fig = draw(eyes_figure())
    assert not fig.legends  # one slot, two signals: each panel says which is which
    panels = [ax for ax in fig.axes if ax.get_visible()]
    labels = {t.get_text() for ax in panels for t in ax.get_legend().get_texts()}
    assert labels == {"ds_left", "ds_right", "expected", "spine offset"}
    assert all(_inside(fig, ax.get_legend()) for ax in panels)


def test_labels_each_in_a_slot_of_their_own_share_one_legend_above_the_panels() -> None:
    """As the avoidance task's eye figure: whole labels, one legend, inside the figure."""
    titles, labels = LABELS[0]
    t = np.linspace(0, 1, 20)
    spec = Figure("eyes", "timeseries", panel_titles=titles, panels=[
        [Series(x, t, t, "reference" if "reference" in x else
                "student" if "yours" in x else "other") for x in panel] for panel in labels])
    fig = draw(spec)
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "eyeL_val", "eyeR_val", "eyeR_val - eyeL_val (reference offset)",
        "mean body command (yours)"]
    assert _inside(fig, legend)


def test_a_figure_with_many_labels_puts_each_panels_legend_inside_it() -> None:
    """The mode-switch figure's six labels would not fit above it: each panel keeps its
    own legend, inside the figure."""
    titles, labels = LABELS[1]
    t = np.linspace(0, 1, 20)
    spec = Figure("mode switch", "timeseries", panel_titles=titles, panels=[
        [Series(x, t, t, "reference" if "switch" in x or "expected" in x else "student")
         for x in panel] for panel in labels])
    fig = draw(spec)
    assert not fig.legends
    panels = [ax for ax in fig.axes if ax.get_visible()]
    texts = [[t.get_text() for t in ax.get_legend().get_texts()] for ax in panels]
    assert sorted(x for panel in texts for x in panel) == sorted(
        x for panel in labels for x in panel)
    assert all(_inside(fig, ax.get_legend()) for ax in panels)


LABELS = [
    # (panel titles, labels per panel): the tasks' own shapes of figure
    (["eye readings (m)", "spine offset (rad)"],
     [["eyeL_val", "eyeR_val"],
      ["mean body command (yours)", "eyeR_val - eyeL_val (reference offset)"]]),
    (["elevation (m)", "mode", "motor_leg_1 target (rad)"],
     [["GPS elevation (scripted)", "switch to SWIM below", "switch to WALK above"],
      ["mode of your commands (1 = swim)", "expected mode"], ["target_angle[6] (yours)"]]),
    (["motor_1", "motor_2"], [["motor_1 (yours)", "motor_1 (reference)"],
                              ["motor_2 (yours)", "motor_2 (reference)"]]),
    (["motor_leg_1"], [["motor_leg_1 (yours)"]]),
]


@pytest.mark.parametrize(("titles", "labels"), LABELS)
def test_every_legend_label_is_whole(titles, labels) -> None:
    """No label cut in the middle of its brackets ("mean body command (yours"), and a
    label kept whole unless the panel's title is what was taken out of it."""
    t = np.linspace(0, 1, 20)
    roles = ("student", "reference", "other")
    spec = Figure("f", "timeseries", panel_titles=titles, panels=[
        [Series(label, t, t, "reference" if "reference" in label or "expected" in label
                or "switch" in label else roles[0]) for label in panel] for panel in labels])
    entries = [x for group in plots.legend_labels(spec) for x in group]
    every = {x for panel in labels for x in panel}
    for entry in entries:
        assert plots._balanced(entry), entry
        assert entry in every or any(entry in x for x in every), entry
    if len(titles) == 2 and titles[0] == "motor_1":
        assert entries == ["reference", "yours"]


def test_the_path_is_framed_on_the_path_not_the_arena() -> None:
    """A robot that moved 0.3 m in a 40 m arena fills the frame; walls beyond it are cut."""
    t = np.linspace(0.0, 1.0, 100)
    arena = [{"kind": "polygon", "xy": [[-20, -20], [20, -20], [20, -19.8], [-20, -19.8]]},
             {"kind": "water", "xy": [[-20, -20], [20, -20], [20, 20], [-20, 20]]}]
    spec = Figure("path", "path", panels=[[Series("head", 5 + 0.3 * t, 2 + 0.1 * t)]],
                  x_label="x (m)", y_label="y (m)", shapes=arena)
    (ax,) = [a for a in draw(spec).axes if a.get_visible()]
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 <= 5 and x1 >= 5.3 and y0 <= 2 and y1 >= 2.1
    assert x1 - x0 == pytest.approx(plots.PATH_MIN_SPAN_M)
    assert x1 - x0 == pytest.approx(y1 - y0)
    # a long path keeps a margin on both sides, not more
    long = Figure("path", "path", panels=[[Series("head", 8 * t, 0 * t)]], shapes=arena)
    (ax,) = [a for a in draw(long).axes if a.get_visible()]
    lo, hi = ax.get_xlim()
    assert lo < 0 and hi > 8 and hi - lo <= 8 * (1 + 2 * plots.PATH_MARGIN) + 1e-9
