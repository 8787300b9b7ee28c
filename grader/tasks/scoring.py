"""Turning component checks into a task score, the same way for every task.

Each task is a set of named components, each pass/fail, with relative weights from
the assignment. ``whole_share`` of the task's points is given only when every
component passes (the behaviour as a whole is right); the rest is shared among the
components by weight (partial credit, and it says which part is right). So one wrong
term costs at least ``whole_share`` of the task, and a student still sees the credit
for what works.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from grader.tasks.context import TaskContext
from grader.tasks.result import Diagnostic, Figure, TaskResult

#: controller ending -> diagnostic code
ENDING_CODES = {
    "error": "controller_error",
    "timeout": "controller_timeout",
    "exited_early": "controller_exited_early",
    "invalid_command": "invalid_command",
}


@dataclass
class Scorecard:
    ctx: TaskContext
    description: str = ""
    diagnostics: list[Diagnostic] = field(default_factory=list)
    metrics: dict[str, Any] = field(default_factory=dict)
    figures: list[Figure] = field(default_factory=list)
    components: dict[str, bool] = field(default_factory=dict)
    #: points taken off regardless of the components (advisory penalties)
    penalty: float = 0.0

    def check(self, name: str, passed: bool, diagnostic: Diagnostic | None = None) -> bool:
        """Record component ``name`` (checked again, e.g. per world: all must pass).

        A component of weight 0 is advisory: it is reported (its diagnostic as "info",
        saying it carries no points) but does not count toward the score or the status.
        """
        if name not in self.ctx.config.weights:
            raise KeyError(f"task {self.ctx.config.id} has no component {name!r}")
        self.components[name] = self.components.get(name, True) and bool(passed)
        if not passed and diagnostic is not None:
            if self.ctx.config.weights[name] <= 0:
                # said first, so that a one-line summary reads as advice, not a fault
                diagnostic = replace(
                    diagnostic, severity="info",
                    message=f"Advisory, no points ('{name}' has weight 0 in "
                    f"assignment.yaml): {diagnostic.message}")
            self.diagnostics.append(diagnostic)
        return bool(passed)

    def judged_unless_failed(self, name: str, prerequisites: tuple[str, ...],
                             what: str) -> bool:
        """False (and ``name`` left out, with a note) if one of ``prerequisites`` failed.

        ``what`` says what in this component the failed task decides, e.g. "how the
        robot swims". Used for closed-loop components whose outcome a prerequisite's
        mistake already decides: the mistake costs points where it is checked.
        """
        failed = [p for p in prerequisites if p in self.ctx.failed_prerequisites]
        if not failed:
            return True
        if name not in self.metrics.get("not_judged", {}):
            names = ", ".join(failed)
            self.not_judged(name, f"'{name}' is not judged: it depends on {what}, which "
                                  f"{names} grades and did not pass; fix {names} first.")
        return False

    def not_judged(self, name: str, reason: str) -> None:
        """Leave component ``name`` out of this task's score, saying why (an info note).

        Used when the behaviour it checks is already graded, and failed, in a
        prerequisite task: one mistake costs points in the one task that checks it.
        """
        if name not in self.ctx.config.weights:
            raise KeyError(f"task {self.ctx.config.id} has no component {name!r}")
        self.metrics.setdefault("not_judged", {})[name] = reason
        self.diagnostics.append(Diagnostic("not_judged", reason, severity="info",
                                           measured={"component": name}))

    def add(self, diagnostic: Diagnostic) -> None:
        self.diagnostics.append(diagnostic)

    def fail_all(self, diagnostic: Diagnostic) -> None:
        """Nothing to judge (e.g. no motion): every component fails with one diagnostic."""
        self.diagnostics.append(diagnostic)
        for name in self.ctx.config.weights:
            self.components.setdefault(name, False)

    def result(self) -> TaskResult:
        cfg = self.ctx.config
        judged = {k: v for k, v in self.components.items() if cfg.weights.get(k, 0) > 0}
        total_w = sum(cfg.weights[k] for k in judged)
        share = self.ctx.assignment.grading.whole_share
        if not judged or total_w <= 0:
            score = 0.0
        else:
            part = cfg.points * (1 - share)
            score = sum(part * cfg.weights[k] / total_w for k, ok in judged.items() if ok)
            if all(judged.values()):
                score += cfg.points * share
        score = max(0.0, score - self.penalty)
        n_ok = sum(judged.values())
        if judged and n_ok == len(judged) and self.penalty == 0:
            status = "passed"
        elif n_ok == 0 or score == 0:
            status = "failed"
        else:
            status = "partial"
        if self.ctx.failed_prerequisites and status != "passed":
            pre = ", ".join(self.ctx.failed_prerequisites)
            self.diagnostics.append(Diagnostic(
                "prerequisite_failed",
                f"This task builds on {pre}, which did not pass: fix {pre} first, "
                "then look at this task again.",
                severity="info",
                measured={"failed_prerequisites": list(self.ctx.failed_prerequisites)},
            ))
        comp_metrics = {}
        for k, ok in self.components.items():
            w = cfg.weights.get(k, 0)
            comp_metrics[k] = {
                "passed": ok,
                "points": round(cfg.points * (1 - share) * w / total_w, 4) if total_w else 0.0,
            }
        self.metrics["components"] = comp_metrics
        # what costs points first (the report's table shows the first diagnostic)
        rank = {"error": 0, "warning": 1, "info": 2}
        self.diagnostics.sort(key=lambda d: rank.get(d.severity, 1))
        return TaskResult(
            id=cfg.id,
            title=cfg.title,
            score=round(score, 6),
            max_score=cfg.points,
            status=status,
            diagnostics=self.diagnostics,
            metrics=self.metrics,
            figures=self.figures,
            description=self.description,
        )


def ending_result(ctx: TaskContext, description: str) -> TaskResult | None:
    """The "error" result when a run this task needs did not end normally, else None."""
    bad = [r for r in ctx.runs.values() if r.status != "ok"]
    if not bad:
        return None
    diags = [
        Diagnostic(
            ENDING_CODES.get(r.status, "controller_error"),
            f"{r.name}: {r.message or f'the controller ended ({r.status})'}",
            measured={"scenario": r.name, "status": r.status,
                      "sim_time_s": round(r.recording.duration_s, 3) if r.recording else 0.0},
        )
        for r in bad
    ]
    return TaskResult(
        id=ctx.config.id,
        title=ctx.config.title,
        score=0.0,
        max_score=ctx.config.points,
        status="error",
        diagnostics=diags,
        metrics={"scenarios_not_ok": [r.name for r in bad]},
        description=description,
    )
