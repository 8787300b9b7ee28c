from __future__ import annotations

import json

import numpy as np
import pytest

from grader.reports.model import JSON_KEYS, GradeReport
from grader.tasks.result import TaskResult


def test_totals_are_summed_from_tasks_when_not_given(graded: GradeReport) -> None:
    assert graded.score == pytest.approx(sum(t.score for t in graded.tasks))
    assert graded.max_score == pytest.approx(sum(t.max_score for t in graded.tasks))


def test_ungradable_scores_zero_out_of_the_given_maximum(ungradable: GradeReport) -> None:
    assert ungradable.score == 0.0
    assert ungradable.max_score == 100
    assert ungradable.to_dict()["gradable"] is False


def test_ungradable_without_a_reason_is_refused() -> None:
    with pytest.raises(ValueError, match="reason"):
        GradeReport(controller="x.py", gradable=False, max_score=100)


def test_dict_has_the_contract_keys_in_order_and_plain_types(graded: GradeReport) -> None:
    data = graded.to_dict()
    assert tuple(data) == JSON_KEYS
    assert type(data["tasks"][0]["metrics"]["frequency_hz"]) is float
    assert data["tasks"][0]["metrics"]["amplitude"] == [0.1, 0.28, 1.0]
    assert data["tasks"][1]["metrics"]["nan_metric"] is None
    json.dumps(data, allow_nan=False)  # raises on numpy types or NaN


def test_from_dict_round_trips(graded: GradeReport) -> None:
    data = graded.to_dict()
    assert GradeReport.from_dict(json.loads(json.dumps(data))).to_dict() == data


def test_task_lookup_names_the_known_ids(graded: GradeReport) -> None:
    assert graded.task("swim_legs").score == 4.0
    with pytest.raises(KeyError, match="swim_body_wave"):
        graded.task("nope")


def test_numpy_scores_are_accepted() -> None:
    r = GradeReport("c.py", [TaskResult("a", "A", np.float32(2.5), np.int64(5), "partial")])
    assert r.to_dict()["score"] == 2.5 and r.to_dict()["max_score"] == 5.0
