"""The assignment and scenarios as typed, validated data (what the rest of the grader reads)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from grader.config.signals import EyesFunction, GpsFunction
from grader.world.robot_model import EYE_RANGE

#: the eyes' range (m): a scripted reading is a distance from 0 to this (the proto's
#: lookup table, grader.world.robot_model.EYE_RANGE). Graders take "nothing in sight" from
#: the scenarios' own readings (grader.tasks.context), not from this number: on land
#: Webots' eyes see the floor and read less.
EYE_RANGE_M = EYE_RANGE

#: who sees a task's result on Gradescope, in Gradescope's own words: ``visible`` (at
#: once), ``hidden`` (the staff only), ``after_due_date``, ``after_published`` (once
#: the grades are published)
VISIBILITIES: tuple[str, ...] = ("visible", "hidden", "after_due_date", "after_published")

@dataclass(frozen=True)
class Constants:
    """The handout's constants, under the handout's names."""

    CONTROL_STEP: int = 32
    FREQUENCY: float = 1.4
    SWIM_AMPL: float = 1.0
    WALK_AMPL: float = 0.6
    L: float = 5.0
    b: float = 1.0
    WATER_LEVEL: float = 0.0
    WALK_BODY_PROFILE: tuple[float, ...] = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0)

    @property
    def phase_step(self) -> float:
        """How much ``phase`` decreases per control step (rad)."""
        return 2 * math.pi * self.FREQUENCY * self.CONTROL_STEP / 1000.0

    def to_dict(self) -> dict[str, Any]:
        return {
            "CONTROL_STEP": self.CONTROL_STEP,
            "FREQUENCY": self.FREQUENCY,
            "SWIM_AMPL": self.SWIM_AMPL,
            "WALK_AMPL": self.WALK_AMPL,
            "L": self.L,
            "b": self.b,
            "WATER_LEVEL": self.WATER_LEVEL,
            "WALK_BODY_PROFILE": list(self.WALK_BODY_PROFILE),
        }


@dataclass(frozen=True)
class TaskConfig:
    id: str
    title: str
    points: float
    prerequisites: tuple[str, ...]
    weights: dict[str, float]
    tolerances: dict[str, float]
    #: the task's own options (declared in its module's spec, grader.tasks.spec), defaults filled in
    options: dict[str, Any] = field(default_factory=dict)
    #: who sees the task's result on Gradescope (one of :data:`VISIBILITIES`)
    visibility: str = "visible"

    def option(self, name: str) -> Any:
        """A task option's value; KeyError names the task for an undeclared one."""
        if name not in self.options:
            raise KeyError(f"task {self.id} has no option {name!r}")
        return self.options[name]


@dataclass(frozen=True)
class GradingOptions:
    #: seconds skipped at the start of every run before measuring (mode switch, transients)
    settle_s: float = 0.5
    #: share of a task's points given only when every component passes
    whole_share: float = 0.5
    #: commands moving less than this (rad, RMS about the mean) count as no motion
    no_motion_rad: float = 0.02


@dataclass(frozen=True)
class Assignment:
    path: Path
    constants: Constants
    grading: GradingOptions
    tasks: dict[str, TaskConfig]

    def max_score(self, task_ids: list[str] | tuple[str, ...] | None = None) -> float:
        """The most ``task_ids`` (all the tasks when None) can earn: the one maximum every
        report, gradebook row and Gradescope result states, graded or not."""
        wanted = self.tasks if task_ids is None else task_ids
        return float(sum(self.tasks[t].points for t in wanted))


@dataclass(frozen=True)
class SensorScriptConfig:
    """Scripted readings: ``eyes`` t -> (left, right) and ``gps`` t -> (x, y, z), or None."""

    eyes: EyesFunction | None = None
    gps: GpsFunction | None = None


@dataclass(frozen=True)
class StartPose:
    position: tuple[float, float, float]
    yaw_deg: float | None = None
    #: about the robot's own left axis, nose down positive: to stand it along a slope
    pitch_deg: float | None = None


@dataclass(frozen=True)
class Scenario:
    name: str
    path: Path
    world: str
    duration_s: float
    feeds: tuple[str, ...]
    description: str = ""
    seed: int = 0
    start: StartPose | None = None
    sensors: SensorScriptConfig | None = None
    #: resolved path of a recorded reference trace (CSV), if the scenario names one
    reference_trace: Path | None = None
    #: when the world's fixture holds the six body joints straight: "never", "walking"
    #: (while the GPS rule says walk) or "always". The handout's walking body makes
    #: walking chaotic, so world runs that judge the legs or the walk into the water
    #: hold it (see docs/grading.md).
    hold_body: str = "never"
    #: a scenario the students do not have (not one of the public set's files, byte for
    #: byte): its scripted values, positions and timings never reach their feedback
    hidden: bool = False

    @property
    def is_bench(self) -> bool:
        return self.world == "bench"


@dataclass(frozen=True)
class GradingConfig:
    """An assignment with the scenario set it is graded on."""

    assignment: Assignment
    scenarios: dict[str, Scenario]
    directory: Path

    def scenarios_for(self, task_ids: list[str] | tuple[str, ...]) -> list[Scenario]:
        """Scenarios feeding any of ``task_ids``, in name order."""
        wanted = set(task_ids)
        return [s for _, s in sorted(self.scenarios.items()) if wanted & set(s.feeds)]

    @property
    def hidden_scenarios(self) -> tuple[str, ...]:
        """Names of the scenarios the students do not have, in name order."""
        return tuple(name for name, s in sorted(self.scenarios.items()) if s.hidden)

    def tasks_fed_by_hidden(self) -> tuple[str, ...]:
        """Tasks any hidden scenario feeds, in rubric order: their findings may rest on
        what only the hidden scenario scripts."""
        fed = {t for s in self.scenarios.values() if s.hidden for t in s.feeds}
        return tuple(t for t in self.assignment.tasks if t in fed)
