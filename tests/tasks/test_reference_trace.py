"""A recorded reference trace end to end: CSV -> scenario's ``reference_trace`` -> the tasks.

The trace is written from the handout's formulas as a Webots recording of the official
solution would hold it: one row per control step over the scenario's duration, starting
at some later time of the run (so at another phase than the student's). Graded through
the sandbox on a bench-only scenario set whose bench_swim names the trace.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from grader.analysis.reference import TRACE_COLUMNS, swim_targets
from grader.config import default_scenarios_dir, load_config
from grader.grading import grade
from tests.controllers import variants

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "reference" / "salamander_reference.py"
SWIM_TASKS = ["swim_body_wave", "swim_legs"]


def scenario_set(d: Path, frequency: float, start_s: float = 5.0):
    """Shipped assignment + bench scenarios; bench_swim with a trace at ``frequency``."""
    d.mkdir()
    for f in default_scenarios_dir().glob("*.yaml"):
        if f.name == "assignment.yaml" or "world: bench" in f.read_text():
            shutil.copy(f, d)
    constants = load_config(d).assignment.constants
    t = start_s + 0.032 * np.arange(1, round(3.0 / 0.032) + 1)  # bench_swim lasts 3 s
    targets = swim_targets(constants, -2 * math.pi * frequency * t)
    rows = [",".join(TRACE_COLUMNS)] + [
        ",".join(f"{v:.6f}" for v in (ti, *row)) for ti, row in zip(t, targets, strict=True)]
    (d / "traces").mkdir()
    (d / "traces" / "swim.csv").write_text("\n".join(rows) + "\n")
    scenario = d / "bench_swim.yaml"
    scenario.write_text(scenario.read_text() + "reference_trace: traces/swim.csv\n")
    return load_config(d)


@pytest.fixture(scope="module")
def handout_trace(tmp_path_factory):
    return scenario_set(tmp_path_factory.mktemp("trace") / "set", 1.4)


@pytest.fixture(scope="module")
def faster_trace(tmp_path_factory):
    """An instructor's trace at twice the handout's FREQUENCY (the assignment unchanged)."""
    return scenario_set(tmp_path_factory.mktemp("trace2") / "set", 2.8)


def by_id(report):
    return {t.id: t for t in report.tasks}


def test_reference_gets_full_marks_against_the_trace(handout_trace):
    tasks = by_id(grade(REFERENCE, task_ids=SWIM_TASKS, config=handout_trace))
    for tid in SWIM_TASKS:
        assert tasks[tid].status == "passed", (tid, [d.message for d in tasks[tid].diagnostics])
        assert tasks[tid].score == tasks[tid].max_score
    wave = tasks["swim_body_wave"]
    assert wave.metrics["reference"] == "recorded trace swim.csv"
    assert wave.metrics["nrmse"] < 0.05  # aligned, the trace is the same wave
    assert wave.metrics["expected_frequency_hz"] == pytest.approx(1.4, rel=0.01)


@pytest.fixture(scope="module")
def frequency_doubled(tmp_path_factory) -> Path:
    return variants.write("frequency_doubled", tmp_path_factory.mktemp("doubled"))


def test_frequency_doubled_is_caught_against_the_trace(handout_trace, frequency_doubled):
    tasks = by_id(grade(frequency_doubled, task_ids=SWIM_TASKS, config=handout_trace))
    wave = tasks["swim_body_wave"]
    assert wave.metrics["reference"] == "recorded trace swim.csv"
    assert wave.diagnostics[0].code == "wrong_frequency"
    assert wave.score <= 0.5 * wave.max_score
    assert tasks["swim_legs"].score == tasks["swim_legs"].max_score


def test_the_trace_not_the_formulas_is_the_reference(faster_trace, frequency_doubled):
    """Against a 2.8 Hz trace the doubled frequency is right and the handout's is wrong."""
    doubled = by_id(grade(frequency_doubled, task_ids=["swim_body_wave"], config=faster_trace))
    ref = by_id(grade(REFERENCE, task_ids=["swim_body_wave"], config=faster_trace))
    assert doubled["swim_body_wave"].status == "passed"
    assert ref["swim_body_wave"].diagnostics[0].code == "wrong_frequency"
    assert ref["swim_body_wave"].metrics["expected_frequency_hz"] == pytest.approx(2.8, rel=0.01)


@pytest.mark.parametrize("phase", [1.0, 3.0, -2.0])
def test_where_the_phase_starts_changes_nothing(tmp_path, phase):
    """``phase`` starting elsewhere (not graded) keeps full marks on the swimming tasks.

    Over bench_swim's 2.5 s window the legs' quick turns are 3 or 4 by where the phase
    starts; the expected turns are the reference's rate, not its count in the window.
    """
    src = REFERENCE.read_text()
    moved = src.replace("phase = 0.0  #", f"phase = {phase}  #")
    assert moved != src
    p = tmp_path / "phase_elsewhere.py"
    p.write_text(moved)
    tasks = by_id(grade(p, task_ids=SWIM_TASKS))
    assert all(t.status == "passed" for t in tasks.values()), {
        t.id: [d.code for d in t.diagnostics] for t in tasks.values()}
