from __future__ import annotations

import json
from pathlib import Path

import pytest

from grader.reports import atomic
from grader.reports.json_report import report_json, write_json_report
from grader.reports.model import GradeReport

TASK_KEYS = {"id", "title", "score", "max_score", "status", "diagnostics", "metrics"}
DIAGNOSTIC_KEYS = {"code", "message", "severity", "measured", "expected"}


def test_written_json_has_the_required_keys(graded: GradeReport, tmp_path: Path) -> None:
    path = write_json_report(graded, tmp_path / "out" / "grade.json")
    data = json.loads(path.read_text())
    for key in (
        "controller",
        "score",
        "max_score",
        "gradable",
        "tasks",
        "scenarios",
        "assignment",
        "grader_version",
        "wall_time_s",
        "seeds",
    ):
        assert key in data
    assert [t["id"] for t in data["tasks"]] == [t.id for t in graded.tasks]
    for task in data["tasks"]:
        assert set(task) >= TASK_KEYS
        assert task["status"] in {"passed", "partial", "failed", "error"}
        for d in task["diagnostics"]:
            assert set(d) >= DIAGNOSTIC_KEYS
    assert data["scenarios"][0]["final_position"] == [3.1, -0.2, 0.01]


def test_json_round_trips_to_the_same_report(graded: GradeReport, tmp_path: Path) -> None:
    path = write_json_report(graded, tmp_path / "grade.json")
    again = GradeReport.from_dict(json.loads(path.read_text()))
    assert report_json(again) == path.read_text()


def test_ungradable_json_says_so_with_the_reason(ungradable: GradeReport) -> None:
    data = json.loads(report_json(ungradable))
    assert data["gradable"] is False and data["score"] == 0.0
    assert data["reason"].startswith("SyntaxError in bob.py")


def test_output_is_deterministic_with_sorted_free_form_keys(graded: GradeReport) -> None:
    graded.tasks[0].metrics = {"zeta": 1.0, "alpha": 2.0}
    text = report_json(graded)
    assert text == report_json(graded)
    assert text.index('"alpha"') < text.index('"zeta"')
    # the contract records keep their order
    first_task = json.loads(text)["tasks"][0]
    assert list(first_task)[:5] == ["id", "title", "score", "max_score", "status"]


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temp(
    graded: GradeReport, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "grade.json"
    path.write_text("previous grade")

    def broken_replace(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(atomic.os, "replace", broken_replace)
    with pytest.raises(OSError, match="disk full"):
        write_json_report(graded, path)
    assert path.read_text() == "previous grade"
    assert [p.name for p in tmp_path.iterdir()] == ["grade.json"]
