"""Task id -> grading function. The ids are fixed (see grader.config.task_specs)."""

from __future__ import annotations

from collections.abc import Callable
from types import ModuleType

from grader.tasks import (
    amphibious_course,
    obstacle_avoidance,
    swim_body_wave,
    swim_legs,
    walk_body,
    walk_legs,
)
from grader.tasks.context import TaskContext
from grader.tasks.controller_notes import controller_notes
from grader.tasks.result import TaskResult
from grader.tasks.scoring import ending_result

_MODULES = {
    "swim_body_wave": swim_body_wave,
    "swim_legs": swim_legs,
    "walk_body": walk_body,
    "walk_legs": walk_legs,
    "obstacle_avoidance": obstacle_avoidance,
    "amphibious_course": amphibious_course,
}


def _graded(module: ModuleType) -> Callable[[TaskContext], TaskResult]:
    """The module's ``grade``, after the check every task shares: a run it needs that
    did not end normally makes the task an error, with the ending's code; then the
    notes on how the controller used the API (:mod:`grader.tasks.controller_notes`)."""
    def grade(ctx: TaskContext) -> TaskResult:
        ended = ending_result(ctx, module.DESCRIPTION)
        result = ended if ended is not None else module.grade(ctx)
        result.diagnostics.extend(controller_notes(ctx))  # notes only: no score changes
        return result

    return grade


TASKS: dict[str, Callable[[TaskContext], TaskResult]] = {
    tid: _graded(module) for tid, module in _MODULES.items()
}
