"""A run's recording covers its scenario whenever the run is called ``ok``.

A step longer than what is left of the run (``robot.step(-1)`` is 2**32 - 1 ms, as
Webots reads it) is a controller waiting: the world goes on to the end with its last
commands, as in Webots. Every other way of not driving the world to the end (exiting,
stopping to answer, sleeping) is a status other than ``ok``. Fake world: no physics.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation

from grader.episode import Episode, run_in_simulation

DURATION = 1.0
#: the last 32 ms row of a 1 s run (a last part shorter than a row is never taken)
END = 0.992


def run(path: Path, duration_s: float = DURATION) -> Episode:
    return run_in_simulation(path, lambda: FakeSimulation(duration_s), world="fake",
                             duration_s=duration_s, limits=FAST)


def waiting_controller(tmp_path: Path, step: str, at_s: float = 0.3) -> Path:
    """A controller that drives motor_1 to 0.4 and, from ``at_s`` on (as when its eyes
    see a wall), asks for ``robot.step(step)``."""
    path = tmp_path / "waits.py"
    path.write_text(
        "from controller import Robot\n"
        "robot = Robot()\n"
        "motor = robot.getDevice('motor_1')\n"
        "while robot.step(32) != -1:\n"
        "    motor.setPosition(0.4)\n"
        f"    if robot.getTime() >= {at_s}:\n"
        f"        robot.step({step})\n"
        "        break\n")
    return path


def assert_covers_the_run(episode: Episode) -> None:
    rec = episode.recording
    assert episode.status == "ok", episode.message
    assert rec.t[rec.n - 1] == pytest.approx(END)
    assert np.allclose(np.diff(rec.t[: rec.n]), 0.032)


@pytest.mark.parametrize("step", ["-1", "2**31 - 1", "10_000", "1000 - 32"])
def test_a_step_past_the_end_leaves_the_world_running_with_the_last_commands(tmp_path, step):
    episode = run(waiting_controller(tmp_path, step))
    assert_covers_the_run(episode)
    rec = episode.recording
    waited = rec.t[: rec.n] > 0.32 + 1e-9  # the rows after it asked
    assert waited.sum() == 21
    assert np.all(rec.commanded[waited, 0] == 0.4)  # its last commands, held
    assert "lasts past the end" in episode.message
    assert "went on with its last commands" in episode.message
    assert "t = 0.992 s" in episode.message


def test_a_step_past_the_end_as_the_first_step_still_covers_the_run(tmp_path):
    path = tmp_path / "first.py"
    path.write_text("from controller import Robot\nRobot().step(-1)\n")
    episode = run(path)
    assert_covers_the_run(episode)
    assert episode.recording.n == 31
    assert "at t = 0.000 s lasts past the end" in episode.message


def test_a_c_controller_that_waits_past_the_end_covers_the_run():
    episode = run(CONTROLLERS / "c" / "wait_past_end.c")
    assert_covers_the_run(episode)
    rec = episode.recording
    assert np.all(rec.commanded[rec.t[: rec.n] > 0.32 + 1e-9, 0] == 0.4)
    assert "robot.step(4294967295)" in episode.message


def test_a_run_that_steps_to_its_end_is_unchanged():
    """The usual end: a 32 ms controller's last step would pass the end by less than a
    row, and is not taken; nothing is added."""
    episode = run(CONTROLLERS / "endings" / "still.py")
    assert_covers_the_run(episode)
    assert episode.recording.n == 31
    assert episode.message == "ran to the end of the run (t = 0.992 s)"


@pytest.mark.parametrize("name, status", [
    ("endings/returns_after_2s.py", "exited_early"),
    ("endings/sleep_forever.py", "timeout"),
    ("endings/raise_after_5s.py", "error"),
    ("endings/os_exit_at_start.py", "exited_early"),
    ("c/returns_early.c", "exited_early"),
])
def test_no_other_way_of_leaving_the_world_early_is_called_ok(name, status):
    """Exiting, stopping to answer, sleeping: never "ok" with a short recording."""
    episode = run(CONTROLLERS / name, duration_s=6.0)
    assert episode.status == status, episode.message
    assert episode.recording.n == 0 or episode.recording.t[episode.recording.n - 1] < 5.99
