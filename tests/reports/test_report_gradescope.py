from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from grader.reports.gradescope import (
    could_not_grade_results,
    gradescope_results,
    validation_errors,
    write_results,
)
from grader.reports.gradescope_schema import GRADESCOPE_RESULTS_SCHEMA
from grader.reports.model import GradeReport


def validate(data: dict) -> None:
    jsonschema.Draft202012Validator(GRADESCOPE_RESULTS_SCHEMA).validate(data)


def test_graded_results_validate_with_one_test_per_task(graded: GradeReport) -> None:
    data = gradescope_results(graded)
    validate(data)
    assert [t["number"] for t in data["tests"]] == ["1", "2", "3", "4"]
    assert [t["extra_data"]["task_id"] for t in data["tests"]] == [t.id for t in graded.tasks]
    # partial credit (swim_legs, 4/10) is neither passed nor failed: no status, so that
    # Gradescope shows it from its points, never as a failed (red) test
    assert [t.get("status") for t in data["tests"]] == ["passed", None, "failed", "failed"]
    assert [t["score"] for t in data["tests"]] == [25.0, 4.0, 0.0, 0.0]
    assert data["score"] == pytest.approx(29.0)
    assert all(t["output_format"] == "md" and t["visibility"] == "visible" for t in data["tests"])
    assert data["stdout_visibility"] == "hidden"
    assert isinstance(data["execution_time"], int) and data["execution_time"] >= 12


def test_feedback_names_the_diagnostics_and_escapes_student_text(graded: GradeReport) -> None:
    data = gradescope_results(graded)
    legs, avoid = data["tests"][1]["output"], data["tests"][2]["output"]
    assert "legs wrong angle" in legs and "4/10 points: partial credit" in legs
    assert "turns toward obstacle" in avoid and "wall contact" in avoid
    assert "<script>" not in avoid and "&lt;script&gt;" in avoid
    assert "http://" not in avoid  # no autolink to student-chosen URLs


def test_ungradable_results_validate_and_explain(ungradable: GradeReport) -> None:
    data = gradescope_results(ungradable)
    validate(data)
    assert data["score"] == 0.0
    assert "could not be graded" in data["output"]
    (test,) = data["tests"]
    assert test["status"] == "failed" and test["max_score"] == 100.0
    assert "SyntaxError in bob" in test["output"]


def test_could_not_grade_is_valid_and_says_it_is_not_the_students_fault() -> None:
    data = could_not_grade_results("KeyError: 'swim_pool'", max_score=100)
    validate(data)
    assert data["score"] == 0.0 and data["tests"][0]["max_score"] == 100.0
    assert "not in your code" in data["output"] and "KeyError" in data["output"]


def test_schema_rejects_what_gradescope_would_not_understand() -> None:
    assert validation_errors({"score": 1, "tests": [{"max_points": 1}]})
    assert validation_errors({"score": 1, "tests": [{"status": "partial"}]})
    assert validation_errors({"tests": [{"name": "no score anywhere"}]})
    assert validation_errors({"score": "10"})
    assert not validation_errors({"tests": [{"score": 1, "name": "ok"}]})


def test_write_results_replaces_malformed_content_by_a_valid_fallback(
    graded: GradeReport, tmp_path: Path
) -> None:
    good = write_results(gradescope_results(graded), tmp_path / "results" / "results.json")
    assert json.loads(good.read_text())["score"] == pytest.approx(29.0)
    bad = gradescope_results(graded)
    bad["tests"][0]["score"] = float("nan")
    written = json.loads(write_results(bad, tmp_path / "bad.json").read_text())
    validate(written)
    assert written["score"] == 0.0 and "malformed" in written["output"]
    typo = {"score": 3, "tests": [{"scroe": 3}]}
    written = json.loads(write_results(typo, tmp_path / "typo.json").read_text())
    assert "scroe" in written["output"] and not validation_errors(written)
