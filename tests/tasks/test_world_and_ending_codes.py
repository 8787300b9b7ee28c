"""The diagnostic codes of the closed loop and of the controller's ending, each from its task.

``tipped_over`` and ``slow_walk`` (walk_legs in walk_flat) and ``never_reached_water``
and the course's ``no_mode_transition`` (amphibious_course in webots_world) on recordings
built by hand (tests/tasks/synthetic_world.py); the bench's ``no_mode_transition`` from a
real controller without the mode switch; ``controller_timeout`` and
``controller_exited_early`` from real controllers under short limits. Each: the one
mistake gets its code and loses at least half of its task; the correct run does not.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from grader.config import default_scenarios_dir, load_config
from grader.grading import grade
from grader.sandbox.limits import Limits
from grader.tasks.context import TaskContext
from grader.tasks.registry import TASKS
from tests.tasks.synthetic import Student, bench_run
from tests.tasks.synthetic_world import world_run

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "reference" / "salamander_reference.py"
ENDINGS = ROOT / "tests" / "controllers" / "endings"
SHORT_LIMITS = Limits(step_s=1, startup_s=2, wall_s=5)


def codes(result) -> list[str]:
    return [d.code for d in result.diagnostics]


def grade_task(config, task_id: str, world, earned: dict[str, float] | None = None) -> object:
    """``task_id`` on the correct synthetic student's bench runs plus one world run
    (``earned``: the prerequisites' shares of their points)."""
    runs = {s.name: bench_run(Student(), s) for s in config.scenarios_for([task_id])
            if s.is_bench}
    runs[world.name] = world
    ctx = TaskContext(config.assignment, config.assignment.tasks[task_id], runs,
                      prerequisite_credit=dict(earned or {}))
    return TASKS[task_id](ctx)


# -- walk_legs in walk_flat ------------------------------------------------------------

def walk_flat(config, **kw):
    return world_run(config.scenarios["walk_flat"], config.assignment.constants, **kw)


def test_walking_upright_at_speed_gets_full_walk_legs(config):
    r = grade_task(config, "walk_legs", walk_flat(config, speed_m_s=0.045))
    assert r.status == "passed" and r.score == r.max_score, codes(r)
    assert r.metrics["walk_flat_forward_speed_bl_s"] == pytest.approx(0.15, abs=0.01)
    assert r.metrics["walk_flat_min_up_z"] == 1.0


def test_tipping_over_is_tipped_over(config):
    r = grade_task(config, "walk_legs", walk_flat(config, speed_m_s=0.045, tip_at_s=3.0))
    assert "tipped_over" in codes(r) and "slow_walk" not in codes(r)
    assert r.score <= 0.5 * r.max_score
    diag = next(d for d in r.diagnostics if d.code == "tipped_over")
    assert diag.measured["min_up_z"] == -0.5
    assert "t = 3.0 s" in diag.message


def test_barely_moving_is_slow_walk(config):
    r = grade_task(config, "walk_legs", walk_flat(config, speed_m_s=0.003))
    assert "slow_walk" in codes(r)
    assert "tipped_over" not in codes(r) and "walks_backward" not in codes(r)
    assert r.score <= 0.5 * r.max_score
    diag = next(d for d in r.diagnostics if d.code == "slow_walk")
    assert diag.measured["forward_speed_bl_s"] == pytest.approx(0.01, abs=0.002)


# -- amphibious_course in webots_world -------------------------------------------------

def webots_world(config, **kw):
    return world_run(config.scenarios["webots_world"], config.assignment.constants,
                     heading_rad=math.pi / 2, **kw)


def test_down_to_the_water_and_swimming_on_gets_full_course(config):
    r = grade_task(config, "amphibious_course", webots_world(
        config, speed_m_s=0.1, swim_from_s=7.5))
    assert r.status == "passed" and r.score == r.max_score, codes(r)
    assert r.metrics["reached_water_s"] == pytest.approx(7.5, abs=0.05)


def test_staying_on_land_is_never_reached_water(config):
    r = grade_task(config, "amphibious_course", webots_world(config, speed_m_s=0.05))
    assert "never_reached_water" in codes(r) and "no_motion" not in codes(r)
    assert r.score <= 0.5 * r.max_score
    for name in ("reached_water", "mode_transition", "swims_on", "avoids_walls"):
        assert r.metrics["components"][name]["passed"] is False


def test_walking_on_in_the_water_is_no_mode_transition(config):
    """Reaches the water (the GPS rule says swim) but the commands stay walking."""
    r = grade_task(config, "amphibious_course", webots_world(
        config, speed_m_s=0.1, swim_from_s=7.5, switches=False, stops_at_s=7.5))
    assert "no_mode_transition" in codes(r) and "never_reached_water" not in codes(r)
    assert r.score <= 0.5 * r.max_score
    assert r.metrics["components"]["reached_water"]["passed"] is True


def test_a_wall_touched_while_swimming_is_wall_contact(config):
    run = webots_world(config, speed_m_s=0.1, swim_from_s=7.5)
    run.recording.wall_contacts[run.recording.t >= 12.0] = 1
    r = grade_task(config, "amphibious_course", run)
    assert "wall_contact" in codes(r)
    assert r.metrics["components"]["avoids_walls"]["passed"] is False
    assert r.metrics["wall_contact_steps"] == int(np.sum(run.recording.t >= 12.0))


def test_a_wall_touched_while_the_fixture_held_the_body_is_not_charged(config):
    """webots_world holds the body straight while the GPS rule says walk (hold_body:
    walking): the eyes' offset cannot steer then, so a contact then is not the
    controller's; swimming, it is (above)."""
    assert config.scenarios["webots_world"].hold_body == "walking"
    run = webots_world(config, speed_m_s=0.1, swim_from_s=7.5)
    walking = run.recording.t < 7.0
    run.recording.wall_contacts[walking & (run.recording.t >= 5.0)] = 2
    r = grade_task(config, "amphibious_course", run, earned={"obstacle_avoidance": 1.0})
    assert "wall_contact" not in codes(r)
    assert r.metrics["wall_contact_steps"] == 0
    assert r.metrics["wall_contact_steps_not_steered"] > 0
    note = next(d for d in r.diagnostics if "avoids_walls" in d.message)
    assert "held its body straight" in note.message and "t = 5.0 s" in note.message
    assert r.score == r.max_score


@pytest.fixture(scope="module")
def bench_set(tmp_path_factory):
    """The shipped assignment and bench scenarios only (every task fed, no world runs)."""
    d = tmp_path_factory.mktemp("bench_only")
    for f in default_scenarios_dir().glob("*.yaml"):
        if f.name == "assignment.yaml" or "world: bench" in f.read_text():
            shutil.copy(f, d)
    return load_config(d)


def test_no_mode_switch_is_no_mode_transition_on_the_bench(tmp_path, bench_set):
    """The given switch deleted: the controller walks whatever the GPS elevation says."""
    ref = REFERENCE.read_text()
    always_walk = (ref.replace("if locomotion == SWIM and elevation", "if False and elevation")
                   .replace("elif locomotion == WALK and elevation", "elif False and elevation"))
    assert always_walk.count("False and elevation") == 2
    p = tmp_path / "always_walk.py"
    p.write_text(always_walk)
    bad = grade(p, task_ids=["amphibious_course"], config=bench_set)
    good = grade(REFERENCE, task_ids=["amphibious_course"], config=bench_set)
    assert [s["scenario"] for s in bad.scenarios] == ["bench_mode_switch"]
    task = bad.tasks[0]
    assert task.diagnostics[0].code == "no_mode_transition"
    assert task.metrics["switches"] == []
    assert task.score <= 0.5 * task.max_score
    assert good.tasks[0].status == "passed" and "no_mode_transition" not in codes(good.tasks[0])
    assert len(good.tasks[0].metrics["switches"]) == 2


# -- the controller's ending -------------------------------------------------------------

def test_stuck_controller_is_controller_timeout():
    report = grade(ENDINGS / "sleep_forever.py", task_ids=["swim_legs"], limits=SHORT_LIMITS)
    assert report.gradable  # it ran for 0.5 s before it hung
    task = report.tasks[0]
    assert task.status == "error" and task.score == 0
    assert task.diagnostics[0].code == "controller_timeout"
    assert "within 1 s" in task.diagnostics[0].message
    assert report.scenarios[0]["controller_status"] == "timeout"


def test_exit_before_the_first_step_is_exited_early_and_ungradable():
    report = grade(ENDINGS / "sys_exit_at_start.py", task_ids=["swim_legs"], limits=SHORT_LIMITS)
    assert not report.gradable and report.score == 0
    assert "sys.exit" in report.reason
    task = report.tasks[0]
    assert task.status == "error"
    assert [d.code for d in task.diagnostics] == ["controller_exited_early"]


def test_exit_during_the_run_is_exited_early_but_gradable():
    report = grade(ENDINGS / "returns_after_2s.py", task_ids=["swim_legs"], limits=SHORT_LIMITS)
    assert report.gradable
    task = report.tasks[0]
    assert task.status == "error" and task.score == 0
    assert task.diagnostics[0].code == "controller_exited_early"


def test_reference_within_the_same_limits_ends_normally():
    report = grade(REFERENCE, task_ids=["swim_legs"], limits=SHORT_LIMITS)
    task = report.tasks[0]
    assert task.status == "passed" and task.score == task.max_score
    assert not {"controller_timeout", "controller_exited_early"} & set(codes(task))


def test_a_wave_within_the_other_tolerances_is_not_called_slow(tmp_path):
    """The swimming-speed threshold must not take back what the amplitude tolerance
    allows: a wave 18% too small passes every other check, so it must swim clear of the
    threshold (with a margin: the world's speeds move whenever its physics is refined)."""
    text = REFERENCE.read_text()
    assert text.count("SWIM_AMPL = 1.0 ") == 1
    path = tmp_path / "softer_wave.py"
    path.write_text(text.replace("SWIM_AMPL = 1.0 ", "SWIM_AMPL = 0.82 "))
    task = grade(path, task_ids=["swim_body_wave"]).tasks[0]
    assert task.score == task.max_score, codes(task)
    need = load_config().assignment.tasks["swim_body_wave"].tolerances["min_swim_speed_bl_s"]
    assert task.metrics["swim_open_water_forward_speed_bl_s"] >= 1.5 * need


@pytest.mark.parametrize("way", ["unknown language", "exits before its first step",
                                 "batch probe"])
def test_every_way_of_being_ungradable_gives_one_shape(tmp_path, way):
    """One path for "not gradable": whichever way a submission cannot be graded, the
    report is marked so (not a 0), every wanted task is an error with the one finding
    that says why, and the maximum is the graded run's maximum."""
    from grader.batch.worker import grade_with_probe

    config = load_config(default_scenarios_dir())
    wanted = ["swim_legs", "walk_body"]
    if way == "unknown language":
        source = tmp_path / "salamander.java"
        source.write_text("class Salamander {}\n")
        report = grade(source, task_ids=wanted, config=config)
        code = "controller_error"
    elif way == "exits before its first step":
        report = grade(ENDINGS / "sys_exit_at_start.py", task_ids=wanted, config=config,
                       limits=SHORT_LIMITS)
        code = "controller_exited_early"
    else:
        report = grade_with_probe(ENDINGS / "sys_exit_at_start.py", config, wanted,
                                  SHORT_LIMITS)
        code = "controller_exited_early"
    assert report.gradable is False and report.reason
    assert report.score == 0
    assert report.max_score == config.assignment.max_score(wanted) == 25
    assert [t.id for t in report.tasks] == wanted
    for task in report.tasks:
        assert task.status == "error" and task.score == 0
        assert [d.code for d in task.diagnostics] == [code]
        assert task.diagnostics[0].message == report.reason
