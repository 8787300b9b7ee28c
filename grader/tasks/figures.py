"""Plot data for the reports, built from recordings: declarative :class:`Figure` objects."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from grader.analysis.reference import walk_targets
from grader.tasks.context import ScenarioRun
from grader.tasks.result import Figure, Series
from grader.world.recording import MOTOR_NAMES

if TYPE_CHECKING:
    from grader.config.model import Constants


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


def leg_reference(constants: Constants, t: np.ndarray, commanded: np.ndarray) -> np.ndarray:
    """The handout's walking legs (the sample trot, ``walk_targets``) to plot beside the
    student's: started where the student's ``motor_leg_1`` starts and each leg moved by
    the whole turns nearest the student's own start (a whole turn is the same leg
    position), so that the lines lie on each other when the legs are right."""
    t = np.asarray(t, float)
    if len(t) == 0:
        return np.zeros((0, commanded.shape[1]))
    phase = commanded[0, 6] - 2 * math.pi * constants.FREQUENCY * (t - t[0])
    reference = walk_targets(constants, phase)
    turns = np.round((commanded[0, 6:] - reference[0, 6:]) / (2 * math.pi))
    reference[:, 6:] += 2 * math.pi * turns
    return reference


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
