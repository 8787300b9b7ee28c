"""A bench run is not stepped: on the stand, touching nothing, with every reading
scripted, the controller sees nothing of the physics and the grading reads its targets,
so the joints follow Webots' ideal servo and the pose is set from it. A controller that
asks for what only the physics answers (velocity control) is replayed with stepping from
the start. Every bench grade and finding is the same as with stepping."""

from __future__ import annotations

import math
import tempfile
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

import grader.world.simulation as simulation
from grader.config import load_config
from grader.grading import grade, run_scenario
from grader.world.recording import Recording
from grader.world.robot import MAX_VELOCITIES, WEBOTS_P
from grader.world.sensors import SensorScript
from grader.world.simulation import PHYSICS_STEP, Simulation
from tests.bench_only import bench_only_set
from tests.controllers import variants

REPO = Path(__file__).resolve().parents[2]
REFERENCE = REPO / "reference" / "salamander_reference.py"
CONTROLLERS = REPO / "tests" / "controllers"

SWIM = SensorScript(eyes=lambda t: (0.7, 0.7), gps=lambda t: (0.0, 0.0, -0.1))
#: the arrays that are the controller's or the script's, never the physics'
SCRIPTED = ("t", "commanded", "applied", "velocity_control", "eyes", "gps", "mode")


def wave(k: int) -> np.ndarray:
    phase = -1.4 * 2 * math.pi * 0.032 * k
    t = np.array([0.5 * ((i / 5 + 1) / 2) * math.sin(2 * math.pi * i / 5 + phase)
                  for i in range(6)] + [0.0] * 4)
    t[6:] = [phase, phase + math.pi, phase, phase + math.pi]  # legs turning (position)
    return t


#: (targets, physics steps, velocities) of each control step
Steps = list[tuple[np.ndarray, int, tuple | None]]
#: the sensors sampled 2 and 1 physics steps before the end of every fifth step
OFFSETS = {k: (2, 0, 1) for k in range(0, 80, 5)}


def drive(sim: Simulation, steps: Steps) -> tuple[Recording, list]:
    """The recording, and the readings the controller would have been sent."""
    sim.reset()
    sent = [sim.step(targets, n, velocities, OFFSETS.get(k, (0, 0, 0)))
            for k, (targets, n, velocities) in enumerate(steps)]
    sim.close()
    return sim.recording.trimmed(), sent


def run(steps: Steps, *, stepping: bool, script: SensorScript | None = SWIM,
        world: str = "bench", monkeypatch: pytest.MonkeyPatch) -> tuple[Recording, bool]:
    rec, _, kinematic = run_sent(steps, stepping=stepping, script=script, world=world,
                                 monkeypatch=monkeypatch)
    return rec, kinematic


def run_sent(steps: Steps, *, stepping: bool, script: SensorScript | None = SWIM,
             world: str = "bench", monkeypatch: pytest.MonkeyPatch
             ) -> tuple[Recording, list, bool]:
    monkeypatch.setattr(simulation, "BENCH_WITHOUT_STEPPING", not stepping)
    sim = Simulation(world, duration_s=3.0, sensor_script=script)
    rec, sent = drive(sim, steps)
    return rec, sent, sim.kinematic


def arrays(rec: Recording) -> list[str]:
    return [f.name for f in fields(rec) if isinstance(getattr(rec, f.name), np.ndarray)]


def ideal_servo(steps: Steps) -> np.ndarray:
    """Webots' servo written out: v = clamp(P (target - q), +-cap), q += v dt."""
    q, caps, rows = np.zeros(10), np.array(MAX_VELOCITIES), []
    for targets, n, velocities in steps:
        if velocities is not None:
            caps = np.maximum(np.minimum(np.abs(velocities), MAX_VELOCITIES), 1e-9)
        for _ in range(n):
            q = q + np.clip(WEBOTS_P * (targets - q), -caps, caps) * PHYSICS_STEP
        rows.append(q)
    return np.array(rows)


POSITION_STEPS = [(wave(k), 8 if k % 3 else 4, None) for k in range(60)] + [
    (wave(60), 8, (1.0,) * 6 + (5.0,) * 4)] + [(wave(k), 8, None) for k in range(61, 80)]


def test_a_scripted_bench_run_is_not_stepped_and_follows_the_ideal_servo(monkeypatch):
    kin, kin_sent, was_kinematic = run_sent(POSITION_STEPS, stepping=False,
                                            monkeypatch=monkeypatch)
    assert was_kinematic
    np.testing.assert_allclose(kin.measured, ideal_servo(POSITION_STEPS), atol=1e-12)
    stepped, stepped_sent, stepped_kinematic = run_sent(POSITION_STEPS, stepping=True,
                                                        monkeypatch=monkeypatch)
    assert not stepped_kinematic
    assert kin_sent == stepped_sent  # what the controller is sent, samples inside steps too
    for name in SCRIPTED:
        np.testing.assert_array_equal(getattr(kin, name), getattr(stepped, name), name)
    # PyBullet's iterative solver follows the ideal servo within a few hundredths of a
    # radian in the air (the legs' reactions shake the body joints): the same motion
    assert np.sqrt(np.mean((kin.measured - stepped.measured) ** 2)) < 0.05
    # the pose moves with the joints (the recording's spine is not frozen)
    assert np.ptp(kin.spine[:, 8, 1]) > 0.01
    assert np.sqrt(np.mean((kin.spine - stepped.spine) ** 2)) < 0.02
    np.testing.assert_array_equal(kin.base_pos, stepped.base_pos)


@pytest.mark.parametrize("at", [0, 25])
def test_velocity_control_replays_the_run_with_stepping_bit_for_bit(monkeypatch, at):
    spin = wave(at).copy()
    spin[7] = math.inf  # a leg in velocity control (setPosition(INFINITY))
    steps = [*POSITION_STEPS[:at], (spin, 8, None), *POSITION_STEPS[at + 1:50]]
    lazy, still_kinematic = run(steps, stepping=False, monkeypatch=monkeypatch)
    assert not still_kinematic
    stepped, _ = run(steps, stepping=True, monkeypatch=monkeypatch)
    assert lazy.n == stepped.n == len(steps)
    for name in arrays(stepped):
        np.testing.assert_array_equal(getattr(lazy, name), getattr(stepped, name), name)


def test_a_far_target_is_velocity_control_too(monkeypatch):
    far = wave(10).copy()
    far[6] = 2.0e6
    steps = [*POSITION_STEPS[:10], (far, 8, None), *POSITION_STEPS[11:20]]
    lazy, kinematic = run(steps, stepping=False, monkeypatch=monkeypatch)
    stepped, _ = run(steps, stepping=True, monkeypatch=monkeypatch)
    assert not kinematic
    np.testing.assert_array_equal(lazy.measured, stepped.measured)


@pytest.mark.parametrize(("world", "script"), [
    ("bench", SensorScript(eyes=lambda t: (0.7, 0.7))),  # the GPS from the physics
    ("bench", SensorScript(gps=lambda t: (0.0, 0.0, 0.1))),  # the eyes cast rays
    ("bench", None),
    ("walk_flat", SWIM),  # free, on the ground
])
def test_a_run_whose_readings_the_physics_gives_is_stepped(monkeypatch, world, script):
    _, kinematic = run(POSITION_STEPS[:5], stepping=False, script=script, world=world,
                       monkeypatch=monkeypatch)
    assert not kinematic


# -- the grades ----------------------------------------------------------------------------

#: the reference, and mistakes that each bench-fed task catches (each its own check)
GRADED = ("reference", "frequency_doubled", "walk_legs_in_phase", "offset_sign_flipped")
#: controllers of the API's corners, on one bench scenario each
API = {"velocity_cap.py": "bench_swim", "mixed_steps.py": "bench_walk",
       "limits_keyboard_sampling.py": "bench_swim_eyes", "float_step.py": "bench_walk_eyes",
       "bad_sample_offset.py": "bench_walk"}


def _findings(report) -> list:
    return [(t.id, t.score, t.status, [d.to_dict() for d in t.diagnostics])
            for t in report.tasks]


def _graded_both_ways(monkeypatch, controller: Path, scenarios: Path) -> tuple[list, list]:
    out = []
    for no_stepping in (True, False):
        monkeypatch.setattr(simulation, "BENCH_WITHOUT_STEPPING", no_stepping)
        out.append(_findings(grade(controller, scenarios_dir=scenarios, jobs=1)))
    return out[0], out[1]


@pytest.fixture(scope="module")
def bench_set() -> Path:
    return bench_only_set(Path(tempfile.mkdtemp(prefix="bench-set-")) / "bench")


@pytest.mark.parametrize("name", GRADED)
def test_every_bench_grade_and_finding_is_the_same_without_stepping(monkeypatch, tmp_path,
                                                                    bench_set, name):
    controller = REFERENCE if name == "reference" else variants.write(name, tmp_path)
    without, with_stepping = _graded_both_ways(monkeypatch, controller, bench_set)
    assert without == with_stepping
    assert sum(score for _, score, _, _ in without) > 0  # graded, not refused


@pytest.mark.parametrize("name", sorted(API))
def test_the_apis_corners_run_the_same_without_stepping(monkeypatch, name):
    """What a task is given (status, message, output, the scripted arrays) is the same."""
    scenario = load_config().scenarios[API[name]]
    runs = []
    for no_stepping in (True, False):
        monkeypatch.setattr(simulation, "BENCH_WITHOUT_STEPPING", no_stepping)
        runs.append(run_scenario(str(CONTROLLERS / "api" / name), scenario))
    without, with_stepping = runs
    assert (without.status, without.message) == (with_stepping.status, with_stepping.message)
    assert without.summary["controller_output"] == with_stepping.summary["controller_output"]
    for array in SCRIPTED:
        np.testing.assert_array_equal(getattr(without.recording, array),
                                      getattr(with_stepping.recording, array), array)
