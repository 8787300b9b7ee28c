"""How findings are judged and ordered, on exact recordings (no physics, milliseconds each).

- World parts are judged on what the run shows: reached, on their own outcome; never
  reached, "not shown", in numbers, earning what the cause earned and naming it; a
  failure that follows from a bench part is charged there and names it.
- Root cause first: what makes the other measurements meaningless (never in the mode,
  a motor never commanded, commands pinned at the limit, joints that do not move) is
  said first and what it hides is not reported as a mistake of its own; world
  consequences come last, naming the bench finding.
- Only errors cost points; a passed task has no first finding.
- One mistake, one charge: a phase that runs at the wrong rate costs in the frequency
  parts only (the swimming legs keep time with the controller's own wave).
- On/off avoidance over the whole response curve.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.reports.formatting import first_diagnostic
from grader.tasks.context import TaskContext
from grader.tasks.registry import TASKS
from tests.tasks.synthetic import TWO_PI, Student, bench_run
from tests.tasks.synthetic_world import world_run
from tests.tasks.test_verdicts import codes, finding, grade


def _env(i):
    return (i / 5 + 1) / 2


def swim_world(config, name="swim_wall", *, speed=0.1, sees_wall=True, contact_at=None):
    """A swimming world run: straight at ``speed``; the eyes see a wall from 3 s on
    (``sees_wall``); in contact with it from ``contact_at`` s."""
    run = world_run(config.scenarios[name], config.assignment.constants, speed_m_s=speed,
                    swim_from_s=0.0)
    rec = run.recording
    if sees_wall:
        rec.eyes[rec.t >= 3.0, 0] = 0.3
    if contact_at is not None:
        rec.wall_contacts[rec.t >= contact_at] = 1
    return run


def first(result):
    return first_diagnostic(result.diagnostics)


def advice(result) -> str:
    return " ".join(d.message for d in result.diagnostics)


# -- 1. world parts judged on what the run shows ------------------------------------------

def test_a_robot_that_sees_the_wall_and_never_touches_it_passes_whatever_its_wave(config):
    """The envelope is off (swim_body_wave partial), but the robot swims, sees the wall
    and never touches it: avoidance is shown, and judged on that."""
    world = swim_world(config)
    r = grade(config, Student(), "obstacle_avoidance", failed={"swim_body_wave": 0.3},
              extra={world.name: world})
    assert r.metrics["components"]["world_avoids_walls"]["passed"], codes(r)
    assert r.status == "passed" and r.score == r.max_score
    assert first(r) is None


def test_a_robot_that_never_comes_within_sight_is_not_shown_in_numbers(config):
    world = swim_world(config, speed=-0.05, sees_wall=False)
    r = grade(config, Student(), "obstacle_avoidance", failed={"swim_body_wave": 0.4},
              extra={world.name: world})
    d = finding(r, "not_judged")
    assert "never came within sight of a wall" in d.message
    assert "swam" in d.message and "body lengths/s" in d.message and "0.70" in d.message
    assert d.cause is not None and d.cause.kind == "prerequisite"
    assert d.cause.evidence["tasks"] == ["swim_body_wave"]
    assert d.severity == "error"  # it costs points: only errors do
    comp = r.metrics["components"]["world_avoids_walls"]
    assert comp["earned"] == pytest.approx(comp["points"] * 0.4, abs=1e-3)
    assert d.to_dict()["cause"]["kind"] == "prerequisite"
    note = finding(r, "prerequisite_failed")
    assert note.severity == "info" and "world_avoids_walls follows from it" in note.message


def test_a_task_failing_on_its_own_is_not_told_to_fix_a_prerequisite_first(config):
    world = swim_world(config)
    toward = Student(spine=lambda left, right: left - right)
    r = grade(config, toward, "obstacle_avoidance", failed={"swim_body_wave": 0.3},
              extra={world.name: world})
    assert first(r).code == "turns_toward_obstacle"
    assert "prerequisite_failed" not in codes(r)


def test_never_within_sight_with_nothing_to_explain_it_fails(config):
    world = swim_world(config, sees_wall=False)
    r = grade(config, Student(), "obstacle_avoidance", extra={world.name: world})
    assert first(r).code == "not_shown"
    assert r.metrics["components"]["world_avoids_walls"]["passed"] is False


def test_an_offset_with_nothing_in_sight_is_charged_where_it_is_measured(config):
    """A constant bend makes the robot circle in open water: the world part is not shown,
    and its finding names the bench part that measures the bend."""
    world = swim_world(config, sees_wall=False)
    bent = Student(spine=lambda left, right: right - left + 0.2)
    r = grade(config, bent, "obstacle_avoidance", extra={world.name: world})
    assert first(r).code == "offset_without_obstacle"
    shown = finding(r, "not_judged")
    assert "zero_when_clear" in shown.cause.evidence["parts"]
    assert "offset_without_obstacle" in shown.message
    assert "not_shown" not in codes(r)


def test_a_wall_contact_that_follows_from_the_bench_names_it_and_comes_last(config):
    world = swim_world(config, contact_at=4.0)
    toward = Student(spine=lambda left, right: left - right)
    r = grade(config, toward, "obstacle_avoidance", extra={world.name: world})
    errors = [d for d in r.diagnostics if d.severity == "error"]
    assert errors[0].code == "turns_toward_obstacle"
    contact = finding(r, "wall_contact")
    assert errors[-1] is contact
    assert contact.cause.kind == "prerequisite" and "turns_away" in contact.cause.evidence["parts"]
    assert "turns_toward_obstacle" in contact.message


def test_a_wall_contact_with_a_right_bench_is_the_worlds_own_failure(config):
    world = swim_world(config, contact_at=4.0)
    r = grade(config, Student(), "obstacle_avoidance", extra={world.name: world})
    d = first(r)
    assert d.code == "wall_contact" and d.cause is None
    assert r.score < r.max_score


# -- 2. root cause first -----------------------------------------------------------------

WALKING_IN_SWIM = Student(swim_body=lambda i, p, o: 0.6 * math.sin(p) + o,
                          swim_legs=lambda j, p: p + (0.0, math.pi, math.pi, 0.0)[j])


@pytest.mark.parametrize("task", ["swim_body_wave", "swim_legs"])
def test_never_in_swim_mode_is_said_alone_with_the_elevation(config, task):
    """The controller keeps walking on a stand scripted below the water (a wrong GPS
    coordinate, = for ==): not "add the term (2*pi/L)*i", not "the legs turn"."""
    r = grade(config, WALKING_IN_SWIM, task)
    assert [d.code for d in r.diagnostics if d.severity == "error"] == ["no_mode_transition"]
    d = first(r)
    assert "never entered swim mode" in d.message and "-0.100 m" in d.message
    assert "(2*pi/L)*i" not in advice(r) and r.score == 0


def grade_in_check(config, student: Student, task_id: str):
    """``task_id`` as a full check grades it: with every bench run of the check in view."""
    every = {s.name: bench_run(student, s) for s in config.scenarios.values() if s.is_bench}
    feeding = {n: r for n, r in every.items() if task_id in r.scenario.feeds}
    ctx = TaskContext(config.assignment, config.assignment.tasks[task_id], feeding,
                      all_runs=every)
    return TASKS[task_id](ctx)


def test_legs_never_commanded_are_not_held_still(config):
    """A send loop that stops at the body: the legs stay at 0 in both modes."""
    never = Student(swim_legs=lambda j, p: 0.0, walk_legs=lambda j, p: 0.0)
    for task in ("swim_legs", "walk_legs"):
        r = grade_in_check(config, never, task)
        assert first(r).code == "motor_not_commanded", (task, codes(r))
        assert "legs_held_still" not in codes(r) and r.score == 0
        assert "motor_leg_1" in first(r).message and "0..9" in first(r).message


def test_a_frozen_phase_is_no_motion_not_motors_never_commanded(config):
    """A phase that never moves leaves legs at 0 too (phase - fmod(phase, 2*pi) of 0, the
    trot's legs 1 and 4): nothing moves with nothing in sight, so that is no motion."""
    for task in ("swim_legs", "walk_legs"):
        r = grade_in_check(config, Student(dphase=0.0), task)
        assert first(r).code == "no_motion", (task, codes(r))


def test_legs_held_at_zero_by_a_wrapped_phase_are_still_accepted(config):
    for r in (grade(config, Student(wrap_phase=True), "swim_legs"),
              grade_in_check(config, Student(wrap_phase=True), "swim_legs")):
        assert r.status == "passed" and "motor_not_commanded" not in codes(r)


PINNED = Student(swim_body=lambda i, p, o: 57.3 * _env(i) * math.sin(TWO_PI * i / 5 + p) + o)


@pytest.mark.parametrize("task", ["swim_body_wave", "obstacle_avoidance"])
def test_commands_pinned_at_the_limit_are_said_alone(config, task):
    """SWIM_AMPL in degrees: the body sits at its limits; not a wrong offset sign, not a
    wrong wavelength."""
    r = grade(config, PINNED, task)
    assert [d.code for d in r.diagnostics if d.severity == "error"] == ["commands_pinned"]
    assert "joint limit" in first(r).message
    assert "turns_toward_obstacle" not in codes(r)


def test_joints_that_do_not_move_have_no_lag_to_add_a_term_to(config):
    """Integer division in the envelope: only the tail moves. The amplitudes are said
    first; the lag is not judged, and nothing says "add the term (2*pi/L)*i"."""
    intdiv = Student(swim_body=lambda i, p, o: ((i // 5 + 1) // 2) * math.sin(TWO_PI * i / 5 + p)
                     + o)
    r = grade(config, intdiv, "swim_body_wave")
    assert first(r).code in ("wrong_amplitude", "wrong_amplitude_envelope")
    assert "(2*pi/L)*i inside sin" not in advice(r)
    assert "wave_reversed" not in codes(r) and "wrong_wavelength" not in codes(r)
    lag = next(d for d in r.diagnostics if d.code == "not_judged")
    assert "motor_1" in lag.message and "cannot be judged" in lag.message


def test_a_slow_swim_follows_the_bench_term_it_comes_from(config):
    scenario = config.scenarios["swim_open_water"]
    world = world_run(scenario, config.assignment.constants, speed_m_s=0.005,
                      swim_from_s=0.0)
    flat = Student(swim_body=lambda i, p, o: math.sin(TWO_PI * i / 5 + p) + o)
    r = grade(config, flat, "swim_body_wave", extra={world.name: world})
    errors = [d.code for d in r.diagnostics if d.severity == "error"]
    assert errors[0] == "wrong_amplitude_envelope" and errors[-1] == "slow_swim"
    slow = finding(r, "slow_swim")
    assert slow.cause is not None and "envelope" in slow.cause.evidence["parts"]


def test_only_errors_cost_points_and_a_passed_task_has_no_first_finding(config):
    """Across correct alternatives with notes (other gaits, legs held still, an on/off
    law): full marks, the notes kept, none of them first."""
    notes = [
        (Student(walk_legs=lambda j, p: p + (0, math.pi, 0, math.pi)[j]), "walk_legs"),
        (Student(wrap_phase=True), "swim_legs"),
        (Student(spine=lambda left, r: 0.3 * ((r > left) - (left > r))), "obstacle_avoidance"),
    ]
    for student, task in notes:
        r = grade(config, student, task)
        assert r.diagnostics and all(d.severity != "error" for d in r.diagnostics)
        assert r.score == r.max_score and r.status == "passed", (task, codes(r))
        assert first(r) is None


# -- 7. one mistake, one charge, on derived quantities --------------------------------------

@pytest.mark.parametrize("factor", [0.5, 180 / math.pi])
def test_a_phase_at_the_wrong_rate_costs_the_legs_nothing(config, factor):
    """A phase updated every other step (half rate) or in degrees: the legs still make
    one quick turn per cycle of the controller's own wave."""
    slipped = Student(dphase=-TWO_PI * 1.4 * 0.032 * factor)
    legs = grade(config, slipped, "swim_legs")
    assert legs.status == "passed", codes(legs)
    wave = grade(config, slipped, "swim_body_wave")
    assert "wrong_frequency" in codes(wave)


def test_legs_at_twice_the_wave_still_fail(config):
    doubled = Student(swim_legs=lambda j, p: 2 * p - math.fmod(2 * p, TWO_PI))
    r = grade(config, doubled, "swim_legs")
    assert first(r).code == "legs_not_rotating"


# -- 8. on/off avoidance over the whole response curve ----------------------------------------

def _if_based(threshold):
    def spine(left, right):
        return 0.3 if left < threshold else (-0.3 if right < threshold else 0.0)
    return spine


def test_an_if_with_a_threshold_between_two_distances_is_on_off(config):
    """Scripted 0.5, 0.3, 0.1 m: with the threshold at 0.4 the farthest is not answered
    and the nearer two alike (nearest and farthest alone showed a growing bend)."""
    r = grade(config, Student(spine=_if_based(0.4)), "obstacle_avoidance")
    d = finding(r, "bang_bang_avoidance")
    assert "0.300 rad at 0.30 m" in d.message and "0.300 rad at 0.10 m" in d.message
    assert r.status == "passed" and d.severity == "info"


@pytest.mark.parametrize("gain", [3.0, 10.0])
def test_a_linear_law_pinned_at_the_joint_limit_is_not_on_off(config, gain):
    r = grade(config, Student(spine=lambda left, right: gain * (right - left)),
              "obstacle_avoidance")
    assert "bang_bang_avoidance" not in codes(r)
    assert r.status == "passed", codes(r)


def test_a_bend_that_shrinks_anywhere_on_the_curve_is_said_with_its_distances(config):
    """Largest at the middle distance: nearest and farthest alone would pass it."""
    def spine(left, right):
        d = min(left, right)
        size = {0.5: 0.2, 0.3: 0.6}.get(round(d, 2), 0.3 if d < 0.7 else 0.0)
        return size if left < right else -size if right < left else 0.0
    r = grade(config, Student(spine=spine), "obstacle_avoidance")
    d = finding(r, "offset_not_growing")
    assert "0.600 rad at 0.30 m" in d.message and "at 0.10 m" in d.message
    assert np.isfinite(r.score) and r.score <= 0.5 * r.max_score


def test_walking_backward_in_the_world_follows_the_legs_turning_backward(config):
    flat = world_run(config.scenarios["walk_flat"], config.assignment.constants,
                     speed_m_s=-0.05)
    backward = Student(walk_legs=lambda j, p: -p + (0.0, math.pi, math.pi, 0.0)[j])
    r = grade(config, backward, "walk_legs", extra={flat.name: flat})
    errors = [d for d in r.diagnostics if d.severity == "error"]
    assert errors[0].code == "walks_backward" and errors[0].cause is None  # the bench's
    world = errors[-1]
    assert "walk_flat" in world.message and world.cause is not None
    assert "direction" in world.cause.evidence["parts"]
