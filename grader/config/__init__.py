"""Assignment and scenario files: schema, validation and typed loading.

Public entry points: :func:`load_config` (a scenario folder, ``--scenarios DIR``),
:func:`load_assignment`, :func:`load_scenario`, :class:`ConfigError`, and
:func:`to_sensor_script` (scripted sensors -> the world's ``SensorScript``).

Each name is imported from its module when it is first asked for (PEP 562): a command
that needs only :class:`ConfigError` (``run --world``) does not load the schema
validator, YAML and every task's definition for it.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from grader.config.errors import ConfigError
    from grader.config.loader import (
        default_scenarios_dir,
        load_assignment,
        load_config,
        load_scenario,
        require_every_part_shown,
    )
    from grader.config.model import (
        Assignment,
        Constants,
        GradingConfig,
        GradingOptions,
        Scenario,
        SensorScriptConfig,
        StartPose,
        TaskConfig,
    )
    from grader.config.signals import Signal, to_sensor_script

#: each public name -> the module that defines it
_WHERE = {
    "ConfigError": "errors",
    **dict.fromkeys(("default_scenarios_dir", "load_assignment", "load_config",
                     "load_scenario", "require_every_part_shown"), "loader"),
    **dict.fromkeys(("Assignment", "Constants", "GradingConfig", "GradingOptions", "Scenario",
                     "SensorScriptConfig", "StartPose", "TaskConfig"), "model"),
    **dict.fromkeys(("Signal", "to_sensor_script"), "signals"),
}

__all__ = [
    "Assignment",
    "ConfigError",
    "Constants",
    "GradingConfig",
    "GradingOptions",
    "Scenario",
    "SensorScriptConfig",
    "Signal",
    "StartPose",
    "TaskConfig",
    "default_scenarios_dir",
    "load_assignment",
    "load_config",
    "load_scenario",
    "require_every_part_shown",
    "to_sensor_script",
]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_WHERE])
