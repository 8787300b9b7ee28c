"""Assignment and scenario files: schema, validation and typed loading.

Public entry points: :func:`load_config` (a scenario folder, ``--scenarios DIR``),
:func:`load_assignment`, :func:`load_scenario`, :class:`ConfigError`, and
:func:`to_sensor_script` (scripted sensors -> the world's ``SensorScript``).
"""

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
