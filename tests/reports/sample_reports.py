"""Synthetic graded submissions for the report tests and the report benchmark (no physics).

The numbers look like a real grading (a body wave at 1.4 Hz, a path along a pool) so
that a rendered report can be looked at, but nothing here was measured.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from grader.reports.model import GradeReport
from grader.tasks.result import Diagnostic, Figure, Series, TaskResult

HOSTILE = '<script>alert("x")</script> ]]> & "quotes" \x1b[2J\x00 http://evil.example/a.png'

ARENA = [
    {
        "kind": "ground",
        "name": "beach",
        "xy": [[-3.0, -2.0], [-1.0, -2.0], [-1.0, 2.0], [-3.0, 2.0]],
    },
    {"kind": "water", "xy": [[-1.0, -2.0], [4.0, -2.0], [4.0, 2.0], [-1.0, 2.0]]},
    {"kind": "polygon", "xy": [[-3.0, -2.2], [4.2, -2.2], [4.2, -2.0], [-3.0, -2.0]]},
    {"kind": "polygon", "xy": [[-3.0, 2.0], [4.2, 2.0], [4.2, 2.2], [-3.0, 2.2]]},
    {"kind": "polygon", "xy": [[1.5, -0.3], [2.0, -0.3], [2.0, 0.3], [1.5, 0.3]]},
    {"kind": "line", "xy": [[-1.0, -2.0], [-1.0, 2.0]]},
]


def body_wave_figure(n_points: int = 400, freq: float = 1.4) -> Figure:
    """Six panels, student vs reference: what a swim_body_wave figure looks like."""
    t = np.linspace(0.0, 10.0, n_points)
    panels, titles = [], []
    for j in range(6):
        ref = (0.1 + 0.9 * j / 5) * np.sin(2 * np.pi * (1.4 * t - j / 6))
        stu = (0.1 + 0.9 * j / 5) * np.sin(2 * np.pi * (freq * t + j / 6))
        panels.append(
            [
                Series("reference", t, ref, role="reference"),
                Series("your controller", t, stu, role="student"),
            ]
        )
        titles.append(f"motor_{j + 1}")
    return Figure(
        title="Body joint commands in swim mode",
        kind="timeseries",
        panels=panels,
        panel_titles=titles,
        y_label="angle (rad)",
        caption="Dashed grey: the reference; solid: your commands.",
    )


def path_figure(n_points: int = 300) -> Figure:
    t = np.linspace(0.0, 1.0, n_points)
    stu = np.column_stack([-2.5 + 6 * t, 0.6 * np.sin(4 * t)])
    ref = np.column_stack([-2.5 + 6.2 * t, 0.8 * np.sin(5 * t)])
    return Figure(
        title="Path seen from above",
        kind="path",
        panels=[
            [
                Series("reference", ref[:, 0], ref[:, 1], role="reference"),
                Series("your robot", stu[:, 0], stu[:, 1], role="student"),
            ]
        ],
        x_label="x (m)",
        y_label="y (m)",
        shapes=ARENA,
    )


def eyes_figure(n_points: int = 300) -> Figure:
    t = np.linspace(0.0, 6.0, n_points)
    left = np.clip(2.0 - t, 0.2, 2.0)
    return Figure(
        title="Eye readings and spine offset",
        kind="timeseries",
        panels=[
            [Series("ds_left", t, left, role="other"), Series("ds_right", t, 2.0 + 0 * t)],
            [
                Series("expected", t, 0.3 * (2 - left), role="reference"),
                Series("spine offset", t, -0.3 * (2 - left)),
            ],
        ],
        panel_titles=["eyes (m)", "spine offset (rad)"],
    )


def graded_report(replay: Path | None = None, n_figures: int = 3) -> GradeReport:
    """A gradable submission: one passed, one partial, one failed, one error task."""
    figures = [body_wave_figure(), path_figure(), eyes_figure()]
    while len(figures) < n_figures:
        figures.append(body_wave_figure(freq=1.4 + 0.1 * len(figures)))
    tasks = [
        TaskResult(
            id="swim_body_wave",
            title="Swimming body wave",
            score=np.float64(25.0),
            max_score=25,
            status="passed",
            metrics={
                "frequency_hz": np.float64(1.4003),
                "amplitude": np.array([0.1, 0.28, 1.0]),
                "wave_direction": "head_to_tail",
            },
            figures=figures[:1] + figures[3:],
            description="Fits each body joint's command in swim mode with a sine & compares.",
            diagnostics=[Diagnostic("fmod_note", "You used % instead of fmod: fine.", "info")],
        ),
        TaskResult(
            id="swim_legs",
            title="Legs while swimming",
            score=4.0,
            max_score=10,
            status="partial",
            diagnostics=[
                Diagnostic(
                    "legs_wrong_angle",
                    "The legs are parked at 0.5 rad; the handout parks them backward at "
                    "-pi/2. Check the sign of the leg angle term in swim mode.",
                    measured={"leg_angle_rad": np.float32(0.5)},
                    expected={"leg_angle_rad": -1.5708},
                )
            ],
            metrics={"leg_angle_rad": 0.5, "nan_metric": float("nan")},
            figures=[eyes_figure()],
        ),
        TaskResult(
            id="obstacle_avoidance",
            title="Obstacle avoidance",
            score=0.0,
            max_score=20,
            status="failed",
            diagnostics=[
                Diagnostic(
                    "turns_toward_obstacle",
                    "Turns toward the obstacle: " + HOSTILE,
                    measured={"offset": -0.2},
                    expected={"offset": 0.2},
                ),
                Diagnostic("wall_contact", "Touched the wall 12 times.", "warning"),
            ],
            figures=[path_figure()],
        ),
        TaskResult(
            id="amphibious_course",
            title="Amphibious course",
            score=0.0,
            max_score=10,
            status="error",
            diagnostics=[
                Diagnostic("controller_error", "ZeroDivisionError at line 40: " + HOSTILE)
            ],
        ),
    ]
    return GradeReport(
        controller="students/alice <b>controller</b>.py",
        tasks=tasks,
        scenarios=[
            {
                "scenario": "swim_pool",
                "sim_time_s": 20.0,
                "wall_time_s": np.float64(1.234),
                "realtime_factor": 16.2,
                "body_length_m": 0.95,
                "forward_speed_bl_s": 0.41,
                "distance_m": 7.8,
                "yaw_rate_deg_s": -1.2,
                "final_position": (3.1, -0.2, 0.01),
                "mode_time_s": {"walk": 0.0, "swim": 20.0},
                "wall_contacts": 12,
                "controller_status": "error",
                "controller_message": HOSTILE,
            },
            {
                "scenario": "bench_swim",
                "sim_time_s": 6.0,
                "controller_status": "ok",
                "controller_message": "",
            },
        ],
        assignment={"FREQUENCY": 1.4, "SWIM_AMPL": 1.0, "CONTROL_STEP": 32},
        seeds={"swim_pool": 0, "bench_swim": 0},
        replays={"swim_pool": replay} if replay else {},
        wall_time_s=12.5,
    )


def ungradable_report() -> GradeReport:
    return GradeReport(
        controller="bob.py",
        gradable=False,
        reason="SyntaxError in bob.py, line 3: invalid syntax " + HOSTILE,
        max_score=100,
    )
