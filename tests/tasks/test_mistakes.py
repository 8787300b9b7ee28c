"""End to end through the sandbox, on the FULL scenario set: mistakes, correct alternatives.

Each mistake of tests/controllers/variants.py is the reference with one typical student
mistake, written out at test time. Graded on every scenario (bench and world), each must
lose at least half of its own task's points, with the diagnostic code naming the cause,
and keep at least 90% on the other tasks (closed-loop parts that a failed prerequisite
decides are not judged again, so one mistake costs points where it is checked). Correct
alternatives, among them the reference with FREQUENCY changed by 1e-7 (the fairness
property: world runs that walk hold the body, see docs/grading.md), get full marks; the
template gets <= 10 with no_motion. Each controller is graded once per module.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from grader.grading import grade
from tests.controllers import variants
from tests.tasks.conftest import scenario_subset

ROOT = Path(__file__).resolve().parents[2]
CORRECT = ROOT / "tests" / "controllers" / "correct"
BENCH_TASKS = ["swim_body_wave", "swim_legs", "walk_body", "walk_legs", "obstacle_avoidance"]

#: mistake file -> {own task: diagnostic code naming the cause}
EXPECTED = {
    "phase_increasing": {"swim_body_wave": "wave_reversed", "walk_legs": "walks_backward"},
    "wave_minus_phase": {"swim_body_wave": "wave_reversed"},
    "frequency_doubled": {"swim_body_wave": "wrong_frequency"},
    "no_envelope": {"swim_body_wave": "wrong_amplitude_envelope"},
    "two_waves": {"swim_body_wave": "wrong_wavelength"},
    "envelope_wrong_end": {"swim_body_wave": "wrong_amplitude_envelope"},
    "walk_ampl_in_swim": {"swim_body_wave": "wrong_amplitude"},
    "swim_legs_turning": {"swim_legs": "legs_not_parked"},
    "walk_body_travelling": {"walk_body": "travelling_wave_in_walk"},
    "walk_legs_in_phase": {"walk_legs": "wrong_gait_phase"},
    "walk_legs_backward": {"walk_legs": "walks_backward"},
    "walk_legs_swinging": {"walk_legs": "legs_not_rotating"},
    "offset_sign_flipped": {"obstacle_avoidance": "turns_toward_obstacle"},
    "no_avoidance": {"obstacle_avoidance": "no_avoidance"},
    "offset_some_joints": {"obstacle_avoidance": "offset_not_on_all_joints"},
    "no_hysteresis": {"amphibious_course": "wrong_switch_elevation"},
    "phase_reset_on_walk": {"amphibious_course": "no_phase_handover"},
    # issue 10: the classes of defect a held-out set found
    "walk_body_no_offset": {"obstacle_avoidance": "no_avoidance"},
    "wavelength_sixth": {"swim_body_wave": "wrong_wavelength"},
    # the swimming legs keep time with the controller's own wave: the slip costs in the
    # frequency parts only
    "phase_in_degrees": {"swim_body_wave": "wrong_frequency", "walk_body": "wrong_frequency",
                         "walk_legs": "wrong_frequency"},
    "switch_thresholds_swapped": {"amphibious_course": "wrong_switch_elevation"},
    "envelope_unnormalised": {"swim_body_wave": "wrong_amplitude_envelope"},
    "phase_wrapped": {"walk_legs": "legs_not_rotating"},
    "phase_frozen": {"swim_body_wave": "no_motion", "swim_legs": "no_motion",
                     "walk_body": "no_motion", "walk_legs": "no_motion",
                     "amphibious_course": "not_judged"},
}
#: codes a mistake must not be given (a message naming the wrong cause)
NOT_SAID = {
    "phase_in_degrees": {"wave_reversed"},
    "wavelength_sixth": {"waveform_mismatch"},
    "walk_body_no_offset": {"bang_bang_avoidance"},
}


@pytest.fixture(scope="module")
def bench_config(tmp_path_factory):
    """The shipped set reduced to its bench scenarios (plus what amphibious needs to load)."""
    return scenario_subset(tmp_path_factory.mktemp("bench_set"), lambda _f, text:
                           "world: bench" in text or "amphibious" in text)


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """The variants of the reference, written into a folder once per module."""
    folder = tmp_path_factory.mktemp("variants")
    return {name: variants.write(name, folder) for name in [*variants.MISTAKES,
                                                            *variants.CORRECT]}


@pytest.fixture(scope="module")
def graded():
    """Full check (every task, every scenario) of a controller, once per module."""
    cache: dict[Path, object] = {}

    def get(path: Path):
        if path not in cache:
            cache[path] = grade(path)
        return cache[path]

    return get


def test_every_mistake_file_has_an_expectation():
    assert sorted(variants.MISTAKES) == sorted(EXPECTED)
    assert len(EXPECTED) >= 12


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_mistake_loses_its_task_and_keeps_the_rest(graded, made, name):
    """Its own task loses at least half, with the code naming the cause; every other
    task passes every part it judges (a part a failed prerequisite decides is not judged
    and earns at most what that prerequisite earned: no double charge, no free points)."""
    report = graded(made[name])
    assert report.gradable
    by_id = {t.id: t for t in report.tasks}
    for task in report.tasks:
        codes = [d.code for d in task.diagnostics]
        assert not NOT_SAID.get(name, set()) & set(codes), (task.id, codes)
        if task.id in EXPECTED[name]:
            assert task.score <= 0.5 * task.max_score, (task.id, task.score)
            assert EXPECTED[name][task.id] in codes, (task.id, codes)
            continue
        unjudged = task.metrics.get("not_judged", {})
        failed = [k for k, c in task.metrics["components"].items()
                  if not c["passed"] and k not in unjudged
                  and not c["verdict"].endswith("(advisory)")]
        assert not failed, (task.id, failed, codes)
        if not unjudged:
            assert task.score == task.max_score, (task.id, task.score, codes)
        for part in unjudged:
            comp = task.metrics["components"][part]
            prerequisites = [by_id[p] for p in task.metrics.get("failed_prerequisites", [])]
            ceiling = max((p.score / p.max_score for p in prerequisites), default=1.0)
            # (earned and points are rounded to 4 decimals)
            assert comp["earned"] <= comp["points"] * ceiling + 1e-3, (task.id, part)


@pytest.mark.parametrize("name", sorted([p.stem for p in CORRECT.glob("*.py")]
                                        + list(variants.CORRECT)))
def test_correct_alternatives_get_full_marks(graded, made, name):
    report = graded(made[name] if name in made else CORRECT / f"{name}.py")
    assert all(t.status == "passed" for t in report.tasks), [
        (t.id, [d.message for d in t.diagnostics]) for t in report.tasks if t.status != "passed"]
    assert report.score == report.max_score == 100


def test_a_hair_of_difference_changes_nothing_in_the_world(graded, made):
    """The fairness property: commands 1e-7 apart give the same verdict in every world."""
    ref = graded(ROOT / "reference" / "salamander_reference.py")
    hair = graded(made["frequency_perturbed"])
    assert [(t.id, t.score) for t in ref.tasks] == [(t.id, t.score) for t in hair.tasks]
    by_name = {s["scenario"]: s for s in hair.scenarios}
    for s in ref.scenarios:
        if s["scenario"] in ("walk_flat", "webots_world", "swim_wall", "swim_pool"):
            assert by_name[s["scenario"]]["wall_contacts"] == s["wall_contacts"] == 0
            assert by_name[s["scenario"]]["forward_speed_bl_s"] == pytest.approx(
                s["forward_speed_bl_s"], rel=0.25)


def test_template_is_graded_zero_with_no_motion(graded):
    report = graded(ROOT / "student_template" / "salamander.py")
    assert report.gradable
    assert report.score == 0
    assert all(t.status != "error" for t in report.tasks)
    assert all(t.diagnostics[0].code == "no_motion" for t in report.tasks)


def test_same_check_twice_is_identical(graded, made):
    """Full set, world runs included, in parallel and then in one process."""
    path = made["two_waves"]
    first = graded(path).to_dict()
    second = grade(path, jobs=1).to_dict()
    for key in ("wall_time_s",):
        first.pop(key), second.pop(key)
    for s in first["scenarios"] + second["scenarios"]:
        s.pop("wall_time_s"), s.pop("realtime_factor")
    assert first == second


def test_syntax_error_is_ungradable(tmp_path, bench_config):
    bad = tmp_path / "broken.py"
    bad.write_text("from controller import Robot\nrobot = Robot(\n")
    report = grade(bad, task_ids=["swim_legs"], config=bench_config)
    assert not report.gradable and report.score == 0
    assert "line" in report.reason.lower() or "syntax" in report.reason.lower()
    assert report.tasks[0].status == "error"
    assert report.tasks[0].diagnostics[0].code == "controller_error"


def test_exception_in_walk_mode_errors_only_walk_tasks(tmp_path, bench_config):
    ref = (ROOT / "reference" / "salamander_reference.py").read_text()
    broken = ref.replace("target_angle[i] = WALK_AMPL * math.sin(phase) + spine_offset",
                         "target_angle[i] = WALK_AMPL * math.sin(phase) + spine_ofset")
    assert broken != ref
    p = tmp_path / "walk_typo.py"
    p.write_text(broken)
    report = grade(p, task_ids=["swim_legs", "walk_body"], config=bench_config)
    assert report.gradable
    by_id = {t.id: t for t in report.tasks}
    assert by_id["swim_legs"].status == "passed"
    assert by_id["walk_body"].status == "error"
    assert by_id["walk_body"].diagnostics[0].code == "controller_error"
    assert "spine_ofset" in by_id["walk_body"].diagnostics[0].message
