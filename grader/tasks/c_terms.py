"""Findings in the controller's language: the C form of what the tasks say in Python.

The tasks judge recordings and know nothing of languages; their messages quote the
handout's formulas as the Python template writes them. When the graded file is C
(``GradeReport.language``), :func:`in_language` rewrites the Python idioms into C and adds,
to the findings a C mistake typically causes, the C pitfall behind it (the handout's
``(double)`` guards against integer division). One declared table, one function.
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

#: finding code -> the C pitfall that typically causes it
C_HINTS: dict[str, str] = {
    "no_motion": (
        "In C, look for an integer division: CONTROL_STEP / 1000 is 0 (write "
        "(double)CONTROL_STEP / 1000.0, as the handout does), and so is 1 / (1 + b) with an "
        "int b; a misspelt device name gives tag 0, whose motor never moves."),
    "wrong_amplitude_envelope": (
        "In C, i / L with an int i is an integer division (0 until i reaches L): write "
        "(double)i / L."),
    "wrong_amplitude": (
        "In C, an integer division in the envelope ((i / L + b) / (1 + b) with ints) "
        "changes the amplitude: write (double)i / L."),
    "ignored_nan": (
        "In C, a misspelt device name gives tag 0 (wb_robot_get_device prints Device "
        "\"NAME\" was not found on robot \"Salamander\" in the output), and a sensor read "
        "through tag 0 is NaN."),
    "no_avoidance": (
        "In C, abs() is for ints: on a double it truncates to 0; use fabs() (and no "
        "abs() is needed here)."),
}


def in_language(tasks: list[TaskResult], language: str) -> None:
    """Rewrite the findings of ``tasks`` in place for a controller in ``language``."""
    if language != "c":
        return
    for task in tasks:
        for diagnostic in task.diagnostics:
            text = diagnostic.message
            for python, c in C_SPELLING:
                text = text.replace(python, c)
            hint = C_HINTS.get(diagnostic.code)
            if hint and hint not in text:
                text = f"{text} {hint}"
            diagnostic.message = text
