"""A graded submission, as the report writers receive it.

``grader.grading.grade()`` builds one :class:`GradeReport` per controller; every writer
in ``grader.reports`` (console, JSON, HTML, JUnit, Gradescope) renders it and nothing
else. The dict form (:meth:`GradeReport.to_dict`) *is* the ``check --json`` contract,
so ``grades.json`` of a batch and a single ``check --json`` agree.

What the builder (``grading.grade``) fills in:

* ``controller``: the path or name of the graded file, as the user gave it.
* ``tasks``: one :class:`~grader.tasks.result.TaskResult` per task, in rubric order,
  with ``figures`` and ``description`` filled for the HTML report.
* ``score`` / ``max_score``: leave ``None`` to have them summed from ``tasks``. For an
  ungradable submission pass ``max_score`` (the rubric total) and leave ``tasks`` empty
  or with status "error"; ``score`` is then 0.
* ``gradable`` / ``reason``: ``gradable=False`` only when nothing could be measured
  (syntax error, missing file, no Robot built...): that is *not* a 0, and ``reason`` says
  why in words for the student.
* ``scenarios``: one run summary dict per scenario, as ``run --json`` writes it
  (scenario, sim_time_s, wall_time_s, realtime_factor, body_length_m,
  forward_speed_bl_s, distance_m, yaw_rate_deg_s, final_position, mode_time_s,
  wall_contacts, controller_status, controller_message). Unknown extra keys are kept.
* ``assignment``: the handout constants used (CONTROL_STEP, FREQUENCY, ...).
* ``seeds``: scenario name -> seed, so that a run can be reproduced.
* ``replays``: scenario name -> path of an animated GIF (``--replays``); never in JSON.
* ``wall_time_s``: the whole grading's wall time.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from grader import __version__
from grader.reports.plain import to_plain
from grader.tasks.result import Cause, Diagnostic, TaskResult

#: Keys of the JSON form, in the order they are written (deterministic output).
JSON_KEYS: tuple[str, ...] = (
    "controller",
    "score",
    "max_score",
    "gradable",
    "reason",
    "tasks",
    "scenarios",
    "assignment",
    "seeds",
    "grader_version",
    "wall_time_s",
    "language",
    "build",
)


@dataclass
class GradeReport:
    """Everything known about one graded submission. See the module docstring."""

    controller: str
    tasks: list[TaskResult] = field(default_factory=list)
    gradable: bool = True
    reason: str = ""
    score: float | None = None
    max_score: float | None = None
    scenarios: list[dict[str, Any]] = field(default_factory=list)
    assignment: dict[str, Any] = field(default_factory=dict)
    seeds: dict[str, int] = field(default_factory=dict)
    replays: dict[str, Path] = field(default_factory=dict)
    grader_version: str = __version__
    wall_time_s: float = 0.0
    #: the controller's language, by its runtime ("python", "c")
    language: str = "python"
    #: what building it said (a compiled language): ``notes``, one line per compiler
    #: warning, and ``output``, the compiler's whole output when it did not compile
    build: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.max_score is None:
            self.max_score = float(sum(float(t.max_score) for t in self.tasks))
        if self.score is None:
            self.score = float(sum(float(t.score) for t in self.tasks)) if self.gradable else 0.0
        if not self.gradable and not self.reason:
            raise ValueError("an ungradable GradeReport needs a reason")

    @property
    def fraction(self) -> float:
        """Score as a fraction of the maximum (0 when the maximum is 0)."""
        return float(self.score) / float(self.max_score) if self.max_score else 0.0

    @property
    def degraded_sandbox(self) -> list[str]:
        """What of the sandbox did not hold in its runs (each sentence once, in order):
        the runs' ``confinement`` notes; [] when it was complete."""
        notes: list[str] = []
        for run in self.scenarios:
            for note in run.get("confinement") or []:
                if note not in notes:
                    notes.append(str(note))
        return notes

    def task(self, task_id: str) -> TaskResult:
        """The result of task ``task_id`` (KeyError naming the known ids otherwise)."""
        for t in self.tasks:
            if t.id == task_id:
                return t
        raise KeyError(f"no task {task_id!r}; tasks are {[t.id for t in self.tasks]}")

    def to_dict(self) -> dict[str, Any]:
        """The ``check --json`` form: plain JSON types, keys in :data:`JSON_KEYS` order."""
        data = {
            "controller": self.controller,
            "score": round(float(self.score), 4),
            "max_score": float(self.max_score),
            "gradable": self.gradable,
            "reason": self.reason,
            "tasks": [t.to_dict() for t in self.tasks],
            "scenarios": self.scenarios,
            "assignment": self.assignment,
            "seeds": self.seeds,
            "grader_version": self.grader_version,
            "wall_time_s": round(float(self.wall_time_s), 3),
            "language": self.language,
            "build": self.build,
        }
        return to_plain(data)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> GradeReport:
        """Rebuild from :meth:`to_dict` output (figures and replays are not in the JSON)."""
        tasks = [
            TaskResult(
                id=t["id"],
                title=t.get("title", t["id"]),
                score=float(t["score"]),
                max_score=float(t["max_score"]),
                status=t["status"],
                diagnostics=[
                    Diagnostic(
                        code=d["code"],
                        message=d.get("message", ""),
                        severity=d.get("severity", "error"),
                        measured=d.get("measured", {}) or {},
                        expected=d.get("expected", {}) or {},
                        cause=_cause_from_dict(d.get("cause")),
                    )
                    for d in t.get("diagnostics", [])
                ],
                metrics=t.get("metrics", {}) or {},
                description=t.get("description", ""),
            )
            for t in data.get("tasks", [])
        ]
        return cls(
            controller=data["controller"],
            tasks=tasks,
            gradable=bool(data.get("gradable", True)),
            reason=data.get("reason", "") or "",
            score=float(data["score"]),
            max_score=float(data["max_score"]),
            scenarios=list(data.get("scenarios", [])),
            assignment=dict(data.get("assignment", {})),
            seeds=dict(data.get("seeds", {})),
            grader_version=data.get("grader_version", __version__),
            wall_time_s=float(data.get("wall_time_s", 0.0)),
            language=data.get("language", "python") or "python",
            build=dict(data.get("build", {}) or {}),
        )


def _cause_from_dict(data: dict[str, Any] | None) -> Cause | None:
    """A finding's cause from its JSON form (``None`` where the finding has none)."""
    if not data:
        return None
    return Cause(kind=data["kind"], summary=data.get("summary", ""),
                 evidence=data.get("evidence", {}) or {})
