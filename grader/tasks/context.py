"""What a task is given: the assignment, its own configuration and the runs it feeds on.

A :class:`ScenarioRun` is one scenario's outcome as plain data (the recording, the
controller's ending and the run summary); tasks never see PyBullet or the sandbox.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from grader.analysis.mode_switch import (
    FEATURE_TOL_RAD,
    command_modes,
    expected_modes,
    switches,
)
from grader.world.recording import N_BODY, N_MOTORS, SWIM, WALK, Recording
from grader.world.robot_model import BODY_JOINT_LIMIT, EYE_RANGE, LEG_BACKWARD

if TYPE_CHECKING:  # the configuration layer reads the tasks' specs: types only here
    from grader.config.model import Assignment, Scenario, TaskConfig

#: the columns of ``target_angle`` (and of every recorded command array), defined once:
#: the six body joints head to tail, then the four legs
BODY = slice(0, N_BODY)
LEGS = slice(N_BODY, N_MOTORS)
ALL_MOTORS = slice(0, N_MOTORS)
#: the body joints' limit (rad), as Webots reports it; the template clamps to it
BODY_LIMIT_RAD = BODY_JOINT_LIMIT
#: where the Webots sample parks its swimming legs: a quarter turn back from the
#: handout's 0 mod 2*pi (down in Webots), pointing backward
SAMPLE_PARK_RAD = LEG_BACKWARD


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

    def eye_readings(self, settle_s: float) -> np.ndarray:
        """The (left, right) readings after the settling time."""
        rec = self.recording
        if rec is None or rec.n == 0:
            return np.zeros((0, 2))
        return rec.eyes[self.window(settle_s)]


@dataclass
class TaskContext:
    assignment: Assignment
    config: TaskConfig
    #: every run feeding this task, by scenario name (name order)
    runs: dict[str, ScenarioRun]
    #: prerequisite task ids that did not pass
    failed_prerequisites: list[str] = field(default_factory=list)
    #: prerequisite task id -> the share of its points it earned (0..1)
    prerequisite_credit: dict[str, float] = field(default_factory=dict)
    #: failed prerequisite task id -> the codes of its findings that cost points, in order
    prerequisite_findings: dict[str, list[str]] = field(default_factory=dict)
    #: every run of this check, fed to this task or not, by scenario name: what the
    #: controller did elsewhere tells a motor it never commands from one it holds still
    all_runs: dict[str, ScenarioRun] = field(default_factory=dict)

    def never_commanded(self, columns: slice) -> list[int]:
        """The motors among ``columns`` whose target is exactly 0 in every row of every run
        (the value a motor keeps when ``setPosition`` is never called for it), while other
        motors move with nothing in sight (the controller's phase runs: a frozen phase
        leaves motors at 0 that are commanded). Empty too when the runs are not in both
        modes (legs held at 0 in swim mode by a phase kept in [0, 2*pi) are right; in walk
        mode they must turn)."""
        shown = [r for r in (self.all_runs or self.runs).values()
                 if r.recording is not None and r.recording.n]
        if {r.main_mode(self.settle_s) for r in shown} != {SWIM, WALK}:
            return []
        cmd = np.concatenate([r.recording.commanded for r in shown])
        zero = np.all(cmd == 0.0, axis=0)
        # on a stand in one mode with nothing in sight, only the phase moves the commands
        clear = [r for r in shown if r.scenario.is_bench and self.eyes_clear(r)
                 and len(set(r.recording.mode[r.window(self.settle_s)].tolist())) == 1]
        threshold = self.assignment.grading.no_motion_rad
        phase_runs = any(
            bool(np.any(np.std(r.recording.commanded[r.window(self.settle_s)][:, ~zero],
                               axis=0) >= threshold))
            for r in clear if len(r.recording.commanded[r.window(self.settle_s)]))
        if not phase_runs:
            return []
        return [j for j in range(N_MOTORS)[columns] if zero[j]]

    def earned(self, task_ids: list[str] | tuple[str, ...]) -> float:
        """The smallest share of its points any of ``task_ids`` earned (0 if unknown)."""
        return min((self.prerequisite_credit.get(t, 0.0) for t in task_ids), default=1.0)

    @property
    def settle_s(self) -> float:
        return self.assignment.grading.settle_s

    def open_eye_reading(self) -> float:
        """What an eye reads with nothing in sight in this task's bench runs.

        Taken from the scenarios, not assumed: the largest reading any bench run scripts
        (on the stand the eyes read what the scenario says, and a scenario shows "nothing
        in sight" as the eyes' open-space reading). Eyes at or above it see nothing.
        """
        readings = [float(np.max(r.eye_readings(0.0))) for r in self.runs.values()
                    if r.scenario.is_bench and len(r.eye_readings(0.0))]
        return max(readings) if readings else EYE_RANGE

    def eyes_clear(self, run: ScenarioRun) -> bool:
        """Whether both eyes read the open-space reading throughout the run's window."""
        eyes = run.eye_readings(self.settle_s)
        return bool(len(eyes)) and bool(np.all(eyes >= self.open_eye_reading() - 1e-9))

    def bench_runs(self, mode: int, *, clear: bool | None = None) -> list[ScenarioRun]:
        """Bench runs in ``mode``; ``clear`` selects by whether nothing is in sight."""
        out = []
        for run in self.runs.values():
            if not run.scenario.is_bench or run.main_mode(self.settle_s) != mode:
                continue
            if clear is not None and self.eyes_clear(run) != clear:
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

    def mode_flips(self, run: ScenarioRun) -> int:
        """How often the commands of a run change mode after its first second (0 for a
        controller that keeps to one mode, as the sample's switch does afloat): a
        changed mode switch that chatters shows here, and what the run shows then is the
        switch (judged in amphibious_course), not the part a task looks for."""
        rec = run.recording
        if rec is None or rec.n < 4:
            return 0
        modes, _ = command_modes(rec.commanded, expected_modes(rec.mode),
                                 self.assignment.constants.WALK_BODY_PROFILE, FEATURE_TOL_RAD)
        start = max(int(np.searchsorted(rec.t, rec.t[0] + 1.0)), 2)
        return len(switches(modes, rec.t, rec.gps[:, 2], min_rows=1, start=start))

    def world_runs(self) -> list[ScenarioRun]:
        return [r for r in self.runs.values() if not r.scenario.is_bench]
