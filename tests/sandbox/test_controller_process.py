"""The controller child process and its protocol, in a fake world (no physics)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation, readings_at

from grader.episode import Episode, run_in_simulation
from grader.sandbox.limits import Limits
from grader.sandbox.process import invalid_target

ENDINGS = CONTROLLERS / "endings"
API = CONTROLLERS / "api"


def run(path: Path, duration_s: float = 2.0, limits: Limits = FAST) -> Episode:
    return run_in_simulation(path, lambda: FakeSimulation(duration_s), world="fake",
                             duration_s=duration_s, limits=limits)


def observations(log: str) -> list[tuple[str, object]]:
    """(name, value) of every JSON line the controller printed."""
    out = []
    for line in log.splitlines():
        if line.startswith("{"):
            ((name, value),) = json.loads(line).items()
            out.append((name, value))
    return out


def stepping(code: str) -> str:
    """A probe controller: ``code``, then a Robot stepping to the end of the run."""
    return code + "robot = Robot()\nwhile robot.step(32) != -1:\n    pass\n"


# -- protocol -----------------------------------------------------------------------------


def test_invalid_target_finds_the_first_nan():
    targets = [0.0] * 10
    targets[7] = math.nan
    targets[9] = math.nan
    assert invalid_target(targets) == 7


def test_invalid_target_accepts_what_webots_accepts():
    """motor.c refuses NaN only; inf is velocity control, any finite value is clamped."""
    assert invalid_target([math.inf, -math.inf, 1e300, -1e12, 0.0] + [3.0] * 5) is None


def test_targets_and_readings_cross_the_pipe_unchanged():
    episode = run(ENDINGS / "still.py", 1.0)
    assert episode.status == "ok"
    rec = episode.recording
    assert rec.n == 31
    assert np.all(rec.commanded == 0.0)


def test_the_api_behaves_like_webots(tmp_path):
    episode = run(API / "observe_api.py", 1.0)
    assert episode.status == "ok", episode.message
    seen = observations(episode.log)
    first = dict(seen)
    assert first["types"] == [True, True, True, True]
    assert first["basic_time_step"] == 4.0
    assert first["time_before"] == 0.0
    # a sensor read before enable() or before the first step is NaN, as in Webots
    assert first["left_before_enable"] == "nan"
    assert first["left_enabled_before_step"] == "nan"
    assert first["gps_before_enable"] == ["nan"] * 3
    assert ("Error: wb_distance_sensor_get_value() called for a disabled device! "
            "Please use: wb_distance_sensor_enable().") in episode.log
    assert first["body_limits"] == pytest.approx([-1.13446, 1.13446])
    assert first["leg_limits"] == [0.0, 0.0]
    assert first["target"] == 0.25
    assert first["key"] == -1
    assert first["old_getter_same"] is True
    # after each step: the fake world's readings; ds_right (64 ms) refreshes every 2nd step
    lefts = [v for k, v in seen if k == "left"]
    rights = [v for k, v in seen if k == "right"]
    times = [v for k, v in seen if k == "time"]
    assert times == pytest.approx([0.032, 0.064, 0.096])
    assert lefts == pytest.approx([readings_at(t).ds_left for t in times])
    assert rights[0] == "nan"
    assert rights[1:] == pytest.approx([readings_at(0.064).ds_right] * 2)
    assert first["time_after_64"] == pytest.approx(0.160)
    assert first["gps_after_enable"] == pytest.approx(list(readings_at(0.160).gps))
    # once the run is over, step() keeps returning -1
    assert first["after_end"] == [-1, -1]


def test_a_step_of_64_ms_is_one_row_64_ms_long():
    episode = run(API / "step_twice_as_long.py", 1.0)
    assert episode.status == "ok"
    rec = episode.recording
    assert rec.commanded[:3, 8].tolist() == [0.0, 1.0, 2.0]
    assert np.diff(rec.t[:4]) == pytest.approx([0.064] * 3)


def test_a_float_step_duration_is_refused_like_webots():
    episode = run(API / "float_step.py")
    assert episode.status == "error"
    assert "Robot.step() needs an int" in episode.message
    assert "float_step.py, line 5" in episode.message


# -- the child is not trusted -------------------------------------------------------------


def test_reports_from_the_child_do_not_decide_the_status():
    assert run(API / "forge_reports.py").status == "ok"
    claimed = run(API / "claims_error_exits_zero.py")
    assert claimed.status == "exited_early"
    assert "fake" not in claimed.message


def test_a_malformed_frame_ends_the_run_as_invalid_command():
    episode = run(API / "garbage_frame.py")
    assert episode.status == "invalid_command"
    assert "protocol" in episode.message
    assert episode.recording.n == 1


def test_the_child_runs_in_a_clean_environment(monkeypatch):
    monkeypatch.setenv("GRADER_SECRET_TOKEN", "do-not-leak")
    episode = run(API / "environment.py", 0.5)
    assert episode.status == "ok", episode.message
    (seen,) = [json.loads(line) for line in episode.log.splitlines() if line.startswith("{")]
    assert "GRADER_SECRET_TOKEN" not in seen["env"]
    assert "PYTHONPATH" not in seen["env"]
    assert seen["cwd"] != os.getcwd() and seen["cwd"].endswith("work")
    assert not Path(seen["cwd"]).exists()  # removed after the run
    assert seen["stdin"] == ""
    assert seen["name"] == "__main__"


def test_the_file_runs_as_main_like_a_script_and_starts_lean():
    """As ``python environment.py`` would run it (Webots runs a controller so); and the
    bootstrap imports nothing heavy of its own (start-up is paid on every run)."""
    episode = run(API / "environment.py", 0.2)
    (seen,) = [json.loads(line) for line in episode.log.splitlines() if line.startswith("{")]
    assert seen["file"] == str((API / "environment.py").resolve())
    assert seen["argv"] == [seen["file"]]
    assert seen["main_is_this"] is True
    assert (seen["package"], seen["spec"]) == ("", "None")
    assert seen["preloaded"] == []


# -- limits -------------------------------------------------------------------------------


def test_the_wall_clock_limit_per_run_counts_the_controller_time():
    episode = run(API / "slow_steps.py", 10.0)
    assert episode.status == "timeout"
    assert "4 s of wall-clock time for the run" in episode.message
    # the recording is kept up to the ending: about 4 s / 0.2 s per step
    assert 15 <= episode.recording.n <= 22


def test_the_cpu_limit_stops_a_busy_controller():
    limits = Limits(wall_s=20, step_s=20, startup_s=20, cpu_s=1, memory_mb=512)
    episode = run(API / "busy_cpu.py", 2.0, limits)
    assert episode.status == "timeout"
    assert "1 s of CPU time" in episode.message
    assert episode.cpu_time_s == pytest.approx(1.0, abs=0.5)


def test_allocating_4_gb_fails_with_a_memory_error():
    episode = run(API / "allocate_4gb.py")
    assert episode.status == "error"
    assert episode.message.startswith("MemoryError (allocate_4gb.py, line 6)")
    assert "memory limit is 512 MB" in episode.message


def test_the_log_keeps_its_head_and_tail_within_the_cap():
    episode = run(API / "chatty.py", 0.5)
    assert episode.status == "ok"
    assert len(episode.log) <= FAST.log_bytes + 100
    assert "line 0000" in episode.log and "line 1999" in episode.log
    assert "bytes of output left out" in episode.log


# -- endings ------------------------------------------------------------------------------

SYNTAX_ERROR = '''from controller import Robot

robot = Robot()
while robot.step(32) != -1
    pass
'''

ENDING_CASES = {
    # file: (status, words the message must hold)
    "raise_at_start.py": ("error", ["ZeroDivisionError", "raise_at_start.py, line 5",
                                    "before the first robot.step()"]),
    "raise_after_5s.py": ("error", ["ValueError: the wave went wrong",
                                    "raise_after_5s.py, line 7", "t = 5.024 s"]),
    "import_missing.py": ("error", ["ModuleNotFoundError", "import_missing.py, line 2"]),
    "loop_before_step.py": ("timeout", ["first robot.step() within 2 s"]),
    "loop_in_main_loop.py": ("timeout", ["within 1 s", "after t = 1.024 s"]),
    "sleep_forever.py": ("timeout", ["within 1 s", "after t = 0.512 s"]),
    "sys_exit_at_start.py": ("exited_early", ["sys.exit(0)", "before the first robot.step()"]),
    "exit_builtin_at_start.py": ("exited_early", ["(0)", "before the first robot.step()"]),
    "os_exit_at_start.py": ("exited_early", ["exited with code 0"]),
    "returns_after_2s.py": ("exited_early", ["end of the file", "t = 2.016 s"]),
    "nan_position.py": ("ok", ["ran to the end"]),
    "inf_position.py": ("ok", ["ran to the end"]),
    "huge_position.py": ("ok", ["ran to the end"]),
    "string_position.py": ("error", ["TypeError", "'motor_2'", "str ('0.5')",
                                     "string_position.py, line 7"]),
    "none_position.py": ("error", ["TypeError", "'motor_6'", "NoneType",
                                   "none_position.py, line 8"]),
    "wrong_device.py": ("error", ["AttributeError", "'NoneType' object has no attribute",
                                  "wrong_device.py, line 7", 'Device "motor_7" was not found',
                                  "motor_1, motor_2"]),
    "print_forever.py": ("error", ["more than 1 MB of output"]),
    "still.py": ("ok", ["ran to the end"]),
}


@pytest.mark.parametrize("name", sorted(ENDING_CASES))
def test_each_ending_gets_its_status_and_message(name):
    status, words = ENDING_CASES[name]
    episode = run(ENDINGS / name, 6.0)
    assert episode.status == status, episode.message
    for word in words:
        assert word in episode.message
    assert "\n" not in episode.message
    assert episode.controller_wall_s < FAST.wall_s + 1.0


def test_a_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "broken.py"
    path.write_text(SYNTAX_ERROR)
    episode = run(path)
    assert episode.status == "error"
    assert episode.message.startswith("SyntaxError: expected ':' (broken.py, line 4)")
    assert episode.recording.n == 0


def test_the_traceback_shows_the_students_frames_only():
    episode = run(ENDINGS / "raise_after_5s.py", 6.0)
    assert 'File "raise_after_5s.py", line 14, in <module>' in episode.traceback
    assert 'File "raise_after_5s.py", line 7, in compute' in episode.traceback
    assert "runpy" not in episode.traceback and "_grader" not in episode.traceback
    assert episode.recording.n == round(5.024 / 0.032)


def test_the_childs_motor_order_is_the_worlds():
    """The child's protocol module keeps its own copy (it imports nothing of the grader)."""
    from grader.sandbox.webots import _grader_protocol as proto
    from grader.world import robot_model

    assert proto.MOTOR_NAMES == robot_model.MOTORS
    assert len(robot_model.MOTORS) == proto.N_MOTORS


# -- start-up -----------------------------------------------------------------------------


def test_the_child_starts_without_the_modules_it_can_do_without(tmp_path):
    """Paid on every run: the bootstrap and ``controller`` load no typing, json, runpy or
    contextlib (a student's file may, at its own cost; the installation's own ``.pth``
    files may, before any of ours runs, as in an editable install)."""
    import subprocess
    import sys

    avoided = ("typing", "json", "runpy", "contextlib")
    bare = subprocess.run([sys.executable, "-I", "-B", "-c",
                           "import sys; print(' '.join(sys.modules))"],
                          capture_output=True, text=True, check=True).stdout.split()
    probe = tmp_path / "probe.py"
    probe.write_text(stepping(
        "import sys\n"
        "from controller import Robot\n"
        f"loaded = [m for m in {avoided!r} if m in sys.modules]\n"
        "import json\n"
        "print(json.dumps({'loaded_before': loaded}))\n"))
    episode = run(probe, 0.2)
    assert episode.status == "ok", episode.message
    (name, loaded), = observations(episode.log)
    assert name == "loaded_before" and set(loaded) <= set(bare), loaded
    assert "typing" not in bare  # else this test would show nothing of typing


def test_the_child_runs_without_site_or_random_until_the_student_asks(tmp_path):
    """Neither ``site`` (pyvenv.cfg, every ``.pth`` file) nor ``random`` is loaded before
    the student's code: together they were a quarter of the child's start-up."""
    probe = tmp_path / "probe.py"
    probe.write_text(stepping(
        "import json, sys\n"
        "from controller import Robot\n"
        "print(json.dumps({'loaded': [m for m in ('site', 'random') if m in sys.modules]}))\n"))
    episode = run(probe, 0.2)
    assert episode.status == "ok", episode.message
    assert observations(episode.log) == [("loaded", [])]


def test_random_is_the_standard_librarys_seeded_with_the_runs_seed(tmp_path):
    """Imported when the student first asks, from the standard library even with a
    ``random.py`` beside the controller, and seeded with the run's seed: the same draws
    as ``random.seed(seed)`` gives, on every run."""
    import random

    student = tmp_path / "student"
    student.mkdir()
    (student / "random.py").write_text("raise SystemExit('the student\'s random.py ran')\n")
    probe = student / "salamander.py"
    probe.write_text(
        "import json\n"
        "from controller import Robot\n"
        "robot = Robot()\n"
        "import random\n"
        "from random import random as draw\n"
        "print(json.dumps({'draws': [random.random(), draw(), random.randint(0, 10**9)]}))\n"
        "print(json.dumps({'file': random.__file__}))\n"
        "while robot.step(32) != -1:\n"
        "    pass\n")
    expected = random.Random(1234)
    want = [expected.random(), expected.random(), expected.randint(0, 10**9)]
    for _ in range(2):
        episode = run_in_simulation(probe, lambda: FakeSimulation(0.2), world="fake",
                                    duration_s=0.2, limits=FAST, seed=1234)
        assert episode.status == "ok", episode.message
        (_, draws), (_, file) = observations(episode.log)
        assert draws == want
        assert Path(file).parent == Path(random.__file__).parent


def test_the_installations_packages_import_in_the_child(tmp_path):
    """The child runs without ``site`` (``-S``), and finds the site-packages of the
    grader's own installation, where numpy is, as ``site`` would have put them."""
    import numpy

    probe = tmp_path / "probe.py"
    probe.write_text(stepping(
        "import json\n"
        "import numpy\n"
        "from controller import Robot\n"
        "print(json.dumps({'numpy': numpy.__file__}))\n"
        "print(json.dumps({'sum': float(numpy.arange(4).sum())}))\n"))
    episode = run(probe, 0.2)
    assert episode.status == "ok", episode.message
    assert observations(episode.log) == [("numpy", numpy.__file__), ("sum", 6.0)]


def test_the_childs_own_modules_get_their_bytecode_where_python_writes_it(tmp_path,
                                                                         monkeypatch):
    """The child never writes bytecode (``-B``); the grader writes it for the child's own
    modules once, unless this Python is told not to write any."""
    import shutil
    import sys

    from grader.sandbox import process

    copy = tmp_path / "webots"
    shutil.copytree(process.WEBOTS_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(process, "WEBOTS_DIR", copy)
    monkeypatch.setattr(sys, "dont_write_bytecode", True)
    process.bootstrap_bytecode.__wrapped__()
    assert not (copy / "__pycache__").exists()
    monkeypatch.setattr(sys, "dont_write_bytecode", False)
    process.bootstrap_bytecode.__wrapped__()
    import importlib.util

    for name in ("controller.py", "_grader_confine.py", "_grader_link.py"):
        cached = Path(importlib.util.cache_from_source(str(copy / name), optimization=""))
        assert cached.is_file(), name
