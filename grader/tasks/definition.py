"""The task interface, declared once: what every task module exports as ``DEFINITION``.

A task is its spec (id, title, points, components with weights, tolerances, options:
grader.config.task_specs, from which the assignment schema, model and loader are made),
a description for the report, and a grade function from a :class:`TaskContext` to a
:class:`TaskResult`. The registry (grader.tasks.registry) registers each definition
once; a contract test runs over every registered one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from grader.config.task_specs import TASK_SPECS, TaskSpec
from grader.tasks.context import TaskContext
from grader.tasks.result import TaskResult


@dataclass(frozen=True)
class TaskDefinition:
    spec: TaskSpec
    #: one paragraph for the report: what the task checks, in the handout's terms
    description: str
    grade: Callable[[TaskContext], TaskResult]
    #: every finding code the task may give (besides the shared ones of the registry)
    codes: tuple[str, ...]

    @property
    def id(self) -> str:
        return self.spec.id

    @property
    def components(self) -> tuple[str, ...]:
        return tuple(self.spec.weights)


def define(task_id: str, description: str, grade: Callable[[TaskContext], TaskResult],
           codes: tuple[str, ...]) -> TaskDefinition:
    """The definition of ``task_id`` (its spec from grader.config.task_specs)."""
    return TaskDefinition(TASK_SPECS[task_id], description, grade, codes)
