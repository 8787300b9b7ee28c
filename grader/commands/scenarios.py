"""``salamander-grader scenarios``: list what ``run --scenario`` and ``run --world`` accept.

A *scenario* is one of the graded runs of ``check`` (a file in the scenario folder):
its world, start pose, duration, scripted sensors and fixture, exactly as ``check``
runs it. A *world* is a plain arena (``run --world``): the robot at the world's own
start, nothing scripted, nothing held, for watching a controller freely. The lookup of
both lives here, in :func:`find_scenario` and :func:`find_world`.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import Any

#: simulated seconds of a free run in a world when ``--duration`` does not say
DEFAULT_DURATION_S = 20.0


@dataclass(frozen=True)
class Scenario:
    """What ``run`` needs to know of a scenario or a world."""

    name: str
    description: str
    #: a world name or a ``WorldSpec`` (with the scenario's start pose)
    world: Any
    duration_s: float = DEFAULT_DURATION_S
    sensor_script: Any = None
    hold_body: str = "never"
    seed: int = 0


class UnknownScenario(LookupError):
    """A scenario name that is not known; the message lists the known ones."""


def list_scenarios(scenarios_dir: str | Path | None = None) -> list[Scenario]:
    """The graded scenarios, as ``check`` runs them (``ConfigError`` for bad files)."""
    from grader.config import load_config
    from grader.config.signals import to_sensor_script
    from grader.grading import scenario_world

    config = load_config(scenarios_dir)
    return [Scenario(s.name, " ".join(s.description.split()), scenario_world(s), s.duration_s,
                     to_sensor_script(s.sensors), s.hold_body, s.seed)
            for s in sorted(config.scenarios.values(), key=lambda s: s.name)]


def list_worlds() -> list[Scenario]:
    from grader.world.worlds import WORLDS

    return [Scenario(spec.name, spec.description, spec.name) for spec in WORLDS.values()]


def _find(name: str, known: list[Scenario], what: str) -> Scenario:
    for scenario in known:
        if scenario.name == name:
            return scenario
    names = ", ".join(s.name for s in known)
    raise UnknownScenario(f"unknown {what} {name!r}; known {what}s: {names}")


def find_scenario(name: str, scenarios_dir: str | Path | None = None) -> Scenario:
    return _find(name, list_scenarios(scenarios_dir), "scenario")


def find_world(name: str) -> Scenario:
    return _find(name, list_worlds(), "world")


def _first_sentence(text: str, limit: int = 110) -> str:
    """A scenario file's description can run to a paragraph; the list shows its start."""
    for end in (". ", "; "):
        if end in text:
            text = text.split(end, 1)[0]
    return text if len(text) <= limit else text[: limit - 1] + "…"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "scenarios", help="list the scenarios and worlds, one line of description each",
        description="List what salamander-grader run --scenario and --world accept.")
    parser.add_argument("--scenarios", metavar="DIR",
                        help="a scenario folder other than the shipped one")
    return parser


def run(args: argparse.Namespace) -> int:
    import sys

    from grader.config.errors import ConfigError

    try:
        scenarios = list_scenarios(getattr(args, "scenarios", None))
    except ConfigError as exc:
        print(f"salamander-grader scenarios: error: {exc}", file=sys.stderr)
        return 2
    worlds = list_worlds()
    width = max(len(s.name) for s in [*scenarios, *worlds])
    print("Scenarios (what `check` runs; `run CONTROLLER --scenario NAME`):")
    for s in scenarios:
        held = "" if s.hold_body == "never" else f" [body held: {s.hold_body}]"
        print(f"  {s.name:<{width}}  {s.duration_s:4.1f} s  {_first_sentence(s.description)}{held}")
    print()
    print("Worlds (free runs, nothing scripted or held; `run CONTROLLER --world NAME`):")
    for s in worlds:
        print(f"  {s.name:<{width}}  {s.description}")
    return 0
