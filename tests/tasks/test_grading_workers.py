"""The check's scenario workers can be stopped at any moment (Ctrl-C, a folder found not
valid after its scenarios started) without leaving the grader waiting: a run's recording
(0.1-1 MB) once went back through the pool's pipe, and a worker stopped in the middle of
writing it left half a message there, for which the pool's thread, and the grader at its
exit, waited for ever. Runs now come back as files; the pipe carries their names."""

from __future__ import annotations

import time

import grader.grading as grading
from grader.config import load_config


def test_workers_stopped_while_handing_back_big_runs_leave_nothing_waiting(monkeypatch):
    big = b"x" * (4 << 20)  # a run far larger than a pipe holds (64 KB)

    def big_run(controller, scenario, *args, **kwargs):
        return big

    monkeypatch.setattr(grading, "run_scenario", big_run)  # (the workers are forked)
    scenarios = load_config().scenarios_for(["swim_legs", "walk_body"]) * 60
    workers = grading._Workers(2)
    workers.submit("unused.py", scenarios, None, None)
    time.sleep(0.05)  # the workers handing their runs back, one after the other
    manager = workers.pool._executor_manager_thread
    workers.end()
    assert manager is not None and not manager.is_alive()
    assert not workers.results.exists()


def test_runs_come_back_whole_through_their_files(monkeypatch):
    def run(controller, scenario, *args, **kwargs):
        return {"scenario": scenario.name, "rows": list(range(100_000))}

    monkeypatch.setattr(grading, "run_scenario", run)
    scenarios = load_config().scenarios_for(["swim_legs", "walk_body"])
    workers = grading._Workers(2)
    workers.submit("unused.py", scenarios, None, None)
    runs: dict = {}
    workers.collect(runs, None, len(scenarios))
    assert sorted(runs) == [s.name for s in scenarios]
    assert all(r["scenario"] == name and r["rows"][-1] == 99_999 for name, r in runs.items())
    assert not workers.results.exists()
