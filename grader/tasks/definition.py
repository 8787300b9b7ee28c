"""The task interface, declared once: what every task module exports as ``DEFINITION``.

A task is its spec (id, title, points, components with weights, tolerances, options:
:mod:`grader.tasks.spec`, from which the assignment schema, model and loader are made), a
description for the report, a grade function from a :class:`TaskContext` to a
:class:`TaskResult`, and the finding codes it may give. The registry
(:mod:`grader.tasks.registry`) registers each definition once; a contract test
(tests/tasks/test_task_contract.py) runs over every registered one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from grader.tasks.context import TaskContext
from grader.tasks.result import TaskResult
from grader.tasks.spec import TaskSpec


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
