"""`salamander-grader run` and `scenarios` end to end: real world, real child process."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import CONTROLLERS, FAST

from grader import cli
from grader.episode import run_episode

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "reference" / "salamander_reference.py"
TEMPLATE = ROOT / "student_template" / "salamander.py"
ENDINGS = CONTROLLERS / "endings"

RECORDED = ("commanded", "applied", "measured", "com_pos", "spine", "gps", "eyes", "mode")

ENDING_STATUS = {
    "raise_at_start.py": "error",
    "raise_after_5s.py": "error",
    "import_missing.py": "error",
    "loop_before_step.py": "timeout",
    "loop_in_main_loop.py": "timeout",
    "sleep_forever.py": "timeout",
    "sys_exit_at_start.py": "exited_early",
    "os_exit_at_start.py": "exited_early",
    "nan_position.py": "ok",
    "string_position.py": "error",
    "wrong_device.py": "error",
    "print_forever.py": "error",
}


#: the command-line form of the small test limits (every timeout within seconds)
SMALL_LIMITS = ["--wall-s", str(FAST.wall_s), "--step-s", str(FAST.step_s),
                "--startup-s", str(FAST.startup_s), "--cpu-s", str(FAST.cpu_s),
                "--memory-mb", str(FAST.memory_mb), "--log-bytes", str(FAST.log_bytes),
                "--file-size-mb", str(FAST.file_size_mb)]


def run_cli(args: list[str], tmp_path: Path) -> tuple[int, dict]:
    out = tmp_path / "summary.json"
    code = cli.main(["run", *map(str, args), "--json", str(out)])
    return code, (json.loads(out.read_text()) if out.exists() else {})


@pytest.mark.parametrize("name", sorted(ENDING_STATUS))
def test_run_exits_normally_whatever_the_controller_does(name, tmp_path):
    code, summary = run_cli([ENDINGS / name, "--scenario", "walk_flat", "--duration", "6",
                             *SMALL_LIMITS], tmp_path)
    assert code == 0
    assert summary["controller_status"] == ENDING_STATUS[name]
    assert summary["controller_message"]
    assert summary["sim_time_s"] <= 6.0
    if ENDING_STATUS[name] == "timeout":  # the limits given on the command line held
        assert f"{FAST.step_s:g} s" in summary["controller_message"] \
            or f"{FAST.startup_s:g} s" in summary["controller_message"], summary


def test_a_syntax_error_through_run(tmp_path):
    broken = tmp_path / "broken.py"
    broken.write_text("from controller import Robot\nrobot = Robot(\n")
    code, summary = run_cli([broken, "--scenario", "swim_open_water", *SMALL_LIMITS],
                            tmp_path)
    assert code == 0
    assert summary["controller_status"] == "error"
    assert "SyntaxError" in summary["controller_message"]
    assert summary["forward_speed_bl_s"] is None  # nothing was run: no speed, not 0


def test_usage_errors_exit_2_with_one_line(tmp_path, capsys):
    assert cli.main(["run", str(tmp_path / "missing.py"), "--scenario", "walk_flat"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "controller file not found" in err
    assert cli.main(["run", str(REFERENCE), "--scenario", "no_such_world"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "unknown scenario 'no_such_world'" in err and "swim_open_water" in err


def test_scenarios_lists_every_scenario_and_world_with_a_description(capsys):
    from grader.config import load_config
    from grader.world.worlds import WORLDS

    assert cli.main(["scenarios"]) == 0
    text = capsys.readouterr().out
    graded, free = text.split("\n\n")
    rows = [line.split() for line in graded.splitlines()[1:]]
    assert [r[0] for r in rows] == sorted(load_config().scenarios)
    assert all(len(r) > 3 for r in rows)
    assert [line.split()[0] for line in free.strip().splitlines()[1:]] == list(WORLDS)


def test_a_world_runs_free_and_a_scenario_as_check_runs_it(tmp_path):
    _, free = run_cli([REFERENCE, "--world", "walk_flat", "--duration", "1"], tmp_path)
    assert free["hold_body"] == "never"
    (tmp_path / "s").mkdir()
    _, graded = run_cli([REFERENCE, "--scenario", "walk_flat", "--duration", "1"], tmp_path / "s")
    assert graded["hold_body"] == "always"


def test_the_same_run_twice_gives_the_same_json(tmp_path):
    args = [REFERENCE, "--scenario", "swim_open_water", "--duration", "2"]
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    _, first = run_cli(args, tmp_path / "a")
    _, second = run_cli(args, tmp_path / "b")
    for summary in (first, second):
        del summary["wall_time_s"], summary["realtime_factor"]
    assert first == second
    assert first["controller_status"] == "ok"


def test_the_same_run_twice_gives_identical_recordings():
    a = run_episode(REFERENCE, "walk_flat", 1.5).recording
    b = run_episode(REFERENCE, "walk_flat", 1.5).recording
    assert a.n == b.n == 46
    for name in RECORDED:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_the_template_runs_to_the_end_without_moving_the_motors():
    episode = run_episode(TEMPLATE, "swim_open_water", 2.0)
    assert episode.status == "ok", episode.message
    assert episode.recording.n == 62
    assert np.all(episode.recording.commanded == 0.0)


def test_the_reference_swims_forward_through_the_child_process():
    episode = run_episode(REFERENCE, "swim_open_water", 4.0)
    assert episode.status == "ok", episode.message
    from grader.analysis.locomotion import forward_speed_bl_s

    assert forward_speed_bl_s(episode.recording) > 0.1


PRINTS = """from controller import Robot
robot = Robot()
n = 0
while robot.step(32) != -1:
    n += 1
    if n % 10 == 0:
        print("at step", n, "x" * {width})
"""


def test_run_shows_what_the_controller_prints_marked_as_its_own(tmp_path, capsys):
    """Issue 10 item 8: the output as it comes, each line marked; the JSON keeps it."""
    path = tmp_path / "prints.py"
    path.write_text(PRINTS.format(width=1))
    code, summary = run_cli([path, "--scenario", "bench_swim", "--duration", "1"], tmp_path)
    assert code == 0
    shown = [line for line in capsys.readouterr().out.splitlines() if "at step" in line]
    assert shown[:2] == ["controller | at step 10 x", "controller | at step 20 x"]
    assert summary["controller_output"].startswith("at step 10 x\nat step 20 x\n")


def test_the_output_shown_and_kept_is_bounded(tmp_path, capsys):
    path = tmp_path / "chatty.py"
    path.write_text(PRINTS.format(width=900))
    code, summary = run_cli([path, "--scenario", "bench_swim", "--duration", "3",
                             "--log-bytes", "4000"], tmp_path)
    assert code == 0
    out = capsys.readouterr().out
    shown = [line for line in out.splitlines() if line.startswith("controller | ")]
    assert sum(len(line) for line in shown) < 4000 + 200
    assert "output cut: more than 4000 bytes" in out
    assert len(summary["controller_output"]) <= 4100
