"""The source's own checks (ruff, clang-tidy) run while the scenarios run, not after
them, in the serial and the parallel path alike, and their evidence still reaches the
report. Deterministic: each scenario's run waits for the evidence to have been gathered
(a file, seen from a worker process too), which only a gathering that overlaps the runs
lets happen; one that came after the runs would leave them waiting until they fail."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pytest

import grader.grading as grading
from grader.tasks import source_causes
from grader.tasks.source_causes import SourceEvidence

REFERENCE = Path(__file__).resolve().parents[2] / "reference" / "salamander_reference.py"
WAIT_S = 20.0
real_run_scenario = grading.run_scenario
FLAG: list[Path] = []


def run_after_gathering(controller, scenario, *args, **kwargs):
    deadline = time.monotonic() + WAIT_S
    while not FLAG[0].exists():
        if time.monotonic() > deadline:
            raise AssertionError("the source evidence was not gathered during the runs")
        time.sleep(0.01)
    return real_run_scenario(controller, scenario, *args, **kwargs)


@pytest.mark.parametrize("jobs", [1, 2])
def test_the_source_is_checked_while_the_scenarios_run(jobs, bench_config, tmp_path,
                                                       monkeypatch):
    FLAG[:] = [tmp_path / "gathered"]
    threads = []

    def gather(controller, language, warnings=()):
        threads.append(threading.current_thread())
        FLAG[0].write_text(language)
        return SourceEvidence(unavailable=["a probe's note"])

    monkeypatch.setattr(source_causes, "gather", gather)
    monkeypatch.setattr(grading, "run_scenario", run_after_gathering)
    report = grading.grade(REFERENCE, task_ids=["swim_legs"], config=bench_config, jobs=jobs)
    assert len(threads) == 1 and threads[0] is not threading.main_thread()
    assert report.build["source_checks_unavailable"] == ["a probe's note"]
    assert report.score == report.max_score  # the runs themselves are the real ones
