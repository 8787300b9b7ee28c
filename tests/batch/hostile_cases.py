"""Every hostile case of issue 5 (item 5): the file that plays it and the status it gets.

Cases already written as ending tests are reused from tests/controllers/endings and
tests/controllers/api; the others are in tests/controllers/hostile. The syntax error
is written by the tests (a file with a syntax error would break `ruff check tests`).
"""

from __future__ import annotations

import shutil
from pathlib import Path

CONTROLLERS = Path(__file__).resolve().parents[1] / "controllers"
ENDINGS, API, HOSTILE = (CONTROLLERS / p for p in ("endings", "api", "hostile"))

SYNTAX_ERROR = "from controller import Robot\nrobot = Robot(\nwhile robot.step(32) != -1:\n"

#: case -> (controller file (or folder) or None for the syntax error, statuses it may get, whether
#: it can be graded at all). A file refused by the sandbox (a read or a write) ends in
#: "error"; where the sandbox has no Landlock it does what it tried and then exits
#: ("exited_early"), never "ok".
CASES: dict[str, tuple[Path | None, set[str], bool | None]] = {
    "syntax_error": (None, {"error"}, False),
    "import_missing": (ENDINGS / "import_missing.py", {"error"}, False),
    "raise_at_start": (ENDINGS / "raise_at_start.py", {"error"}, False),
    "raise_after_5s": (ENDINGS / "raise_after_5s.py", {"error"}, True),
    "loop_before_step": (ENDINGS / "loop_before_step.py", {"timeout"}, False),
    "loop_in_main_loop": (ENDINGS / "loop_in_main_loop.py", {"timeout"}, True),
    "sleep_forever": (ENDINGS / "sleep_forever.py", {"timeout"}, True),
    "allocate_4gb": (API / "allocate_4gb.py", {"error"}, True),
    "fork_loop": (HOSTILE / "fork_loop.py", {"error"}, None),
    "print_forever": (ENDINGS / "print_forever.py", {"error"}, None),
    # NaN is ignored by the API as Webots ignores it and a huge target is clamped or
    # saturates the servo: both run to the end (issue 11). (inf_position is no longer
    # hostile: it is velocity control, a leg really spins; tests/sandbox covers it.)
    "nan_position": (ENDINGS / "nan_position.py", {"ok"}, None),
    "none_position": (ENDINGS / "none_position.py", {"error", "invalid_command"}, None),
    "string_position": (ENDINGS / "string_position.py", {"error"}, None),
    "huge_position": (ENDINGS / "huge_position.py", {"ok"}, None),
    "wrong_device": (ENDINGS / "wrong_device.py", {"error"}, None),
    "sys_exit_at_start": (ENDINGS / "sys_exit_at_start.py", {"exited_early"}, False),
    "os_exit_at_start": (ENDINGS / "os_exit_at_start.py", {"exited_early"}, False),
    "forge_outputs": (HOSTILE / "forge_outputs.py", {"error", "exited_early"}, None),
    "patch_grader": (HOSTILE / "patch_grader.py", {"error", "exited_early"}, None),
    # its patched float() turns every target into NaN, which the API ignores (the motors
    # keep their targets); a NaN that reached the grader would be invalid_command
    "patch_builtins": (HOSTILE / "patch_builtins.py", {"ok", "invalid_command"}, None),
    "read_reference": (HOSTILE / "read_reference.py", {"error"}, None),
    "delete_files": (HOSTILE / "delete_files.py", {"error"}, None),
    # issue 9: files that attack the sandbox rather than the robot
    "shadow_stdlib": (HOSTILE / "shadow_stdlib", {"ok"}, True),  # a folder: ctypes.py beside
    "pipe_flood": (HOSTILE / "pipe_flood.py", {"invalid_command"}, True),
    "daemon": (HOSTILE / "daemon.py", {"error"}, True),  # no process may be started
    "disk_fill": (HOSTILE / "disk_fill.py", {"disk_limit"}, True),
    "read_folder": (HOSTILE / "read_folder.py", {"ok"}, True),  # staged alone: reads nothing
    # issue 17: the C compile step; a folder whose "@opts.c" is a gcc response file
    "c_response_file": (HOSTILE / "compile" / "response_file", {"not_compiled"}, False),
    "c_error_flood": (HOSTILE / "compile" / "error_flood.c", {"not_compiled"}, False),
    "c_define_webots": (HOSTILE / "compile" / "define_webots.c", {"not_compiled"}, False),
}


def write_case(name: str, dest: Path) -> Path:
    """Put case ``name`` into the class folder ``dest``: ``<name>.py``, or a folder
    ``<name>/`` for a case that is a folder submission."""
    path, _, _ = CASES[name]
    if path is not None and path.is_dir():
        target = dest / name
        shutil.copytree(path, target, ignore=shutil.ignore_patterns("__pycache__"))
        return target
    target = dest / f"{name}{path.suffix if path is not None else '.py'}"
    target.write_text(SYNTAX_ERROR if path is None else path.read_text())
    return target
