"""The one error type of the configuration layer.

Every problem with an assignment or scenario file is raised as :class:`ConfigError`,
whose text names the file, the place in it (key path and, when known, the line) and
what was expected, so that an instructor can fix it without reading our code.
"""

from __future__ import annotations

from pathlib import Path


class ConfigError(Exception):
    """A bad assignment or scenario file (or folder)."""

    def __init__(self, path: str | Path, message: str, *, key: str = "", line: int | None = None):
        self.path = str(path)
        self.key = key
        self.line = line
        self.detail = message
        where = self.path
        if line is not None:
            where += f", line {line}"
        if key:
            where += f", at '{key}'"
        super().__init__(f"{where}: {message}")
