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
