"""The ``--wall-s``, ``--step-s``, ... options that set a controller's limits.

Shared by ``check``, ``run`` and ``batch`` so that the three accept the same names, with
the same defaults and the same checks (see the limits table in
docs/teaching-assistants.md).
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from grader.sandbox.limits import Limits

#: (Limits field, what it limits) for every limit an option may set
LIMIT_OPTIONS = (
    ("wall_s", "controller wall-clock seconds per run"),
    ("step_s", "seconds per control step"),
    ("startup_s", "seconds to the first robot.step()"),
    ("cpu_s", "CPU seconds of the controller's process"),
    ("memory_mb", "address space of the controller (MB)"),
    ("max_extra_processes", "processes it may start"),
    ("file_size_mb", "largest file or log it may write (MB)"),
    ("disk_mb", "total it may write in its working folder (MB)"),
    ("log_bytes", "bytes of its output kept for the report"),
)


def add_limit_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("limits per run (see docs/teaching-assistants.md)")
    defaults = Limits()
    for name, help_text in LIMIT_OPTIONS:
        default = getattr(defaults, name)
        group.add_argument("--" + name.replace("_", "-"), type=type(default), metavar="X",
                           dest=name, help=f"{help_text} (default {default:g})")


def limits_from_args(args: argparse.Namespace, run_as: str = "") -> Limits:
    """The Limits the options ask for (ValueError naming the option for a bad value)."""
    changes = {}
    for name, _ in LIMIT_OPTIONS:
        value = getattr(args, name, None)
        if value is not None:
            if value < 0 or (value == 0 and name != "max_extra_processes"):
                raise ValueError(f"--{name.replace('_', '-')} must be positive, not {value:g}")
            changes[name] = value
    return replace(Limits(), run_as=run_as, **changes)
