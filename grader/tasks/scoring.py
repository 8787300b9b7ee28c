"""Turning component checks into a task score, the same way for every task.

Each task is a set of named components, each pass/fail, with relative weights from
the assignment. ``whole_share`` of the task's points is given only when every
component passes (the behaviour as a whole is right); the rest is shared among the
components by weight (partial credit, and it says which part is right). So one wrong
term costs at least ``whole_share`` of the task, and a student still sees the credit
for what works. A part that cannot be judged because what it builds on failed earns
at most what that earned (:meth:`Scorecard.not_judged`), and the whole share is then
given in proportion: no points for behaviour that was never shown.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from grader.tasks.context import ScenarioRun, TaskContext
from grader.tasks.result import Diagnostic, Figure, TaskResult
from grader.world.recording import MODE_NAMES

#: the codes the scoring itself gives, in any task: notes on prerequisites and parts
#: not judged, and the shared opening's (grader.tasks.scoring.Scorecard.opening)
SHARED_CODES: tuple[str, ...] = ("prerequisite_failed", "not_judged", "no_mode_transition",
                                 "no_motion")

#: controller ending -> diagnostic code
ENDING_CODES = {
    "error": "controller_error",
    "timeout": "controller_timeout",
    "exited_early": "controller_exited_early",
    "invalid_command": "invalid_command",
    "disk_limit": "controller_disk_limit",
}


@dataclass
class Scorecard:
    ctx: TaskContext
    description: str = ""
    diagnostics: list[Diagnostic] = field(default_factory=list)
    metrics: dict[str, Any] = field(default_factory=dict)
    figures: list[Figure] = field(default_factory=list)
    #: component name -> credit in [0, 1]: 1 passed, 0 failed, in between for a part
    #: not judged, which earns what the part it depends on earned
    components: dict[str, float] = field(default_factory=dict)
    #: points taken off regardless of the components (advisory penalties)
    penalty: float = 0.0

    def _known(self, name: str) -> None:
        if name not in self.ctx.config.weights:
            raise KeyError(f"task {self.ctx.config.id} has no component {name!r}")

    def check(self, name: str, passed: bool, diagnostic: Diagnostic | None = None) -> bool:
        """Record component ``name`` (checked again, e.g. per world: all must pass).

        A component of weight 0 is advisory: it is reported (its diagnostic as "info",
        saying it carries no points) but does not count toward the score or the status.
        """
        self._known(name)
        self.components[name] = min(self.components.get(name, 1.0), 1.0 if passed else 0.0)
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
        """False (and ``name`` not judged, with a note) if one of ``prerequisites`` failed.

        ``what`` says what in this component the failed task decides, e.g. "how the
        robot swims". Used for closed-loop components whose outcome a prerequisite's
        mistake already decides: the mistake costs its points where it is checked, and
        this part earns what the failed prerequisite earned (see :meth:`not_judged`).
        """
        failed = [p for p in prerequisites if p in self.ctx.failed_prerequisites]
        if not failed:
            return True
        names = ", ".join(failed)
        self.not_judged(name, f"'{name}' is not judged: it depends on {what}, which "
                              f"{names} grades and did not pass; fix {names} first.",
                        self.ctx.earned(failed))
        return False

    def not_judged(self, name: str, reason: str, credit: float) -> None:
        """Component ``name`` cannot be judged because what it builds on failed.

        It earns ``credit`` (the share of its points that the part it depends on
        earned: a prerequisite task's score fraction, or 0 when it depends on a
        component of this task that failed), never more: no points for behaviour that
        was never shown, and no second charge for a mistake graded elsewhere.
        """
        self._known(name)
        credit = float(min(max(credit, 0.0), 1.0))
        if name in self.metrics.get("not_judged", {}):
            credit = min(credit, self.components.get(name, credit))
        self.components[name] = min(self.components.get(name, 1.0), credit)
        said = self.metrics.setdefault("not_judged", {}).get(name)
        self.metrics["not_judged"][name] = reason
        if said != reason:  # once per reason (a part may be checked in several runs)
            self.diagnostics.append(Diagnostic("not_judged", reason, severity="info",
                                               measured={"component": name,
                                                         "credit": round(credit, 4)}))

    def opening(self, mode: int, columns: slice, nothing_moves: str
                ) -> tuple[ScenarioRun, np.ndarray, np.ndarray] | None:
        """The opening every bench task shares: the clear bench run in ``mode``, its times
        and commands after the settling time; None (every component failed, with
        ``no_mode_transition`` or ``no_motion``) when there is none or when the
        ``columns`` judged do not move (RMS below the assignment's one ``no_motion_rad``).
        """
        bench = self.ctx.clear_bench(mode)
        name = MODE_NAMES[mode]
        if bench is None:
            self.fail_all(Diagnostic(
                "no_mode_transition",
                f"No bench run was in {name} mode with nothing in sight: the controller never "
                f"used its {name} expressions although the GPS elevation said {name}."))
            return None
        run, _t, cmd = bench
        self.metrics["scenario"] = run.name
        motion = float(np.max(np.std(cmd[:, columns], axis=0))) if len(cmd) else 0.0
        self.metrics["motion_rms_rad"] = round(motion, 4)
        threshold = self.ctx.assignment.grading.no_motion_rad
        if motion < threshold:
            self.fail_all(Diagnostic("no_motion", nothing_moves,
                                     measured={"motion_rms_rad": round(motion, 4)},
                                     expected={"min_motion_rms_rad": threshold}))
            return None
        return bench

    def add(self, diagnostic: Diagnostic) -> None:
        self.diagnostics.append(diagnostic)

    def fail_all(self, diagnostic: Diagnostic) -> TaskResult:
        """Nothing to judge (e.g. no motion): every component fails with one diagnostic."""
        self.diagnostics.append(diagnostic)
        for name in self.ctx.config.weights:
            self.components[name] = 0.0
        return self.result()

    def result(self) -> TaskResult:
        cfg = self.ctx.config
        judged = {k: v for k, v in self.components.items() if cfg.weights.get(k, 0) > 0}
        total_w = sum(cfg.weights[k] for k in judged)
        share = self.ctx.assignment.grading.whole_share
        if not judged or total_w <= 0:
            score = 0.0
        else:
            shown = sum(cfg.weights[k] * c for k, c in judged.items()) / total_w
            score = cfg.points * (1 - share) * shown
            # the whole share: only when no part that was judged failed, in proportion to
            # what was shown
            unjudged = self.metrics.get("not_judged", {})
            if all(c > 0 or k in unjudged for k, c in judged.items()):
                score += cfg.points * share * shown
        score = max(0.0, score - self.penalty)
        complete = bool(judged) and all(c >= 1.0 for c in judged.values())
        if complete and self.penalty == 0:
            status = "passed"
        elif score <= 0:
            status = "failed"
        else:
            status = "partial"
        if self.ctx.failed_prerequisites:
            self.metrics["failed_prerequisites"] = list(self.ctx.failed_prerequisites)
        said = any(d.code == "prerequisite_failed" for d in self.diagnostics)
        if self.ctx.failed_prerequisites and status != "passed" and not said:
            pre = ", ".join(self.ctx.failed_prerequisites)
            self.diagnostics.append(Diagnostic(
                "prerequisite_failed",
                f"This task builds on {pre}, which did not pass: fix {pre} first, "
                "then look at this task again.",
                severity="info",
                measured={"failed_prerequisites": list(self.ctx.failed_prerequisites)},
            ))
        comp_metrics = {}
        for k, credit in self.components.items():
            w = cfg.weights.get(k, 0)
            points = cfg.points * (1 - share) * w / total_w if total_w else 0.0
            verdict = ("passed" if credit >= 1.0 else "not judged"
                       if k in self.metrics.get("not_judged", {}) else "failed")
            if w <= 0:
                verdict = f"{verdict} (advisory)"
            comp_metrics[k] = {
                "passed": credit >= 1.0,
                "verdict": verdict,
                "points": round(points, 4),
                "earned": round(points * credit, 4),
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
