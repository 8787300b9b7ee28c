"""The runtimes a controller can be written for, registered in one place.

A controller's language is its file's suffix: ``.py`` Python, ``.c`` C. See
:mod:`grader.sandbox.runtimes.base` for the interface every runtime implements.
"""

from __future__ import annotations

from pathlib import Path

from grader.sandbox.runtimes.base import EndingFacts, Prepared, PrepareError, Runtime
from grader.sandbox.runtimes.c import CRuntime
from grader.sandbox.runtimes.python import PythonRuntime

__all__ = ["RUNTIMES", "EndingFacts", "PrepareError", "Prepared", "Runtime", "prepare",
           "runtime_for"]

#: every runtime, by name; a contract test runs each of them through the sandbox
RUNTIMES: dict[str, Runtime] = {r.name: r for r in (PythonRuntime(), CRuntime())}


def runtime_for(path: str | Path) -> Runtime:
    """The runtime of a controller file, by its suffix; PrepareError for any other."""
    suffix = Path(path).suffix.lower()
    for runtime in RUNTIMES.values():
        if suffix in runtime.suffixes:
            return runtime
    known = ", ".join(s for r in RUNTIMES.values() for s in r.suffixes)
    hint = ""
    if suffix in (".cpp", ".cc", ".cxx", ".hpp"):
        hint = (" C++ controllers are not supported yet (the grader provides Webots' C API "
                "only): write the controller in C or Python.")
    raise PrepareError(f"{Path(path).name}: not a controller file the grader can run "
                       f"(it runs {known} files).{hint}")


def prepare(path: str | Path) -> Prepared:
    """Make the controller at ``path`` ready to run (PrepareError: not gradable)."""
    return runtime_for(path).prepare(Path(path))
