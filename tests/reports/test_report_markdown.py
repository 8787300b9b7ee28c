from __future__ import annotations

from grader.reports.markdown import escape_md, summary_markdown, task_markdown
from grader.reports.model import GradeReport


def test_task_feedback_has_verdict_findings_and_numbers(graded: GradeReport) -> None:
    text = task_markdown(graded.task("swim_legs"))
    assert text.startswith("**4/10 points: partial credit**")
    assert "- **Problem: legs wrong angle.**" in text
    # measured and expected side by side, the quantity in words with its unit
    assert "    - leg angle (rad): measured 0.5, expected -1.571" in text
    assert "- nan metric: n/a" in text


def test_passed_task_without_findings_says_so(graded: GradeReport) -> None:
    task = graded.task("swim_body_wave")
    task.diagnostics = []
    assert "Everything this task checks is right." in task_markdown(task)


def test_student_text_cannot_become_markup() -> None:
    text = escape_md("[click](http://x.io) ![img](a.png) <b>hi</b>\n# Title\n1. item *em*")
    assert "<b>" not in text and "](" not in text.replace("\\](", "")
    assert "http://" not in text
    assert "\n#" not in text and "\n1." not in text and "*em*" not in text


def test_summary_distinguishes_ungradable_from_zero(
    graded: GradeReport, ungradable: GradeReport
) -> None:
    assert summary_markdown(graded).startswith("**Total: 29/65 points**")
    text = summary_markdown(ungradable)
    assert "could not be graded" in text and "not a score of 0" in text


def test_feedback_has_no_raw_internals() -> None:
    """No dicts, no braces, no snake_case keys in what the numbers and parts say: a
    finding's title, its measured and expected rows, the parts and the numbers."""
    import re

    from grader.tasks.result import Diagnostic, TaskResult

    task = TaskResult(
        id="amphibious_course", title="Amphibious course", score=1.35, max_score=10,
        status="partial",
        diagnostics=[Diagnostic(
            "wrong_switch_elevation", "The commands switch to SWIM too early.",
            measured={"switches": [{"to": "swim", "t_s": 1.92, "elevation_m": -0.0003}],
                      "component": "legs_parked_at_switch"},
            expected={"switches": [{"to": "swim", "t_s": 2.496, "elevation_m": -0.0157}],
                      "tolerance_rows": 2,
                      "failed_prerequisites": ["swim_body_wave", "walk_legs"]})],
        metrics={"components": {"switch_elevation": {"earned": 0, "points": 0.7143,
                                                      "passed": False, "verdict": "failed"},
                                "phase_handover": {"earned": 0.3, "points": 0.7143,
                                                   "passed": False, "verdict": "not judged"}},
                 "not_judged": {"phase_handover": "walk legs did not pass"},
                 "bench_segments": [{"eyeL_val": 0.7, "mode": "swim", "offset_rad": 0.0}],
                 "switch_count": 2, "legs_at_switch_rad": [0.0, 0.0]})
    text = task_markdown(task)
    lines = [x for x in text.splitlines() if x.startswith(("- ", "    - "))]
    assert len(lines) >= 8
    for line in lines:
        plain = line.replace("\\_", "_")
        assert "{" not in plain and "}" not in plain, line
        assert not re.search(r"\b[a-z]+_[a-z0-9_]+\b", plain.split(".**", 1)[0]
                             if plain.startswith("- **") else plain), line
    assert "    - switches: measured to swim, t (s) 1.92, elevation (m) -0.0003, " \
           "expected to swim, t (s) 2.496, elevation (m) -0.0157" in text.replace("\\", "")
    assert "- switch elevation: 0 of 0.7143 points, failed" in text
    assert "failed prerequisites: expected swim body wave, walk legs" in text
    assert "- phase handover: 0.3 of 0.7143 points, not judged — walk legs did not pass" in text
