"""`salamander-grader run ... --trace FILE.csv`: the run as CSV, one row per control step."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from grader import cli
from grader.analysis.locomotion import headings
from grader.analysis.run_trace import TRACE_COLUMNS, trace_csv
from grader.episode import run_episode
from grader.world.recording import MOTOR_NAMES, SWIM, WALK, Recording

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "reference" / "salamander_reference.py"
DURATION_S = 1.5


def read_trace(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        return list(reader.fieldnames or []), list(reader)


@pytest.fixture(scope="module")
def traced(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Recording]:
    """The CLI's trace of a short swim, and the recording of the same run made again
    (runs are deterministic, so it is the recording the trace was written from)."""
    out = tmp_path_factory.mktemp("trace") / "swim.csv"
    code = cli.main(["run", str(REFERENCE), "--scenario", "swim_open_water",
                     "--duration", str(DURATION_S), "--trace", str(out)])
    assert code == 0
    episode = run_episode(REFERENCE, "swim_open_water", DURATION_S)
    assert episode.ok, episode.message
    return out, episode.recording


def test_the_columns_are_the_documented_ones(traced) -> None:
    header, _ = read_trace(traced[0])
    assert header == list(TRACE_COLUMNS)
    assert header[:7] == ["t", "mode", "gps_x", "gps_y", "gps_z", "ds_left", "ds_right"]
    assert header[7:17] == [f"target_{i}" for i in range(10)]
    assert header[17:27] == [f"angle_{name}" for name in MOTOR_NAMES]
    assert header[-1] == "heading"
    docs = (ROOT / "docs" / "traces.md").read_text()
    assert all(f"`{name}`" in docs for name in ("t", "mode", "heading", "target_0",
                                                   "angle_motor_1", "angle_motor_leg_4"))


def test_one_row_per_control_step(traced) -> None:
    path, rec = traced
    _, rows = read_trace(path)
    assert len(rows) == rec.n == math.floor(DURATION_S / 0.032)


def test_every_value_is_the_recordings_own(traced) -> None:
    path, rec = traced
    _, rows = read_trace(path)

    def column(name: str) -> np.ndarray:
        return np.array([float(row[name]) for row in rows])

    assert np.array_equal(column("t"), rec.t)  # the recording's own time stamps
    for i, axis in enumerate("xyz"):
        assert np.array_equal(column(f"gps_{axis}"), rec.gps[:, i])
    assert np.array_equal(column("ds_left"), rec.eyes[:, 0])
    assert np.array_equal(column("ds_right"), rec.eyes[:, 1])
    for i, name in enumerate(MOTOR_NAMES):
        assert np.array_equal(column(f"target_{i}"), rec.commanded[:, i])
        assert np.array_equal(column(f"angle_{name}"), rec.measured[:, i])
    assert np.array_equal(column("heading"), headings(rec))
    assert {row["mode"] for row in rows} == {"swim"}
    assert np.ptp(rec.commanded[:, 0]) > 0.5  # a real run, not zeros


def test_mode_names_and_a_heading_that_does_not_jump() -> None:
    """The mode is written as the sample's word for it; the heading is unwrapped (a
    robot turning through 180 deg does not jump by 2 pi)."""
    rec = Recording(capacity=4)
    rec.n = 4
    rec.t[:] = [0.032, 0.064, 0.096, 0.128]
    rec.mode[:] = [WALK, WALK, SWIM, SWIM]
    yaw = np.array([3.0, 3.1, 3.2, 3.3])  # through pi
    rec.spine[:, 0, :2] = np.c_[np.cos(yaw), np.sin(yaw)] * 0.5  # head
    rec.spine[:, 5, :2] = 0.0  # pelvis
    rows = list(csv.DictReader(trace_csv(rec).splitlines()))
    assert [row["mode"] for row in rows] == ["walk", "walk", "swim", "swim"]
    assert np.allclose([float(row["heading"]) for row in rows], yaw)
    header_only = trace_csv(Recording(capacity=0))
    assert header_only.strip() == ",".join(TRACE_COLUMNS)


@pytest.mark.parametrize("where", ["missing folder", "a folder"])
def test_a_bad_trace_path_is_a_usage_error_before_the_run(where, tmp_path, capsys) -> None:
    target = tmp_path / "no_such_folder" / "t.csv" if where == "missing folder" else tmp_path
    code = cli.main(["run", str(REFERENCE), "--scenario", "swim_open_water",
                     "--trace", str(target)])
    assert code == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert err.count("\n") == 0 and "--trace" in err, err
    assert "simulated" not in captured.out  # nothing was run
