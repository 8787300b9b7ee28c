"""What a task declares about itself: its points, components, tolerances and options.

Each task module (grader.tasks.*) declares one :class:`TaskSpec` in its ``DEFINITION``;
the assignment schema, model and loader (grader.config) are made from the registered
specs, so ``assignment.yaml`` holds only what an instructor overrides: an unknown key is
an error and every key left out takes the default declared here, with its meaning.
This module depends on nothing else in the grader, so that the configuration layer can
read the specs without the tasks' analysis code reading the configuration back.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

#: schema fragments the task modules' options share
NUMBER: dict[str, Any] = {"type": "number"}
NONNEGATIVE: dict[str, Any] = {"type": "number", "minimum": 0}


@dataclass(frozen=True)
class TaskOption:
    """A task-level key of ``assignment.yaml`` beyond points, weights and tolerances.

    Declared once, here: the schema takes ``schema``, the loader ``default`` and
    ``convert``, and ``check`` (given the value and the task's other options) says what
    is wrong with a value the schema cannot judge alone, or None.
    """

    default: Any
    schema: dict[str, Any]
    meaning: str
    convert: Callable[[Any], Any] = lambda v: v
    check: Callable[[Any, dict[str, Any]], str | None] = lambda v, options: None


@dataclass(frozen=True)
class TaskSpec:
    """A task's part of ``assignment.yaml``, with the defaults an assignment may override."""

    id: str
    title: str
    points: float
    #: component name -> relative weight of its share of the component points
    weights: dict[str, float]
    #: tolerance key -> (default, one-line meaning)
    tolerances: dict[str, tuple[float, str]]
    prerequisites: tuple[str, ...] = ()
    #: the task's own keys beyond points, weights and tolerances
    options: dict[str, TaskOption] = field(default_factory=dict)
    #: the parts only a world (closed-loop, not bench) run can show; a scenario set that
    #: gives them weight must have a world scenario feeding the task
    world_parts: tuple[str, ...] = ()
    #: component name -> what the part checks, in the handout's terms (the rubric's words)
    part_meanings: dict[str, str] = field(default_factory=dict)
