"""Verdicts a TA would sign (issue 10), one test per numbered defect, on exact recordings.

Each test builds the mistaken or correct controller as a Python "student" of
tests/tasks/synthetic.py (the template's loop with one piece replaced), grades one task
on the shipped scenarios, and checks the verdict and that the finding names the term
of the handout's formula that is off, with numbers that agree with each other. The
same controllers, as edits of the reference, are graded end to end in
tests/tasks/test_mistakes.py (tests/controllers/variants.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.analysis.reference import walk_targets
from grader.config.model import Scenario, TaskConfig
from grader.tasks.context import ScenarioRun, TaskContext
from grader.tasks.registry import TASKS
from grader.tasks.scoring import Scorecard
from grader.world.recording import SWIM, WALK
from tests.tasks.synthetic import TWO_PI, Student, bench_run
from tests.tasks.synthetic_world import world_run


def _env(i):
    return (i / 5 + 1) / 2


def grade(config, student: Student, task_id: str, *, failed: dict[str, float] | None = None,
          config_override: TaskConfig | None = None, extra: dict | None = None):
    runs = {s.name: bench_run(student, s) for s in config.scenarios_for([task_id]) if s.is_bench}
    runs.update(extra or {})
    failed = failed or {}
    ctx = TaskContext(config.assignment, config_override or config.assignment.tasks[task_id],
                      runs, list(failed), dict(failed))
    return TASKS[task_id](ctx)


def codes(result) -> list[str]:
    return [d.code for d in result.diagnostics]


def finding(result, code: str):
    return next(d for d in result.diagnostics if d.code == code)


# -- 1. no rule on a scripted value: a walking body without spine_offset ---------------

def test_walking_body_without_the_offset_fails_avoidance(config):
    """eyeL_val scripted at 0.3 m: 0.7 - 0.3 = 0.39999999999999997, which a ">= 0.4"
    rule let through. Now the nearest obstacle of each mode and side must be answered."""
    student = Student(walk_body=lambda i, p, o: 0.6 * math.sin(p))
    r = grade(config, student, "obstacle_avoidance")
    assert r.score <= 0.5 * r.max_score
    d = finding(r, "no_avoidance")
    assert "walk mode" in d.message and "swim mode" in d.message
    assert "bang_bang_avoidance" not in codes(r)


@pytest.mark.parametrize("gain", [0.26, 0.5, 2.0])
def test_a_proportional_response_of_any_fair_gain_passes(config, gain):
    r = grade(config, Student(spine=lambda left, right: gain * (right - left)),
              "obstacle_avoidance")
    assert r.status == "passed", codes(r)


# -- 2. "not judged" is not "passed" ------------------------------------------------------

def test_a_frozen_phase_earns_nothing_for_parts_never_shown(config):
    """The phase never changes: every prerequisite earned nothing. On the stand the
    switch, the parked legs and the handover are shown (and judged on what they show);
    in webots_world the robot never reaches the water, so the parts that build on the
    walking earn what walk_legs earned: nothing (it got 10/10 with every part not
    judged), and each says why in numbers and names the cause."""
    frozen = Student(dphase=0.0)
    prerequisites = config.assignment.tasks["amphibious_course"].prerequisites
    still = webots_world(config, speed_m_s=0.0)
    r = grade(config, frozen, "amphibious_course", failed={p: 0.0 for p in prerequisites},
              extra={still.name: still})
    assert r.status != "passed"
    assert r.score < 0.5 * r.max_score
    assert set(r.metrics["not_judged"]) == {"reached_water", "mode_transition", "swims_on",
                                            "avoids_walls"}
    for name in r.metrics["not_judged"]:
        assert r.metrics["components"][name]["earned"] == 0.0
    shown = [d for d in r.diagnostics if d.code == "not_judged"]
    assert shown and all(d.cause is not None and d.cause.kind == "prerequisite"
                         and "walk_legs" in d.cause.evidence["tasks"] for d in shown)
    assert all("never reached the water" in d.message and " m from its start" in d.message
               for d in shown)
    assert all(d.severity == "error" for d in shown)  # they cost points: not notes


def _card(config, failed: dict[str, float]) -> Scorecard:
    cfg = config.assignment.tasks["obstacle_avoidance"]
    ctx = TaskContext(config.assignment, cfg, {}, list(failed), dict(failed))
    return Scorecard(ctx)


@pytest.mark.parametrize("earned", [0.0, 0.36, 1.0])
def test_a_part_not_judged_earns_at_most_what_its_prerequisite_earned(config, earned):
    card = _card(config, {"swim_body_wave": earned})
    for name in ("zero_when_clear", "turns_away", "grows_with_nearness", "all_joints"):
        card.check(name, True)
    card.not_shown("world_avoids_walls", "the robot never came within sight of a wall.",
                   ("swim_body_wave",))
    r = card.result()
    points = r.metrics["components"]["world_avoids_walls"]["points"]
    assert r.metrics["components"]["world_avoids_walls"]["earned"] == pytest.approx(
        points * earned, abs=1e-3)
    full = r.max_score
    assert r.score == pytest.approx(full * (4 + earned) / 5, abs=1e-3)
    assert r.status == ("passed" if earned >= 1.0 else "partial")


def test_a_failed_part_withholds_the_whole_share(config):
    card = _card(config, {})
    for name in ("zero_when_clear", "turns_away", "grows_with_nearness", "all_joints"):
        card.check(name, True)
    card.check("world_avoids_walls", False)
    assert card.result().score == pytest.approx(8.0)


# -- 3. the avoidance baseline: the same controller seeing nothing at the same phase -----

def test_a_frozen_wave_with_a_correct_offset_keeps_the_avoidance_law(config):
    """A wave that never moves is graded in swim_body_wave; the offset is right."""
    r = grade(config, Student(dphase=0.0), "obstacle_avoidance")
    bench = {"zero_when_clear", "turns_away", "grows_with_nearness", "all_joints"}
    assert all(r.metrics["components"][k]["passed"] for k in bench), codes(r)
    assert r.status == "passed"
    assert {s["offset_rad"] for s in r.metrics["bench_segments"]} >= {0.2, 0.4, 0.6}


def test_a_wave_driven_into_the_joint_limits_keeps_the_avoidance_law(config):
    """(i/L + b) without / (1 + b): the tail is clamped at the limits for much of each
    cycle; measured where the clamp does not bite, the offset is still found whole."""
    r = grade(config, Student(swim_body=lambda i, p, o: (i / 5 + 1) * math.sin(TWO_PI * i / 5 + p)
                              + o), "obstacle_avoidance")
    assert r.status == "passed", [d.message for d in r.diagnostics]


# -- 4. the handover at the switch to walking, whichever leg numbering -------------------

def test_a_trot_numbered_the_other_way_hands_over(config):
    trot = Student(walk_legs=lambda j, p: p + (math.pi, 0.0, 0.0, math.pi)[j])
    r = grade(config, trot, "amphibious_course")
    assert r.metrics["components"]["phase_handover"]["passed"], codes(r)
    assert r.metrics["handover_carrier"] in ("motor_leg_2", "motor_leg_3")


def test_a_phase_restarted_at_the_switch_jumps(config):
    reset = Student(handover=lambda targets, phase: 0.0)
    r = grade(config, reset, "amphibious_course")
    d = finding(r, "no_phase_handover")
    assert "whole turn" in d.message
    assert r.metrics["components"]["phase_handover"]["passed"] is False


# -- 5. gaits ----------------------------------------------------------------------------

GAITS = {
    "pace": (0, math.pi, 0, math.pi),
    "bound": (0, 0, math.pi, math.pi),
    "diagonal_sequence_walk": (0, math.pi, math.pi / 2, 1.5 * math.pi),
}


@pytest.mark.parametrize("gait", sorted(GAITS))
def test_a_gait_with_phase_differences_passes_with_its_name(config, gait):
    offsets = GAITS[gait]
    r = grade(config, Student(walk_legs=lambda j, p: p + offsets[j]), "walk_legs")
    assert r.status == "passed", codes(r)
    note = finding(r, "other_gait")
    assert note.severity == "info" and gait.replace("_", " ") in note.message
    assert r.metrics["gait"] == gait


def test_an_irregular_gait_with_phase_differences_passes(config):
    offsets = (0, 2.0, 4.0, 1.0)
    r = grade(config, Student(walk_legs=lambda j, p: p + offsets[j]), "walk_legs")
    assert r.status == "passed"
    assert "a gait of its own" in finding(r, "other_gait").message


def test_all_legs_in_phase_fails(config):
    r = grade(config, Student(walk_legs=lambda j, p: p), "walk_legs")
    assert "wrong_gait_phase" in codes(r) and r.score <= 0.5 * r.max_score


def test_an_instructor_can_require_the_trot(config):
    cfg = config.assignment.tasks["walk_legs"]
    options = {**cfg.options, "required_gaits": ("trot",)}
    required = TaskConfig(cfg.id, cfg.title, cfg.points, cfg.prerequisites, cfg.weights,
                          cfg.tolerances, options)
    pace = Student(walk_legs=lambda j, p: p + GAITS["pace"][j])
    r = grade(config, pace, "walk_legs", config_override=required)
    assert "wrong_gait_phase" in codes(r) and "requires trot" in finding(
        r, "wrong_gait_phase").message
    assert grade(config, Student(), "walk_legs", config_override=required).status == "passed"


# -- 6. a changed mode switch chatters, and the mode-switch check says so ---------------

@pytest.mark.parametrize("above, below", [(-0.015, -0.003), (0.0, 0.0)])
def test_a_switch_without_hysteresis_is_caught_by_the_switch_check(config, above, below):
    r = grade(config, Student(to_walk_above=above, to_swim_below=below), "amphibious_course")
    assert r.metrics["components"]["switch_elevation"]["passed"] is False
    assert "wrong_switch_elevation" in codes(r)


def test_swapped_thresholds_are_said_to_chatter(config):
    r = grade(config, Student(to_walk_above=-0.015, to_swim_below=-0.003), "amphibious_course")
    assert r.metrics["switch_count"] > 2
    assert "chatters" in finding(r, "wrong_switch_elevation").message


# -- 7. messages name the term that is off and never contradict their numbers ------------

def test_a_wavelength_of_sixty_degrees_is_named_wavelength(config):
    r = grade(config, Student(swim_body=lambda i, p, o: _env(i) * math.sin(TWO_PI * i / 6 + p)
                              + o), "swim_body_wave")
    d = finding(r, "wrong_wavelength")
    assert "60.0 deg" in d.message and "72.0 deg" in d.message
    assert "waveform_mismatch" not in codes(r)


def test_a_phase_in_degrees_is_named_degrees_not_reversed(config):
    degrees = Student(dphase=-360 * 1.4 * 0.032)
    r = grade(config, degrees, "swim_body_wave")
    assert "wave_reversed" not in codes(r)
    assert "degrees" in finding(r, "wrong_frequency").message
    assert r.metrics["components"]["direction"]["passed"]


def test_a_phase_wrapped_by_modulo_is_not_told_to_use_fmod(config):
    wrapped = Student(wrap_phase=True)
    swim = grade(config, wrapped, "swim_legs")
    assert swim.status == "passed"
    assert all("fmod(phase, 2*pi) to" not in d.message for d in swim.diagnostics)
    walk = grade(config, wrapped, "walk_legs")
    d = finding(walk, "legs_not_rotating")
    assert "wrapped" in d.message and "phase itself" not in d.message


def test_swimming_backward_with_the_right_wave_does_not_blame_the_wave(config):
    scenario: Scenario = config.scenarios["swim_open_water"]
    world = ScenarioRun(scenario, "ok", "", None, {"forward_speed_bl_s": -0.05})
    r = grade(config, Student(), "swim_body_wave", extra={scenario.name: world})
    d = finding(r, "swims_backward")
    assert "tail to head" not in d.message
    assert r.metrics["components"]["direction"]["passed"]


def test_no_response_is_not_called_on_off(config):
    r = grade(config, Student(spine=lambda left, right: 0.0), "obstacle_avoidance")
    assert "bang_bang_avoidance" not in codes(r)
    assert "no_avoidance" in codes(r)


def test_an_on_off_response_is_still_noted(config):
    bang = Student(spine=lambda left, r: 0.3 * ((r > left) - (left > r)))
    assert "bang_bang_avoidance" in codes(grade(config, bang, "obstacle_avoidance"))


def webots_world(config, **kw):
    return world_run(config.scenarios["webots_world"], config.assignment.constants, **kw)


def test_leaving_the_water_is_said_as_time_in_water_not_distance(config):
    """Reaches the water, then comes back out (swim mode for 0.2 s): the message says
    how long it swam, not that it swam metres in no time."""
    run = webots_world(config, speed_m_s=0.2, swim_from_s=7.5)
    rec = run.recording
    out = rec.t >= 7.7
    rec.mode[out] = 0
    rec.gps[out, 2] = 0.1
    r = grade(config, Student(), "amphibious_course", extra={run.name: run})
    d = finding(r, "slow_swim")
    assert "only 0.2 s" in d.message and "came back out" in d.message
    assert " m in " not in d.message


def test_a_working_switch_is_not_told_to_check_the_mode_switch(config):
    """Bench switch right, but in the water the commands are not a swimming wave."""
    run = webots_world(config, speed_m_s=0.1, swim_from_s=7.5, switches=False)
    r = grade(config, Student(), "amphibious_course", extra={run.name: run})
    d = finding(r, "no_mode_transition")
    assert r.metrics["components"]["switch_elevation"]["passed"]
    assert "check the mode switch" not in d.message and "works on the stand" in d.message


def test_the_wavelength_rule_is_tested_on_both_sides(config):
    """Lags inside the tolerance of 72 deg pass, lags beyond it fail, on both sides."""
    tol = config.assignment.tasks["swim_body_wave"].tolerances["lag_deg"]
    for lag_deg, ok in ((72 - 0.8 * tol, True), (72 + 0.8 * tol, True),
                        (72 - 1.2 * tol, False), (72 + 1.2 * tol, False)):
        k = math.radians(lag_deg)
        r = grade(config, Student(swim_body=lambda i, p, o, k=k: _env(i) * math.sin(k * i + p)
                                  + o), "swim_body_wave")
        assert r.metrics["components"]["wavelength"]["passed"] is ok, lag_deg
    assert np.isfinite(tol)


def test_a_swimming_world_is_judged_by_where_the_robot_is_not_by_the_mode(config):
    """Thrashing afloat (the GPS rule says walk most of the time) into a wall: the swimming
    world's part is judged, not dropped as a walking world of weight 0 (free points)."""
    run = world_run(config.scenarios["swim_wall"], config.assignment.constants, speed_m_s=0.1)
    rec = run.recording
    rec.mode[:] = 0
    rec.gps[:, 2] = -0.013
    rec.wall_contacts[rec.t >= 5.0] = 1
    r = grade(config, Student(), "obstacle_avoidance", extra={run.name: run})
    assert r.metrics["components"]["world_avoids_walls"]["passed"] is False
    assert r.status != "passed" and "wall_contact" in codes(r)


def _caught_at_shore(config, legs_offset: float = 0.0):
    """Reaches the water at 7.5 s, then stands in the shallows: every 8 rows, 3 in swim
    mode (GPS -0.018 m, the swimming commands, legs parked at 0 mod 2*pi plus
    ``legs_offset``) and 5 back in walk mode (GPS -0.001 m, standing on its legs), going
    nowhere."""
    run = webots_world(config, speed_m_s=0.2, swim_from_s=7.5, stops_at_s=7.6)
    rec = run.recording
    after = np.nonzero(rec.t >= 7.5)[0]
    walking = after[(after - after[0]) % 8 >= 3]
    rec.mode[walking] = WALK
    rec.gps[walking, 2] = -0.001
    rec.gps[after[(after - after[0]) % 8 < 3], 2] = -0.018
    walk = walk_targets(config.assignment.constants,
                        -2 * math.pi * config.assignment.constants.FREQUENCY * rec.t)
    # the controller sees the GPS a step later: each stretch's first swim row still walks
    lagging = after[(after - after[0]) % 8 == 0]
    rec.commanded[walking] = walk[walking]
    rec.commanded[lagging] = walk[lagging]
    swimming = np.setdiff1d(after, np.union1d(walking, lagging))
    rec.commanded[swimming, 6:] += legs_offset
    rec.applied[:] = rec.commanded
    return run


def test_a_robot_caught_at_the_shore_by_legs_parked_down_is_not_charged_for_it(config):
    """webots_world: the handout's legs (0 mod 2*pi) point down in Webots, so in the
    shallows the robot stands on them and the GPS rule switches it back and forth; that
    is the handout's formula in Webots, not a swimming mistake: swims_on not judged."""
    run = _caught_at_shore(config)
    r = grade(config, Student(), "amphibious_course", extra={run.name: run})
    assert "slow_swim" not in codes(r)
    assert "swims_on" in r.metrics["not_judged"]
    assert "-pi/2" in r.metrics["not_judged"]["swims_on"]
    assert r.metrics["returns_to_walk_at_shore"] >= 3
    # the wave is judged from the rows that hold the swimming commands: 72 deg
    assert r.metrics["components"]["mode_transition"]["passed"]
    assert r.metrics["lag_after_switch_deg"] == pytest.approx(72.0, abs=3.0)


def test_caught_at_the_shore_with_legs_at_another_angle_is_still_slow_swim(config):
    """Legs parked forward (+pi/2) do not stand the robot up: the rule does not apply."""
    run = _caught_at_shore(config, legs_offset=math.pi / 2)
    r = grade(config, Student(), "amphibious_course", extra={run.name: run})
    assert "slow_swim" in codes(r)
    assert "swims_on" not in r.metrics.get("not_judged", {})


def test_at_the_shore_too_little_of_the_wave_to_fit_is_left_to_the_bench(config):
    """Caught at the shore with the swimming rows too few or too broken to fit a wave
    (here flat): mode_transition is not judged there (swim_body_wave judges the wave on
    the stand), rather than charged as no_mode_transition."""
    run = _caught_at_shore(config)
    rec = run.recording
    swimming = (rec.t >= 7.5) & (rec.mode == SWIM)
    rec.commanded[swimming, :6] = 0.0
    r = grade(config, Student(), "amphibious_course", extra={run.name: run})
    assert "no_mode_transition" not in codes(r)
    assert "mode_transition" in r.metrics["not_judged"]
    assert "swim_body_wave" in r.metrics["not_judged"]["mode_transition"]
