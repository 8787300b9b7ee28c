"""Findings in the controller's language: the C form of what the tasks say in Python.

The tasks judge recordings and know nothing of languages; their messages quote the
handout's formulas as the Python template writes them. When the graded file is C
(``GradeReport.language``), :func:`in_language` rewrites the Python idioms into C. A C
pitfall behind a finding is named only on evidence, like any other cause: the source's
own diagnostics (grader.tasks.source_causes) or a slip the numbers match
(grader.tasks.slip_causes), never by the finding's code alone. One table, one function.
"""

from __future__ import annotations

from grader.tasks.result import TaskResult

#: Python idiom in a finding -> its C form
C_SPELLING: tuple[tuple[str, str], ...] = (
    ("math.fmod", "fmod"),
    ("math.sin", "sin"),
    ("math.pi", "M_PI"),
    ("robot.step(", "wb_robot_step("),
    ("robot.getDevice(", "wb_robot_get_device("),
    ("setPosition(", "wb_motor_set_position("),
)


def in_language(tasks: list[TaskResult], language: str) -> None:
    """Rewrite the findings of ``tasks`` in place for a controller in ``language``."""
    if language != "c":
        return
    for task in tasks:
        for diagnostic in task.diagnostics:
            text = diagnostic.message
            for python, c in C_SPELLING:
                text = text.replace(python, c)
            diagnostic.message = text
            if diagnostic.cause is not None:
                summary = diagnostic.cause.summary
                for python, c in C_SPELLING:
                    summary = summary.replace(python, c)
                diagnostic.cause.summary = summary
