"""The handout's own language: the C reference and template, through every scenario.

The C reference (reference/salamander_reference.c) is the Python reference translated
line by line, so the two must drive the robot identically: bit-identical targets and
bit-identical recordings in every scenario of the shipped set. Then the C reference's
own runs must earn full marks, and the C template 0 (gradable, ``no_motion``).
"""

from __future__ import annotations

import dataclasses
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from grader.grading import grade, grade_runs, run_scenario
from grader.reports.formatting import first_diagnostic
from grader.tasks.context import ScenarioRun
from grader.world.recording import Recording

ROOT = Path(__file__).resolve().parents[2]
C_REFERENCE = ROOT / "reference" / "salamander_reference.c"
PY_REFERENCE = ROOT / "reference" / "salamander_reference.py"


def run_all(controller: Path, config) -> dict[str, ScenarioRun]:
    scenarios = list(config.scenarios.values()) if isinstance(config.scenarios, dict) \
        else list(config.scenarios)
    with ProcessPoolExecutor(max_workers=2) as pool:
        futures = {s.name: pool.submit(run_scenario, str(controller), s) for s in scenarios}
        return {name: f.result() for name, f in futures.items()}


@pytest.fixture(scope="module")
def c_runs(config):
    return run_all(C_REFERENCE, config)


@pytest.fixture(scope="module")
def py_runs(config):
    return run_all(PY_REFERENCE, config)


def arrays(recording: Recording) -> dict[str, bytes]:
    return {f.name: getattr(recording, f.name).tobytes() for f in dataclasses.fields(recording)
            if isinstance(getattr(recording, f.name), np.ndarray)}


def test_c_and_python_references_drive_the_robot_bit_identically(c_runs, py_runs):
    assert sorted(c_runs) == sorted(py_runs) and len(c_runs) >= 8
    for name in sorted(c_runs):
        c, py = c_runs[name], py_runs[name]
        assert c.status == py.status == "ok", (name, c.message)
        assert c.recording.n == py.recording.n > 0, name
        c_arrays, py_arrays = arrays(c.recording), arrays(py.recording)
        assert c_arrays.keys() == py_arrays.keys()
        different = [k for k in c_arrays if c_arrays[k] != py_arrays[k]]
        assert different == [], (name, different)


def test_the_c_reference_gets_full_marks(c_runs, config):
    tasks = grade_runs(config, c_runs, list(config.assignment.tasks))
    failed = {t.id: [d.message for d in t.diagnostics] for t in tasks if t.status != "passed"}
    assert failed == {}
    assert sum(t.score for t in tasks) == 100
    assert all(first_diagnostic(t.diagnostics) is None for t in tasks)


def test_the_c_template_is_gradable_and_scores_0():
    report = grade(ROOT / "student_template" / "salamander.c", jobs=2)
    assert report.gradable and report.language == "c"
    assert report.score == 0
    assert all(t.diagnostics[0].code == "no_motion" for t in report.tasks)
    assert report.build.get("notes", []) == []  # the template compiles without a warning
