"""Every task, registered once: task id -> its definition, its spec and its graded function.

Each task module exports one :class:`~grader.tasks.definition.TaskDefinition` as
``DEFINITION``; adding a task is one new module and one line here. The order here is the
rubric's (the handout's) order. The assignment's schema, model and loader
(grader.config) read :data:`TASK_SPECS`.
"""

from __future__ import annotations

from collections.abc import Callable

from grader.tasks import (
    amphibious_course,
    obstacle_avoidance,
    swim_body_wave,
    swim_legs,
    walk_body,
    walk_legs,
)
from grader.tasks.context import TaskContext
from grader.tasks.controller_notes import NOTE_CODES, controller_notes
from grader.tasks.definition import TaskDefinition
from grader.tasks.result import TaskResult
from grader.tasks.scoring import ENDING_CODES, SHARED_CODES, ending_result
from grader.tasks.spec import TaskSpec

DEFINITIONS: dict[str, TaskDefinition] = {
    d.id: d for d in (
        swim_body_wave.DEFINITION,
        swim_legs.DEFINITION,
        walk_body.DEFINITION,
        walk_legs.DEFINITION,
        obstacle_avoidance.DEFINITION,
        amphibious_course.DEFINITION,
    )
}
#: each task's part of ``assignment.yaml``, in rubric order
TASK_SPECS: dict[str, TaskSpec] = {tid: d.spec for tid, d in DEFINITIONS.items()}
TASK_IDS: tuple[str, ...] = tuple(DEFINITIONS)

#: the codes every task may give: the controller's endings and the scoring notes
COMMON_CODES: tuple[str, ...] = (*ENDING_CODES.values(), *SHARED_CODES, *NOTE_CODES)


def _graded(definition: TaskDefinition) -> Callable[[TaskContext], TaskResult]:
    """The definition's ``grade``, after the check every task shares: a run it needs that
    did not end normally makes the task an error, with the ending's code; then the
    notes on how the controller used the API (:mod:`grader.tasks.controller_notes`)."""
    def grade(ctx: TaskContext) -> TaskResult:
        ended = ending_result(ctx, definition.description)
        result = ended if ended is not None else definition.grade(ctx)
        result.diagnostics.extend(controller_notes(ctx))  # notes only: no score changes
        return result

    return grade


TASKS: dict[str, Callable[[TaskContext], TaskResult]] = {
    tid: _graded(d) for tid, d in DEFINITIONS.items()
}
