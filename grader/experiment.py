"""Cause by experiment: a failed world part run again with one term of the commands replaced.

When a world part of a task fails while every bench part of that task passes, the bench
says the term the task grades is right, so the cause is elsewhere in the commands. The
world run is repeated with one term of what the controller sends replaced by the grader
(:data:`REPLACEMENTS`: its constant offset with nothing in sight removed, its legs
replaced by the handout's), through the episode's declared seam
(grader.episode.TargetTransform); the physics knows nothing of it. If the part passes
then, the finding names the replacement and what the robot did with it ("with no offset
when nothing is in sight your robot swims +0.24 body lengths/s"). At most
:data:`MAX_RUNS` such runs per grading, only on failures, so a passing controller costs
nothing. Deterministic: the same controller and scenario give the same experiment.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from grader.analysis.waveform import fit_body
from grader.tasks.context import BODY, LEGS, ScenarioRun, TaskContext
from grader.tasks.registry import TASK_SPECS as TASKS_SPECS
from grader.tasks.result import Cause, Diagnostic, TaskResult
from grader.world.recording import SWIM, WALK

#: the most experiment runs per grading
MAX_RUNS = 3
#: a constant offset below this (rad) is no term worth replacing
MIN_OFFSET_RAD = 0.02

Transform = Callable[[np.ndarray, Any], np.ndarray]


@dataclass(frozen=True)
class Replacement:
    """One term of the commands the grader may replace, and when it is worth trying."""

    name: str
    #: how the finding says it: "with no offset when nothing is in sight"
    says: str
    #: the transform for this controller, or None when the term is not there to replace
    make: Callable[[TaskContext], Transform | None]
    #: what it changes: "body" (pointless in a world whose fixture holds the body) or "legs"
    touches: str = "body"


def _mode_of(readings: Any, water_level: float) -> int:
    if readings is None:
        return WALK
    return SWIM if float(readings.gps[2]) < water_level - 0.015 else WALK


def _no_offset(ctx: TaskContext) -> Transform | None:
    """The body's constant offset on the clear bench, taken off while nothing is in sight."""
    offsets: dict[int, np.ndarray] = {}
    for mode in (SWIM, WALK):
        bench = ctx.clear_bench(mode)
        if bench is None:
            continue
        _run, t, cmd = bench
        got = fit_body(t, cmd[:, BODY]).offsets
        if float(np.max(np.abs(got))) >= MIN_OFFSET_RAD:
            offsets[mode] = got
    if not offsets:
        return None
    open_reading = ctx.open_eye_reading()
    level = ctx.assignment.constants.WATER_LEVEL

    def transform(targets: np.ndarray, readings: Any) -> np.ndarray:
        if readings is None or min(readings.ds_left, readings.ds_right) < open_reading - 1e-9:
            return targets
        offset = offsets.get(_mode_of(readings, level))
        if offset is None:
            return targets
        out = targets.copy()
        out[BODY] = out[BODY] - offset
        return out
    return transform


def _handout_legs(ctx: TaskContext) -> Transform | None:
    """The legs the handout's: parked backward in swim mode, the trot in walk mode, on the
    handout's phase (time-based: the controller's own is not known)."""
    c = ctx.assignment.constants
    level = c.WATER_LEVEL
    trot = np.array([0.0, math.pi, math.pi, 0.0])

    def transform(targets: np.ndarray, readings: Any) -> np.ndarray:
        t = 0.0 if readings is None else float(readings.time)
        phase = -2 * math.pi * c.FREQUENCY * t
        out = targets.copy()
        if _mode_of(readings, level) == SWIM:
            out[LEGS] = phase - math.fmod(phase, 2 * math.pi)
        else:
            out[LEGS] = phase + trot
        return out
    return transform


#: every replacement the grader may make, in the order they are tried
REPLACEMENTS: dict[str, Replacement] = {
    "no_offset": Replacement("no_offset", "with no offset when nothing is in sight", _no_offset),
    "handout_legs": Replacement("handout_legs", "with the handout's legs", _handout_legs,
                                "legs"),
}

#: task -> its world parts, each with the replacements worth trying (in order), the
#: finding codes that part gives, and how its outcome is said
PLANS: dict[str, dict[str, tuple[tuple[str, ...], tuple[str, ...]]]] = {
    "swim_body_wave": {"swims_forward": (("no_offset", "handout_legs"),
                                         ("slow_swim", "swims_backward"))},
    "walk_legs": {"walks_forward": (("no_offset", "handout_legs"),
                                    ("slow_walk", "walks_backward"))},
    "obstacle_avoidance": {"world_avoids_walls": (("no_offset", "handout_legs"),
                                                  ("wall_contact", "no_motion"))},
}


def _outcome(part: str, run: ScenarioRun, result: TaskResult) -> str:
    """What the robot did in the experiment's run, in the finding's terms."""
    speed = run.summary.get("forward_speed_bl_s")
    if part in ("swims_forward", "walks_forward") and speed is not None:
        verb = "swims" if part == "swims_forward" else "walks"
        return f"your robot {verb} {float(speed):+.2f} body lengths/s in {run.name}"
    contacts = result.metrics.get(f"{run.name}_wall_contact_steps")
    if contacts is not None:
        return f"your robot touches no wall in {run.name} ({contacts} steps in contact)"
    return f"the part passes in {run.name}"


@dataclass
class Experimenter:
    """Runs the experiments of one grading, within its budget."""

    run: Callable[[ScenarioRun, Transform], ScenarioRun]
    regrade: Callable[[str, dict[str, ScenarioRun]], TaskResult]
    budget: int = MAX_RUNS

    def explain(self, ctx: TaskContext, result: TaskResult) -> None:
        """Give the failed world parts of ``result`` the replacement that makes them pass."""
        plan = PLANS.get(result.id)
        components = result.metrics.get("components", {})
        if not plan or result.status == "passed" or not components:
            return
        world_parts = set(TASKS_SPECS[result.id].world_parts) | set(plan)
        bench_ok = all(c["passed"] for name, c in components.items()
                       if name not in world_parts and ctx.config.weights.get(name, 0) > 0)
        if not bench_ok:
            return
        for part, (tries, codes) in plan.items():
            if components.get(part, {}).get("passed", True):
                continue
            finding = next((d for d in result.diagnostics if d.code in codes), None)
            if finding is None:
                continue
            self._try(ctx, result, part, tries, finding)

    def _try(self, ctx: TaskContext, result: TaskResult, part: str, tries: tuple[str, ...],
             finding: Diagnostic) -> None:
        worlds = [r for r in ctx.world_runs() if r.recording is not None and r.recording.n]
        if not worlds:
            return
        world = worlds[0]
        for name in tries:
            replacement = REPLACEMENTS[name]
            if replacement.touches == "body" and world.scenario.hold_body == "always":
                continue  # the fixture holds the body straight there: nothing would change
            transform = replacement.make(ctx)
            if transform is None or self.budget <= 0:
                continue
            self.budget -= 1
            changed = self.run(world, transform)
            runs = {**ctx.runs, world.name: changed}
            again = self.regrade(result.id, runs)
            if again.metrics.get("components", {}).get(part, {}).get("passed"):
                said = f"{replacement.says.capitalize()} {_outcome(part, changed, again)}"
                finding.cause = Cause("experiment", f"{said}: that term is the cause.", {
                    "replacement": name, "scenario": world.name, "part": part,
                    "summary": {k: changed.summary.get(k) for k in (
                        "forward_speed_bl_s", "distance_m") if k in changed.summary}})
                finding.message = f"{finding.message} {said}."
                return
