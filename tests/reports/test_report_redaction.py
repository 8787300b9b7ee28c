"""A hidden scenario's scripts never reach a student: what redact_hidden keeps and drops."""

from __future__ import annotations

import json

from grader.reports.gradescope import gradescope_results
from grader.reports.markdown import task_markdown
from grader.reports.model import GradeReport
from grader.reports.redaction import has_number, redact_hidden
from grader.tasks.result import Cause, Diagnostic, TaskResult
from tests.reports.sample_reports import body_wave_figure

SECRETS = ("0.4375", "0.1875", "2.3125", "-2.71", "6.875")


def _report() -> GradeReport:
    hidden = TaskResult(
        id="obstacle_avoidance", title="Obstacle avoidance", score=10, max_score=20,
        status="partial", figures=[body_wave_figure()],
        diagnostics=[
            Diagnostic("turns_toward_obstacle",
                       "spine_offset turns the robot toward the obstacle. With eyeL_val at "
                       "0.4375 m from t = 2.3125 s in secret_eyes, the offset was -0.2 rad.",
                       measured={"offset_rad": -0.2, "eyeL_val": 0.4375},
                       expected={"offset_rad": 0.2},
                       cause=Cause("experiment", "Starting at (-2.71, 0.5) it fails.",
                                   {"t_s": 2.3125})),
            Diagnostic("controller_error", "RuntimeError: saw 0.1875 at 6.875"),
        ],
        metrics={"components": {"turns_away": {"earned": 0, "points": 2, "passed": False,
                                               "verdict": "failed at 0.4375 m"}},
                 "bench_segments": [{"eyeL_val": 0.4375, "offset_rad": -0.2}]})
    public = TaskResult(
        id="swim_legs", title="Swimming legs", score=10, max_score=10, status="passed",
        diagnostics=[Diagnostic("legs_held_still", "The legs are held at 0.5 rad.",
                                severity="info", measured={"angle_rad": 0.5}),
                     Diagnostic("other_gait", "In secret_eyes the legs were 0.4375 apart.",
                                severity="info", measured={"lag": 0.4375})],
        metrics={"hold_angle_rad": [0.5, 0.5]})
    return GradeReport(
        controller="salamander.py", tasks=[hidden, public],
        scenarios=[{"scenario": "secret_eyes", "duration_s": 6.875},
                   {"scenario": "bench_swim", "sim_time_s": 6.5}],
        seeds={"secret_eyes": 4375, "bench_swim": 0})


def test_numbers_are_names_only_inside_identifiers() -> None:
    assert not has_number("target_angle[6] and motor_1 follow 2*pi/L.")
    assert has_number("At t = 3 s.") and has_number("eyeL_val at 0.45 m")


def test_a_hidden_task_keeps_its_verdict_and_term_at_fault_and_nothing_scripted() -> None:
    shown = redact_hidden(_report(), ["secret_eyes"], ["obstacle_avoidance"])
    results = gradescope_results(shown)
    text = json.dumps(results)
    for secret in (*SECRETS, "secret_eyes", "4375"):
        assert secret not in text, secret
    hidden = results["tests"][0]
    assert hidden["score"] == 10 and hidden["max_score"] == 20
    # the verdict, the term at fault and the sentence that names it stay
    assert "partial credit" in hidden["output"] and "turns toward obstacle" in hidden["output"]
    assert "spine\\_offset turns the robot toward the obstacle." in hidden["output"]
    assert "turns away: 0 of 2 points" in hidden["output"]
    assert "data:image/png" not in hidden["output"]  # its plots show the scripts' timing
    assert [s["scenario"] for s in shown.scenarios] == ["bench_swim"]


def test_a_task_only_public_scenarios_feed_keeps_its_numbers_and_plots() -> None:
    report = _report()
    report.tasks[1].figures = [body_wave_figure()]
    shown = redact_hidden(report, ["secret_eyes"], ["obstacle_avoidance"])
    text = task_markdown(shown.tasks[1])
    assert "measured 0.5" in text and "hold angle (rad): \\[0.5, 0.5\\]" in text
    # but a finding that names a hidden scenario rests on it: its numbers go
    assert "secret_eyes" not in text and "0.4375" not in text and "other gait" in text
    assert "data:image/png" in gradescope_results(shown)["tests"][1]["output"]


def test_without_hidden_scenarios_the_report_is_unchanged() -> None:
    report = _report()
    assert redact_hidden(report, [], ["obstacle_avoidance"]) is report
