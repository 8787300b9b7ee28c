"""What a task is given: the assignment, its own configuration and the runs it feeds on.

A :class:`ScenarioRun` is one scenario's outcome as plain data (the recording, the
controller's ending and the run summary); tasks never see PyBullet or the sandbox.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from grader.config.model import Assignment, Scenario, TaskConfig
from grader.world.recording import SWIM, WALK, Recording


@dataclass
class ScenarioRun:
    scenario: Scenario
    #: controller ending: ok / error / timeout / exited_early / invalid_command
    status: str
    message: str
    recording: Recording | None
    #: the run summary of grader.analysis.locomotion (as ``run --json`` writes it)
    summary: dict[str, Any] = field(default_factory=dict)
    #: arena outline shapes for top-down plots
    arena: list[dict[str, Any]] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.scenario.name

    def window(self, settle_s: float) -> slice:
        """Rows after the settling time."""
        rec = self.recording
        if rec is None or rec.n == 0:
            return slice(0, 0)
        start = int(np.searchsorted(rec.t, settle_s))
        return slice(start, rec.n)

    def main_mode(self, settle_s: float) -> int | None:
        rec = self.recording
        if rec is None or rec.n == 0:
            return None
        mode = rec.mode[self.window(settle_s)]
        if len(mode) == 0:
            return None
        return SWIM if float(np.mean(mode == SWIM)) >= 0.5 else WALK

    def eyes_clear(self, settle_s: float) -> bool:
        rec = self.recording
        if rec is None or rec.n == 0:
            return False
        eyes = rec.eyes[self.window(settle_s)]
        return bool(len(eyes)) and bool(np.all(eyes >= 0.7 - 1e-9))


@dataclass
class TaskContext:
    assignment: Assignment
    config: TaskConfig
    #: every run feeding this task, by scenario name (name order)
    runs: dict[str, ScenarioRun]
    #: prerequisite task ids that did not pass
    failed_prerequisites: list[str] = field(default_factory=list)

    @property
    def settle_s(self) -> float:
        return self.assignment.grading.settle_s

    def bench_runs(self, mode: int, *, clear: bool | None = None) -> list[ScenarioRun]:
        """Bench runs in ``mode``; ``clear`` selects by whether nothing is in sight."""
        out = []
        for run in self.runs.values():
            if not run.scenario.is_bench or run.main_mode(self.settle_s) != mode:
                continue
            if clear is not None and run.eyes_clear(self.settle_s) != clear:
                continue
            out.append(run)
        return out

    def clear_bench(self, mode: int) -> tuple[ScenarioRun, np.ndarray, np.ndarray] | None:
        """The first bench run in ``mode`` with nothing in sight, with the times and the
        commanded targets after the settling time; None if there is no such run."""
        runs = self.bench_runs(mode, clear=True)
        if not runs or runs[0].recording is None:
            return None
        run = runs[0]
        w = run.window(self.settle_s)
        return run, run.recording.t[w], run.recording.commanded[w]

    def world_runs(self) -> list[ScenarioRun]:
        return [r for r in self.runs.values() if not r.scenario.is_bench]
