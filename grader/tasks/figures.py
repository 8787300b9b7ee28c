"""Plot data for the reports, built from recordings: declarative :class:`Figure` objects."""

from __future__ import annotations

import numpy as np

from grader.tasks.context import ScenarioRun
from grader.tasks.result import Figure, Series
from grader.world.recording import MOTOR_NAMES


def joints_figure(title: str, t: np.ndarray, commanded: np.ndarray, reference: np.ndarray | None,
                  columns: list[int], caption: str = "") -> Figure:
    """One panel per motor: the student's command and (aligned) reference."""
    panels = []
    for j in columns:
        panel = [Series(f"{MOTOR_NAMES[j]} (yours)", t, commanded[:, j], "student")]
        if reference is not None:
            panel.append(Series(f"{MOTOR_NAMES[j]} (reference)", t, reference[:, j], "reference"))
        panels.append(panel)
    return Figure(title=title, kind="timeseries", panels=panels,
                  panel_titles=[MOTOR_NAMES[j] for j in columns], y_label="target (rad)",
                  caption=caption)


def path_figure(run: ScenarioRun, caption: str = "") -> Figure | None:
    rec = run.recording
    if rec is None or rec.n == 0:
        return None
    xy = rec.base_pos[:, :2]
    return Figure(
        title=f"{run.name}: path seen from above",
        kind="path",
        panels=[[Series("head", xy[:, 0], xy[:, 1], "student")]],
        x_label="x (m)",
        y_label="y (m)",
        shapes=list(run.arena),
        caption=caption,
    )
