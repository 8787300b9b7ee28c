"""The full check (bench and world scenarios) of the reference: 100 points, as CI requires.

Also that the closed-loop components catch what only the world shows. This depends on
the physics layer (grader/world) reproducing the sample's physics facts.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from grader.grading import grade
from grader.reports.console import render_console
from grader.reports.formatting import first_diagnostic

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def reference_report():
    return grade(ROOT / "reference" / "salamander_reference.py")


def test_reference_gets_full_marks(reference_report):
    failed = {t.id: [d.message for d in t.diagnostics] for t in reference_report.tasks
              if t.status != "passed"}
    assert failed == {}
    assert reference_report.score == reference_report.max_score == 100
    # every first-finding cell empty: a note (the advisory walk_wall contact) is never first
    assert all(first_diagnostic(t.diagnostics) is None for t in reference_report.tasks)
    assert "First finding" in render_console(reference_report)
    assert "Advisory" not in render_console(reference_report)


def test_the_shipped_scenarios_judge_every_part_of_every_task(reference_report):
    """A part that no run of a scenario set shows is left out of the task's score (its
    weight goes to the parts shown; docs/grading.md). The shipped set must show every
    part that carries points, so that the reference's 100 is earned part by part."""
    from grader.config import load_config

    weights = {tid: cfg.weights for tid, cfg in load_config().assignment.tasks.items()}
    for task in reference_report.tasks:
        judged = task.metrics["components"]
        unshown = [name for name, w in weights[task.id].items() if w > 0 and name not in judged]
        assert unshown == [], (task.id, unshown)
        assert all(c["verdict"] == "passed" for n, c in judged.items()
                   if weights[task.id][n] > 0), (task.id, judged)


def test_report_has_the_check_json_keys(reference_report):
    data = reference_report.to_dict()
    for key in ("controller", "score", "max_score", "gradable", "tasks", "scenarios",
                "assignment", "grader_version", "wall_time_s"):
        assert key in data
    assert data["assignment"]["FREQUENCY"] == 1.4
    names = sorted(s["scenario"] for s in data["scenarios"])
    assert "webots_world" in names and "bench_swim" in names
    assert all(s["controller_status"] == "ok" for s in data["scenarios"])


def test_no_avoidance_touches_a_wall(tmp_path):
    from tests.controllers import variants

    report = grade(variants.write("no_avoidance", tmp_path), task_ids=["obstacle_avoidance"])
    codes = [d.code for d in report.tasks[0].diagnostics]
    assert "no_avoidance" in codes
    assert report.tasks[0].metrics.get("swim_wall_wall_contact_steps", 0) > 0
