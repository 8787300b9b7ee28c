"""Each task on hand-built recordings (no physics): the right diagnostic for each mistake.

One mistake per case, written into the Python "student" of tests/tasks/synthetic.py.
Each must lose at least half of its task's points with its code, and nothing else
may change.
"""

from __future__ import annotations

import math

import pytest

from grader.tasks.context import TaskContext
from grader.tasks.registry import TASKS
from tests.tasks.synthetic import TWO_PI, Student, bench_run

BENCH_TASKS = ["swim_body_wave", "swim_legs", "walk_body", "walk_legs", "obstacle_avoidance"]


def _env(i):
    return (i / 5 + 1) / 2


MISTAKES = {
    "wave_reversed": ("swim_body_wave", Student(
        swim_body=lambda i, p, o: _env(i) * math.sin(TWO_PI * i / 5 - p) + o)),
    "wrong_frequency": ("swim_body_wave", Student(
        swim_body=lambda i, p, o: _env(i) * math.sin(TWO_PI * i / 5 + 2 * p) + o)),
    "wrong_amplitude_envelope": ("swim_body_wave", Student(
        swim_body=lambda i, p, o: (((5 - i) / 5 + 1) / 2) * math.sin(TWO_PI * i / 5 + p) + o)),
    "wrong_wavelength": ("swim_body_wave", Student(
        swim_body=lambda i, p, o: _env(i) * math.sin(2 * TWO_PI * i / 5 + p) + o)),
    "wrong_amplitude": ("swim_body_wave", Student(
        swim_body=lambda i, p, o: 0.5 * _env(i) * math.sin(TWO_PI * i / 5 + p) + o)),
    "legs_not_parked": ("swim_legs", Student(swim_legs=lambda j, p: p)),
    "legs_wrong_angle": ("swim_legs", Student(
        swim_legs=lambda j, p: p - math.fmod(p, TWO_PI) + math.pi / 2)),
    "travelling_wave_in_walk": ("walk_body", Student(
        walk_body=lambda i, p, o: 0.6 * math.sin(TWO_PI * i / 5 + p) + o)),
    "wrong_gait_phase": ("walk_legs", Student(walk_legs=lambda j, p: p)),
    "walks_backward": ("walk_legs", Student(
        walk_legs=lambda j, p: -p + (0, math.pi, math.pi, 0)[j])),
    "legs_not_rotating": ("walk_legs", Student(
        walk_legs=lambda j, p: math.sin(p + (0, math.pi, math.pi, 0)[j]))),
    "turns_toward_obstacle": ("obstacle_avoidance", Student(spine=lambda left, r: left - r)),
    "no_avoidance": ("obstacle_avoidance", Student(spine=lambda left, r: 0.0)),
    "offset_without_obstacle": ("obstacle_avoidance",
                                Student(spine=lambda left, r: r - left + 0.2)),
    "offset_not_on_all_joints": ("obstacle_avoidance", Student(
        swim_body=lambda i, p, o: _env(i) * math.sin(TWO_PI * i / 5 + p) + (o if i < 3 else 0))),
}

CORRECT = {
    "reference": Student(),
    "python_modulo_legs": Student(swim_legs=lambda j, p: p - (p % TWO_PI)),
    "four_beat_walk": Student(walk_legs=lambda j, p: p + math.radians((0, 180, 270, 90)[j])),
    "double_gain_avoidance": Student(spine=lambda left, r: 2 * (r - left)),
}


def grade(config, student: Student, task_id: str):
    runs = {s.name: bench_run(student, s) for s in config.scenarios_for([task_id]) if s.is_bench}
    ctx = TaskContext(config.assignment, config.assignment.tasks[task_id], runs)
    return TASKS[task_id](ctx)


@pytest.mark.parametrize("code", sorted(MISTAKES))
def test_mistake_loses_half_with_its_code_and_nothing_else(config, code):
    own, student = MISTAKES[code]
    result = grade(config, student, own)
    assert result.score <= 0.5 * result.max_score
    assert code in [d.code for d in result.diagnostics]
    for other in BENCH_TASKS:
        if other != own:
            r = grade(config, student, other)
            assert r.score == r.max_score, (other, [d.code for d in r.diagnostics])


@pytest.mark.parametrize("name", sorted(CORRECT))
def test_correct_variants_get_full_bench_marks(config, name):
    for task_id in BENCH_TASKS:
        r = grade(config, CORRECT[name], task_id)
        assert r.score == r.max_score and r.status == "passed", (task_id, r.diagnostics)


def test_no_motion_scores_zero_everywhere(config):
    still = Student(swim_body=lambda i, p, o: 0.0, swim_legs=lambda j, p: 0.0,
                    walk_body=lambda i, p, o: 0.0, walk_legs=lambda j, p: 0.0,
                    spine=lambda left, r: 0.0)
    for task_id in BENCH_TASKS:
        r = grade(config, still, task_id)
        assert r.score == 0
        assert r.diagnostics[0].code in ("no_motion", "no_avoidance")


def test_bang_bang_is_advisory(config):
    bang = Student(spine=lambda left, r: 0.3 * ((r > left) - (left > r)))
    r = grade(config, bang, "obstacle_avoidance")
    assert r.score == r.max_score
    note = [d for d in r.diagnostics if d.code == "bang_bang_avoidance"]
    assert note and note[0].severity == "info"


def test_the_walking_legs_are_plotted_against_the_handouts_trot(config):
    """The reference lies on the right legs (a whole turn apart is the same position) and
    apart from legs all in phase."""
    import numpy as np

    def leg_gap(student: Student) -> list[float]:
        (fig,) = [f for f in grade(config, student, "walk_legs").figures
                  if f.title == "Walk mode: leg targets"]
        assert [[s.role for s in p] for p in fig.panels] == [["student", "reference"]] * 4
        return [float(np.max(np.abs(p[0].y - p[1].y))) for p in fig.panels]

    assert max(leg_gap(Student())) < 0.05
    in_phase = leg_gap(Student(walk_legs=lambda j, p: p))
    assert in_phase[0] < 0.05 and min(in_phase[1], in_phase[2]) > 3.0


def test_figures_carry_commands_and_reference(config):
    r = grade(config, Student(), "swim_body_wave")
    fig = r.figures[0]
    assert fig.kind == "timeseries" and len(fig.panels) == 6
    roles = [s.role for s in fig.panels[0]]
    assert roles == ["student", "reference"]
    ref = fig.panels[5][1].y
    assert max(abs(ref)) == pytest.approx(1.0, abs=0.01)
