"""``salamander-grader scenarios``: list what ``run --scenario`` accepts.

The lookup of a scenario name lives here, in :func:`find_scenario`, so that the YAML
scenario files can replace the plain world names without touching ``run``.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import Any

#: simulated seconds of a run when neither the scenario nor ``--duration`` says
DEFAULT_DURATION_S = 20.0


@dataclass(frozen=True)
class Scenario:
    """What ``run`` needs to know of a scenario."""

    name: str
    description: str
    world: str
    duration_s: float = DEFAULT_DURATION_S
    sensor_script: Any = None


class UnknownScenario(LookupError):
    """A scenario name that is not known; the message lists the known ones."""


def list_scenarios() -> list[Scenario]:
    from grader.world.worlds import WORLDS

    return [Scenario(spec.name, spec.description, spec.name) for spec in WORLDS.values()]


def find_scenario(name: str) -> Scenario:
    for scenario in list_scenarios():
        if scenario.name == name:
            return scenario
    known = ", ".join(s.name for s in list_scenarios())
    raise UnknownScenario(f"unknown scenario {name!r}; known scenarios: {known}")


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "scenarios", help="list the scenarios, one line of description each",
        description="List the scenarios that `salamander-grader run --scenario` accepts.")
    return parser


def run(args: argparse.Namespace) -> int:
    scenarios = list_scenarios()
    width = max(len(s.name) for s in scenarios)
    for s in scenarios:
        print(f"{s.name:<{width}}  {s.description}")
    return 0
