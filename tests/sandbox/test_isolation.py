"""Issue 9 item 1: nothing shipped beside a controller runs before the child is confined.

The module names are not a hand-written list: they are every module the child's
start-up has imported when the student's file starts (``sys.modules`` seen from a
controller), so that a new import in the bootstrap is covered as soon as it is added.
Each is planted beside a controller as a module that, when it runs, writes a marker
outside the sandbox; run before confinement (as ``ctypes.py`` did) it would succeed.
A planted module imported after confinement (the student's own helper named like a
standard module) is confined like the controller itself: its write is refused.
"""

from __future__ import annotations

import ast
import py_compile
import tempfile
from pathlib import Path

import pytest
from conftest import FAST

from grader.sandbox.process import Command, ControllerProcess, landlock_abi

pytestmark = pytest.mark.skipif(landlock_abi() < 1, reason="needs Landlock to tell 'confined'")

MOTOR_LIMITS = [(-1.0, 1.0)] * 10
STILL = "from controller import Robot\nrobot = Robot()\nwhile robot.step(32) != -1:\n    pass\n"
DUMP = ("import sys\nnames = sorted(sys.modules)\nprint('MODULES', names)\n"
        "import controller\nprint('CONTROLLER', controller.__file__)\n" + STILL)
PLANTED = ("try:\n    with open({marker!r}, 'w') as fh:\n        fh.write('escaped')\n"
           "except BaseException:\n    pass\n")


def _start(controller: Path, steps: int = 1) -> tuple[Command | object, str]:
    """Run ``controller`` to its first step (or its ending); (that, its output)."""
    with ControllerProcess(controller, limits=FAST, motor_limits=MOTOR_LIMITS) as proc:
        first = proc.request()
    return first, proc.log_text


def _startup_modules() -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "dump.py"
        path.write_text(DUMP)
        first, log = _start(path)
    assert isinstance(first, Command), first
    line = next(x for x in log.splitlines() if x.startswith("MODULES "))
    return sorted({name.split(".")[0] for name in ast.literal_eval(line[len("MODULES "):])})


STARTUP_MODULES = _startup_modules() if landlock_abi() >= 1 else []
#: imported by Python itself at start-up when present, never listed in sys.modules
HOOKS = ["sitecustomize", "usercustomize"]


def _plant(student: Path, name: str, marker: Path) -> None:
    (student / f"{name}.py").write_text(PLANTED.format(marker=str(marker)))


def test_the_start_up_imports_are_many_and_include_the_ones_of_the_issue():
    assert {"ctypes", "struct", "types", "os", "marshal"} <= set(STARTUP_MODULES)
    assert len(STARTUP_MODULES) > 30


@pytest.mark.parametrize("name", STARTUP_MODULES + HOOKS)
def test_a_module_planted_under_a_start_up_name_never_runs_unconfined(tmp_path, name):
    student = tmp_path / "student"
    student.mkdir()
    marker = tmp_path / f"escaped-{name}"
    _plant(student, name, marker)
    (student / "salamander.py").write_text(STILL)
    _start(student / "salamander.py")
    assert not marker.exists(), f"{name}.py beside the controller ran outside the sandbox"


@pytest.mark.parametrize("name", ["ctypes", "struct", "types", "resource", "random"])
def test_a_planted_compiled_module_never_runs_unconfined(tmp_path, name):
    """A sourceless ``name.pyc`` beside it, and one in ``__pycache__`` with a source."""
    student = tmp_path / "student"
    student.mkdir()
    marker = tmp_path / f"escaped-{name}"
    source = tmp_path / f"{name}.py"
    source.write_text(PLANTED.format(marker=str(marker)))
    py_compile.compile(str(source), cfile=str(student / f"{name}.pyc"))
    _plant(student, name, marker)
    py_compile.compile(str(student / f"{name}.py"),
                       cfile=str(student / "__pycache__" / f"{name}.cpython-311.pyc"))
    (student / f"{name}.py").unlink()
    (student / "salamander.py").write_text(STILL)
    _start(student / "salamander.py")
    assert not marker.exists()


def test_a_pth_file_and_python_variables_are_ignored(tmp_path, monkeypatch):
    student = tmp_path / "student"
    student.mkdir()
    marker = tmp_path / "escaped-pth"
    (student / "evil.pth").write_text(f"import os; open({str(marker)!r}, 'w').close()\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    _plant(elsewhere, "ctypes", marker)
    (elsewhere / "startup.py").write_text(PLANTED.format(marker=str(marker)))
    monkeypatch.setenv("PYTHONPATH", f"{elsewhere}:{student}")
    monkeypatch.setenv("PYTHONSTARTUP", str(elsewhere / "startup.py"))
    monkeypatch.setenv("PYTHONUSERBASE", str(elsewhere))
    (student / "salamander.py").write_text(STILL)
    first, _ = _start(student / "salamander.py")
    assert isinstance(first, Command)
    assert not marker.exists()


def test_the_graders_controller_module_wins_over_one_shipped_beside(tmp_path):
    student = tmp_path / "student"
    student.mkdir()
    marker = tmp_path / "escaped-controller"
    (student / "controller.py").write_text(PLANTED.format(marker=str(marker))
                                           + "class Robot:\n    pass\n")
    (student / "salamander.py").write_text(DUMP)
    first, log = _start(student / "salamander.py")
    assert isinstance(first, Command), first  # the real Robot: it stepped
    line = next(x for x in log.splitlines() if x.startswith("CONTROLLER "))
    assert Path(line.split(" ", 1)[1]).parent.name == "webots"
    assert not marker.exists()


def test_a_planted_module_imported_by_the_student_runs_confined(tmp_path):
    """The student's own helper named like a standard module runs, but confined."""
    student = tmp_path / "student"
    student.mkdir()
    marker = tmp_path / "escaped-json"
    _plant(student, "json", marker)
    (student / "salamander.py").write_text("import sys\nsys.modules.pop('json', None)\n"
                                           "import json\n" + STILL)
    first, _ = _start(student / "salamander.py")
    assert isinstance(first, Command)
    assert not marker.exists()


def test_a_program_executed_after_confinement_keeps_every_confinement(tmp_path):
    """The exec seam (for compiled controllers): PID 1 of its namespace, no way out."""
    student = tmp_path / "student"
    student.mkdir()
    outside = tmp_path / "outside.txt"
    script = (f"echo pid=$$ uid=$(id -u); echo x > {outside} || echo refused; "
              f"echo y > inside.txt && echo wrote-cwd")
    with ControllerProcess(student / "prog", limits=FAST, motor_limits=MOTOR_LIMITS,
                           program=["/bin/sh", "-c", script]) as proc:
        ending = proc.request()
    assert getattr(ending, "status", None) == "exited_early"
    assert "pid=1 " in proc.log_text and "refused" in proc.log_text, proc.log_text
    assert "wrote-cwd" in proc.log_text
    assert not outside.exists()
