"""ruff's word on a Python submission, for the rules that speak of a controller's
computation: a comparison written as a statement (``locomotion == SWIM`` where ``=`` was
meant), a variable assigned and never used (a misspelt name), a name assigned to itself.

ruff is run like clang-tidy (grader.sandbox.tool_run: a copy, bounded), with no
configuration file of the submission's (``--isolated``); where it is not installed,
Python still grades with the AST's checks (grader.analysis.source_checks).
"""

from __future__ import annotations

import json
import shutil
import sys
from functools import cache
from pathlib import Path

from grader.analysis.source_checks import SourceNote
from grader.sandbox.tool_run import run_on_copy

#: ruff rule -> what it means for a controller
RULES: dict[str, str] = {
    "B015": "a comparison on its own does nothing: = (assignment) was probably meant",
    "F841": "this variable is assigned but never used: a misspelt name?",
    "PLW0127": "a name assigned to itself does nothing",
    "PLR0124": "a name compared with itself is always equal",
}
TIMEOUT_S = 10.0


@cache
def executable() -> Path | None:
    """ruff beside the running Python (its wheel's script), else on PATH."""
    beside = Path(sys.executable).with_name("ruff")
    if beside.is_file():
        return beside
    found = shutil.which("ruff")
    return Path(found) if found else None


def ruff_notes(text: str, file: str) -> tuple[list[SourceNote], str]:
    """(ruff's notes on ``text``, why there are none when it could not run)."""
    tool = executable()
    if tool is None:
        return [], "ruff is not installed"
    name = Path(file).name
    run = run_on_copy(lambda _work: [str(tool), "check", "--isolated", "--no-cache",
                                     "--output-format=json", f"--select={','.join(RULES)}",
                                     "--exit-zero", name],
                      {name: text.encode()}, TIMEOUT_S, tool)
    if run.failure:
        return [], f"ruff {run.failure}"
    try:
        found = json.loads(run.output or "[]")
    except ValueError:
        return [], "ruff's output could not be read"
    lines = text.splitlines()
    notes = []
    for item in found:
        code = item.get("code")
        line = int(item.get("location", {}).get("row", 0))
        if code not in RULES:
            continue
        notes.append(SourceNote(file, line, int(item.get("location", {}).get("column", 1)),
                                "ruff", code, str(item.get("message", "")) or RULES[code],
                                lines[line - 1].strip() if 0 < line <= len(lines) else ""))
    return notes, ""
