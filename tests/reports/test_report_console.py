from __future__ import annotations

import io

import pytest

from grader.reports.console import print_console, render_console, use_colour
from grader.reports.model import GradeReport
from grader.tasks.result import Diagnostic, TaskResult


class FakeTTY(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize("width", [60, 80, 140])
def test_every_line_fits_the_width(graded: GradeReport, width: int) -> None:
    text = render_console(graded, width=width)
    assert all(len(line) <= width for line in text.splitlines())


def test_table_has_a_row_per_task_with_score_status_and_first_finding(
    graded: GradeReport,
) -> None:
    lines = render_console(graded, width=200).splitlines()
    for task in graded.tasks:
        (row,) = [line for line in lines if line.split()[:1] == [task.id]]
        assert f"{task.score:g}/{task.max_score:g}" in row
        assert task.status in row
        errors = [d for d in task.diagnostics if d.severity == "error"]
        if errors:
            assert errors[0].code in row
        else:  # a passed task's first-finding cell is empty: a note is never first
            assert row.split()[-1] == task.status, row
    total = next(line for line in lines if line.strip().startswith("Total"))
    assert "29/65" in total
    assert lines[-1].startswith("Verdict: 29/65 points (44.6%)")


def test_the_first_finding_shown_is_the_most_severe() -> None:
    task = TaskResult(
        "t",
        "T",
        1,
        10,
        "failed",
        [Diagnostic("a_note", "note", "info"), Diagnostic("the_error", "bad", "error")],
    )
    text = render_console(GradeReport("c.py", [task]), width=120)
    assert "the_error: bad" in text and "a_note" not in text


def test_student_text_cannot_inject_terminal_control_characters(graded: GradeReport) -> None:
    text = render_console(graded, width=300)
    assert "\x1b" not in text and "\x00" not in text


def test_ungradable_shows_the_reason_and_no_score(ungradable: GradeReport) -> None:
    text = render_console(ungradable, width=100)
    assert "NOT GRADED" in text
    assert "SyntaxError in bob.py, line 3" in text
    assert "0/100" not in text
    assert "\x1b" not in text


def test_colour_only_on_a_terminal_without_no_color(
    graded: GradeReport, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    assert use_colour(FakeTTY()) and not use_colour(io.StringIO())
    monkeypatch.setenv("NO_COLOR", "")
    assert not use_colour(FakeTTY())
    out = FakeTTY()
    print_console(graded, out)
    assert "\x1b[" not in out.getvalue()
    monkeypatch.delenv("NO_COLOR")
    out = FakeTTY()
    print_console(graded, out)
    assert "\x1b[32m" in out.getvalue()


LONG = ("The body wave beats at 2.80 Hz as sampled every control step; expected FREQUENCY "
        "= 1.40 Hz, 2.00 times FREQUENCY. The phase update is phase -= FREQUENCY*2*pi*"
        "CONTROL_STEP/1000, and sin() takes phase itself (not a multiple of it).")


def _long_report() -> GradeReport:
    from grader.tasks.result import Cause

    task = TaskResult("swim_body_wave", "Swim", 5, 25, "partial", [
        Diagnostic("wrong_frequency", LONG, "error"),
        Diagnostic("slow_swim", "In swim_open_water the robot swims at +0.02 body "
                   "lengths/s.", "error",
                   cause=Cause("prerequisite", "It follows from part frequency "
                               "(wrong_frequency), which did not pass.")),
        Diagnostic("a_note", "accepted", "info")])
    return GradeReport("c.py", [task])


@pytest.mark.parametrize("width", [60, 80, 100, 140])
def test_the_first_finding_is_shown_whole_and_wrapped_at_any_width(width: int) -> None:
    text = render_console(_long_report(), width=width)
    assert all(len(line) <= width for line in text.splitlines())
    assert "…" not in text
    joined = " ".join(text.split())
    assert f"wrong_frequency: {' '.join(LONG.split())}" in joined  # the fix at its end too
    assert "slow_swim" not in text and "a_note" not in text  # only the first


def test_verbose_lists_every_finding_with_its_severity_and_cause() -> None:
    text = render_console(_long_report(), width=100, verbose=True)
    joined = " ".join(text.split())
    assert "[error] wrong_frequency:" in joined
    assert "[error] slow_swim: In swim_open_water" in joined
    assert "cause (prerequisite): It follows from part frequency (wrong_frequency)" in joined
    assert "[info] a_note: accepted" in joined
    assert joined.index("[error] wrong_frequency") < joined.index("[error] slow_swim") < \
        joined.index("[info] a_note")
    assert all(len(line) <= 100 for line in text.splitlines())
