"""The one interface a controller's language implements: a *runtime*.

The sandbox (:mod:`grader.sandbox.process`) knows nothing of languages. For a controller
file it asks the registry (:mod:`grader.sandbox.runtimes`) for the runtime of its suffix
and uses three things of it:

``prepare(path)``
    what must happen once per submission before any run: nothing for Python; compiling
    for C (cached by content). A file that cannot be prepared raises
    :class:`PrepareError`: it is *not gradable*, with the message the student needs.
``child_program(prepared)``
    what the confined child runs once the bootstrap (``webots/_grader_child.py``) has
    applied the limits and the confinement: the Python file itself, or a program the
    bootstrap replaces itself with (``os.execve``), and the extra folders it must read.
``read_ending(ending, facts)``
    how to read the way the run ended in this language's terms: a C crash's stack
    resolved to the student's file and line, a sanitizer's report, ``main`` returning.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol


class PrepareError(Exception):
    """The controller cannot be run at all (it does not compile, no compiler, ...).

    ``message`` is one line; ``details`` the full diagnostics (the compiler's output,
    with the student's file names) for the console, the JSON and the report.
    """

    def __init__(self, message: str, details: str = "") -> None:
        super().__init__(message)
        self.message = message
        self.details = details


@dataclass(frozen=True)
class Prepared:
    """A controller made ready to run: what the child runs and what it may need."""

    #: the registry key of the runtime ("python", "c")
    runtime: str
    #: the student's controller file
    source: Path
    #: a program the bootstrap executes in its place (C), or None (run ``source``)
    program: Path | None = None
    #: one line per note for the report (compiler warnings, with file and line)
    notes: tuple[str, ...] = ()
    #: environment the program needs (sanitizer options), added to the clean one
    env: tuple[tuple[str, str], ...] = ()


@dataclass
class EndingFacts:
    """What the sandbox observed of a run's end, for :meth:`Runtime.read_ending`."""

    #: the exit status as ``subprocess`` gives it (negative: killed by that signal)
    returncode: int | None
    #: the child's ERROR or EXIT report, decoded (empty when there was none)
    report: dict[str, object] = field(default_factory=dict)
    #: the child's output (stdout and stderr)
    log: str = ""
    #: "t = 1.234 s" or "start-up, before the first step": where in the run it ended
    at: str = ""
    #: the run's length (s)
    run_duration_s: float = 0.0


class Runtime(Protocol):
    """A language the grader runs controllers in; see the module's docstring."""

    #: registry key, also the report's ``language``
    name: str
    #: the language as a student calls it ("Python", "C")
    language: str
    #: file suffixes of controllers in this language (".py")
    suffixes: tuple[str, ...]

    def prepare(self, source: Path) -> Prepared: ...

    def read_ending(self, ending: object, facts: EndingFacts, prepared: Prepared) -> object:
        """The :class:`~grader.sandbox.process.Ending`, reworded for this language."""
        ...
