"""The Python runtime: the student's ``.py`` file runs as a script in the child's own
interpreter (``webots/_grader_child.py``), which reports exceptions itself."""

from __future__ import annotations

from pathlib import Path

from grader.sandbox.runtimes.base import EndingFacts, Prepared


class PythonRuntime:
    """Nothing to prepare; the bootstrap runs the file and reports its traceback."""

    name = "python"
    language = "Python"
    suffixes = (".py",)

    def prepare(self, source: Path) -> Prepared:
        return Prepared(runtime=self.name, source=Path(source).resolve())

    def read_ending(self, ending: object, facts: EndingFacts, prepared: Prepared) -> object:
        return ending  # the bootstrap's report already speaks Python
