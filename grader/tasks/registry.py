"""Task id -> grading function. The ids are fixed (see grader.config.task_specs)."""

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
from grader.tasks.result import TaskResult

TASKS: dict[str, Callable[[TaskContext], TaskResult]] = {
    "swim_body_wave": swim_body_wave.grade,
    "swim_legs": swim_legs.grade,
    "walk_body": walk_body.grade,
    "walk_legs": walk_legs.grade,
    "obstacle_avoidance": obstacle_avoidance.grade,
    "amphibious_course": amphibious_course.grade,
}

DESCRIPTIONS: dict[str, str] = {
    "swim_body_wave": swim_body_wave.DESCRIPTION,
    "swim_legs": swim_legs.DESCRIPTION,
    "walk_body": walk_body.DESCRIPTION,
    "walk_legs": walk_legs.DESCRIPTION,
    "obstacle_avoidance": obstacle_avoidance.DESCRIPTION,
    "amphibious_course": amphibious_course.DESCRIPTION,
}
