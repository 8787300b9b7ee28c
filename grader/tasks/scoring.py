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

from grader.analysis.median import median
from grader.analysis.mode_switch import FEATURE_TOL_RAD, command_modes, expected_modes
from grader.tasks.context import BODY_LIMIT_RAD, ScenarioRun, TaskContext
from grader.tasks.result import Cause, Diagnostic, Figure, TaskResult
from grader.world.recording import MODE_NAMES, MOTOR_NAMES, N_BODY, WALK

#: the codes the scoring itself gives, in any task: notes on prerequisites and parts
#: not judged, and the shared opening's (grader.tasks.scoring.Scorecard.opening)
SHARED_CODES: tuple[str, ...] = ("prerequisite_failed", "not_judged", "no_mode_transition",
                                 "no_motion", "motor_not_commanded", "commands_pinned", "not_shown")

#: where a finding stands in its task's list (see :meth:`Scorecard.result`): first what
#: makes the other measurements meaningless, then the bench terms, then what the worlds
#: show, then parts not shown for a cause measured elsewhere; notes that cost nothing last
ROOT, BENCH, WORLD, NOT_SHOWN = 0, 1, 2, 3
#: the codes that make every other measurement of a task meaningless: said first, alone
ROOT_CODES: frozenset[str] = frozenset({
    "no_mode_transition", "no_motion", "motor_not_commanded", "commands_pinned"})
#: a command row this share of the time at the joint limit is pinned there
PINNED_SHARE = 0.95
#: the share of a bench run's rows whose commands must show its mode, else the controller
#: never entered it
MODE_SHARE = 0.5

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
    #: id(diagnostic) -> its stage (ROOT, BENCH, WORLD, NOT_SHOWN) for the order of findings
    stages: dict[int, int] = field(default_factory=dict)
    #: component -> the codes of the findings it failed with
    part_findings: dict[str, list[str]] = field(default_factory=dict)
    #: component -> the failed prerequisite tasks it was charged to (judge, not_shown)
    follows_from: dict[str, list[str]] = field(default_factory=dict)

    def _world_part(self, name: str) -> bool:
        from grader.tasks.registry import TASK_SPECS  # the registry imports the tasks

        spec = TASK_SPECS.get(self.ctx.config.id)
        return spec is not None and name in spec.world_parts

    def _append(self, diagnostic: Diagnostic, stage: int) -> None:
        if diagnostic.code in ROOT_CODES and stage == BENCH:
            stage = ROOT
        self.stages[id(diagnostic)] = stage
        self.diagnostics.append(diagnostic)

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
            self.part_findings.setdefault(name, []).append(diagnostic.code)
            if self.ctx.config.weights[name] <= 0:
                # said first, so that a one-line summary reads as advice, not a fault
                diagnostic = replace(
                    diagnostic, severity="info",
                    message=f"Advisory, no points ('{name}' has weight 0 in "
                    f"assignment.yaml): {diagnostic.message}")
            self._append(diagnostic, WORLD if self._world_part(name) else BENCH)
        return bool(passed)

    def cause(self, tasks: list[str] | tuple[str, ...] = (),
              parts: list[str] | tuple[str, ...] = ()) -> Cause | None:
        """The ``prerequisite`` cause naming the failed prerequisite ``tasks`` and the
        failed ``parts`` of this task that a finding follows from (None when none failed),
        with the codes of their findings as evidence."""
        tasks = [t for t in tasks if t in self.ctx.failed_prerequisites]
        parts = [p for p in parts if self.components.get(p, 1.0) < 1.0]
        if not tasks and not parts:
            return None
        codes = {**{t: list(self.ctx.prerequisite_findings.get(t, [])) for t in tasks},
                 **{p: list(self.part_findings.get(p, [])) for p in parts}}
        said = []
        for what, found in codes.items():
            kind = "task" if what in tasks else "part"
            said.append(f"{kind} {what}" + (f" ({', '.join(found)})" if found else ""))
        return Cause("prerequisite", "It follows from " + " and ".join(said)
                     + ", which did not pass.",
                     {"tasks": tasks, "parts": parts, "findings": codes})

    def depends_credit(self, tasks: list[str] | tuple[str, ...] = (),
                       parts: list[str] | tuple[str, ...] = ()) -> float:
        """What a part that builds on ``tasks`` (prerequisites) and ``parts`` (of this task)
        earns when it is not shown: the least that any failed one of them earned."""
        failed = [t for t in tasks if t in self.ctx.failed_prerequisites]
        credit = self.ctx.earned(failed) if failed else 1.0
        for p in parts:
            credit = min(credit, self.components.get(p, 1.0))
        return credit

    def not_shown(self, name: str, why: str, tasks: tuple[str, ...] = (),
                  parts: tuple[str, ...] = ()) -> None:
        """World part ``name``: the run never reached the situation it tests (``why`` says
        what the run did instead, in numbers). It earns what the failed prerequisite
        ``tasks`` or failed ``parts`` of this task it builds on earned, its finding names
        them as its cause; with none of them failed it fails: nothing explains it."""
        cause = self.cause(tasks, parts)
        if cause is None:
            self.check(name, False, Diagnostic("not_shown", f"'{name}' is not shown: {why}",
                                               measured={"component": name}))
            return
        self.not_judged(name, f"'{name}' is not shown: {why} {cause.summary}",
                        self.depends_credit(tasks, parts), cause=cause)

    def judge(self, name: str, passed: bool, diagnostic: Diagnostic,
              tasks: tuple[str, ...] = (), parts: tuple[str, ...] = ()) -> bool:
        """Part ``name`` (of a world: reached in the run), judged on its own outcome.

        A failure that follows from a failed prerequisite of ``tasks`` or a failed part of
        ``parts`` (this task's) is charged where that cause is measured: the part earns
        what the cause earned, and its finding (its own code and numbers) names the cause.
        With no such cause it fails like any part.
        """
        if passed:
            return self.check(name, True)
        cause = self.cause(tasks, parts)
        if cause is None:
            return self.check(name, False, diagnostic)
        credit = float(min(max(self.depends_credit(tasks, parts), 0.0), 1.0))
        self._known(name)
        if cause.evidence.get("tasks"):
            self.follows_from.setdefault(name, []).extend(cause.evidence["tasks"])
        self.components[name] = min(self.components.get(name, 1.0), credit)
        reason = f"{diagnostic.message} {cause.summary}"
        if self.ctx.config.weights.get(name, 0) <= 0:
            reason = (f"Advisory, no points ('{name}' has weight 0 in assignment.yaml): "
                      + reason)
        self.metrics.setdefault("not_judged", {})[name] = reason
        costs = credit < 1.0 and self.ctx.config.weights.get(name, 0) > 0
        self.part_findings.setdefault(name, []).append(diagnostic.code)
        self._append(replace(diagnostic, message=reason, cause=cause,
                             severity="error" if costs else "info"),
                     WORLD if self._world_part(name) else BENCH)
        return False

    def not_judged(self, name: str, reason: str, credit: float,
                   cause: Cause | None = None, said: bool = False) -> None:
        """Component ``name`` cannot be judged because what it builds on failed.

        It earns ``credit`` (the share of its points that the part it depends on
        earned: a prerequisite task's score fraction, or 0 when it depends on a
        component of this task that failed), never more: no points for behaviour that
        was never shown, and no second charge for a mistake graded elsewhere. Its note is
        an error when it costs points (only errors cost points), else an info note;
        ``said``: no note (another part's note gives the same reason).
        """
        self._known(name)
        if cause is not None and cause.evidence.get("tasks"):
            self.follows_from.setdefault(name, []).extend(cause.evidence["tasks"])
        credit = float(min(max(credit, 0.0), 1.0))
        if name in self.metrics.get("not_judged", {}):
            credit = min(credit, self.components.get(name, credit))
        self.components[name] = min(self.components.get(name, 1.0), credit)
        said_elsewhere = said
        said = self.metrics.setdefault("not_judged", {}).get(name)
        self.metrics["not_judged"][name] = reason
        if said != reason and not said_elsewhere:  # once per reason (several runs)
            costs = credit < 1.0 and self.ctx.config.weights.get(name, 0) > 0
            self._append(Diagnostic("not_judged", reason,
                                    severity="error" if costs else "info",
                                    measured={"component": name,
                                              "credit": round(credit, 4)},
                                    cause=cause), NOT_SHOWN)

    def opening(self, mode: int, columns: slice, nothing_moves: str,
                commanded: slice | None = None
                ) -> tuple[ScenarioRun, np.ndarray, np.ndarray] | None:
        """The opening every bench task shares: the clear bench run in ``mode``, its times
        and commands after the settling time; None (every component failed, with the one
        finding that makes the rest meaningless) when there is none, when its commands are
        the other mode's (``no_mode_transition``), when the ``columns`` judged do not move
        (RMS below the assignment's one ``no_motion_rad``: ``no_motion``), when a motor of
        ``commanded`` (default ``columns``) is never given a target in any run
        (``motor_not_commanded``), or when a body joint among those sits at its limit all
        the run (``commands_pinned``).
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
        threshold = self.ctx.assignment.grading.no_motion_rad
        moving = bool(len(cmd)) and float(np.max(np.std(cmd, axis=0))) >= threshold
        if moving and self._wrong_mode(run, mode):
            return None
        silent = self.ctx.never_commanded(commanded or columns)
        if silent:
            names = [MOTOR_NAMES[j] for j in silent]
            self.fail_all(Diagnostic(
                "motor_not_commanded",
                f"{', '.join(names)} never received a target: in every run, whatever the "
                "mode, the phase or the eyes, their targets stayed exactly 0 while the other "
                "motors moved. The loop that sends target_angle[] to the motors "
                "(setPosition) must go over all ten motors, 0..9; look for one that stops "
                "early.",
                measured={"motors_never_commanded": names},
                expected={"motors_commanded": list(MOTOR_NAMES)}))
            return None
        motion = float(np.max(np.std(cmd[:, columns], axis=0))) if len(cmd) else 0.0
        self.metrics["motion_rms_rad"] = round(motion, 4)
        if motion < threshold:
            means = np.mean(cmd[:, columns], axis=0) if len(cmd) else np.zeros(1)
            held = float(np.max(np.abs(means)))
            # a shape that differs joint by joint (a frozen wave or gait, not one constant
            # bend): the expressions are there, what changes them with time is not
            if held >= threshold and float(np.ptp(means)) >= threshold:
                nothing_moves = (
                    f"The targets hold one shape all the run (up to {held:.2f} rad) and never "
                    f"change in {name} mode: the expressions are written, but nothing in them "
                    "changes with time. phase must change at every step (phase -= "
                    "FREQUENCY*2*pi*CONTROL_STEP/1000); an integer or floor division in that "
                    "product makes it 0.")
            self.fail_all(Diagnostic("no_motion", nothing_moves,
                                     measured={"motion_rms_rad": round(motion, 4)},
                                     expected={"min_motion_rms_rad": threshold}))
            return None
        pinned = self.pinned(cmd, commanded or columns)
        if pinned:
            self.fail_all(self.pinned_finding(run.name, cmd, pinned))
            return None
        return bench

    @staticmethod
    def pinned(cmd: np.ndarray, columns: slice) -> list[int]:
        """The body joints among ``columns`` whose commands sit at a joint limit in at
        least ``PINNED_SHARE`` of the rows (the wave cannot be measured on them)."""
        body = range(N_BODY)
        out = []
        for j in range(cmd.shape[1])[columns]:
            if j in body and len(cmd):
                at = np.abs(cmd[:, j]) >= BODY_LIMIT_RAD - 1e-6
                if float(np.mean(at)) >= PINNED_SHARE:
                    out.append(j)
        return out

    @staticmethod
    def pinned_finding(run: str, cmd: np.ndarray, pinned: list[int]) -> Diagnostic:
        values = [round(median(cmd[:, j]), 3) for j in pinned]
        names = [MOTOR_NAMES[j] for j in pinned]
        return Diagnostic(
            "commands_pinned",
            f"In {run} {', '.join(names)} stay at the joint limit (+-{BODY_LIMIT_RAD:.2f} rad; "
            f"median targets {values} rad) nearly all the run: the targets are beyond the "
            "joint's range, so the motors are clamped and no term of the wave or of the "
            "offset can be measured on them. Look for a term far too large (a gain, an "
            "amplitude, a constant bend) in those targets.",
            measured={"pinned_motors": names, "median_target_rad": values},
            expected={"joint_limit_rad": round(BODY_LIMIT_RAD, 4)})

    def _wrong_mode(self, run: ScenarioRun, mode: int) -> bool:
        """Whether the controller's commands in the bench run ``run`` (GPS scripted to
        ``mode``) are the other mode's nearly all the run; if so, the one finding."""
        rec = run.recording
        assert rec is not None
        w = run.window(self.ctx.settle_s)
        expected = expected_modes(rec.mode)
        modes, feature = command_modes(rec.commanded, expected,
                                       self.ctx.assignment.constants.WALK_BODY_PROFILE,
                                       FEATURE_TOL_RAD)
        share = float(np.mean(modes[w] == mode)) if len(modes[w]) else 1.0
        self.metrics["commands_in_mode_share"] = round(share, 3)
        if share >= MODE_SHARE:
            return False
        name = MODE_NAMES[mode]
        other = "swimming" if mode == WALK else "walking"
        z = median(rec.gps[w, 2]) if len(rec.gps[w]) else 0.0
        level = self.ctx.assignment.constants.WATER_LEVEL
        feature_said = ("the legs turn as in walking" if feature == "legs" and mode != WALK
                        else "the legs are parked as in swimming" if feature == "legs"
                        else "the body is a standing bend as in walking" if mode != WALK
                        else "the body is a travelling wave as in swimming")
        self.fail_all(Diagnostic(
            "no_mode_transition",
            f"In {run.name} the GPS elevation reads {z:+.3f} m (WATER_LEVEL = {level:g}), so "
            f"the given switch says {name.upper()}, yet {1 - share:.0%} of your commands "
            f"after {self.ctx.settle_s:g} s are the {other} ones ({feature_said}): the "
            f"controller never entered {name} mode, so none of its {name} expressions can "
            "be judged. Look at the mode switch: the elevation it reads (the GPS z value, "
            "index 2), the comparisons (== not =, < and > the right way), and a switch or if/else "
            "that falls through to the other mode.",
            measured={"commands_in_mode_share": round(share, 3), "gps_elevation_m": round(z, 4),
                      "judged_from": feature},
            expected={"mode": name, "min_share": MODE_SHARE}))
        return True

    def add(self, diagnostic: Diagnostic, stage: int = BENCH) -> None:
        self._append(diagnostic, stage)

    def fail_all(self, diagnostic: Diagnostic) -> TaskResult:
        """Nothing to judge (e.g. no motion): every component fails with one diagnostic."""
        self._append(diagnostic, ROOT)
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
        # said when a part of this task follows from a failed prerequisite: only then is
        # "fix it first" the right advice (a part judged on its own outcome is not)
        follows = {k: v for k, v in self.follows_from.items() if v}
        said = any(d.code == "prerequisite_failed" for d in self.diagnostics)
        if follows and status != "passed" and not said:
            pre = ", ".join(dict.fromkeys(t for ts in follows.values() for t in ts))
            parts = ", ".join(follows)
            self.diagnostics.append(Diagnostic(
                "prerequisite_failed",
                f"This task builds on {pre}, which did not pass, and {parts} "
                f"{'follows' if len(follows) == 1 else 'follow'} from it: fix {pre} first, "
                "then look at this task again.",
                severity="info",
                measured={"failed_prerequisites": list(self.ctx.failed_prerequisites),
                          "parts": list(follows)},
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
        # by cause (the report's table shows the first finding): what makes the rest
        # meaningless, the bench terms, the worlds, parts not shown; then the notes that
        # cost nothing (warnings, then info), each group in the order the task found them
        def rank(item: tuple[int, Diagnostic]) -> tuple[int, int]:
            k, d = item
            if d.severity != "error":
                return (NOT_SHOWN + (1 if d.severity == "warning" else 2), k)
            return (self.stages.get(id(d), BENCH), k)

        self.diagnostics[:] = [d for _, d in sorted(enumerate(self.diagnostics), key=rank)]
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
