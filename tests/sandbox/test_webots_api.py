"""The stand-in ``controller`` module against Webots' own sources, difference by difference.

Each test names the Webots file (repository cyberbotics/webots) whose behaviour it checks.
Most run in the fake world (no physics); the motor tests run the real one for a second.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation

from grader.analysis.waveform import estimate_frequency
from grader.episode import Episode, run_episode, run_in_simulation
from grader.sandbox.limits import Limits

API = CONTROLLERS / "api"
ENDINGS = CONTROLLERS / "endings"


def run_fake(path: Path, duration_s: float = 1.0, limits: Limits = FAST) -> Episode:
    return run_in_simulation(path, lambda: FakeSimulation(duration_s), world="fake",
                             duration_s=duration_s, limits=limits)


def shown(log: str) -> list[tuple[str, object]]:
    out = []
    for line in log.splitlines():
        if line.startswith("{"):
            ((name, value),) = json.loads(line).items()
            out.append((name, value))
    return out


# -- the time base: salamander.wbt (basicTimeStep 4), WbControlledWorld.cpp, robot.py -------

def test_time_base_is_webots_4_ms():
    """salamander.wbt: ``basicTimeStep 4``. robot.py: ``step()`` is ``step(int(basic))``.
    robot.c/WbController.cpp: ``step(0)`` is an immediate request (no time passes).
    WbControlledWorld.cpp: a controller is answered once ``requestTime +
    deltaTimeRequested <= time``, at a 4 ms boundary: 30 ms lasts 32, 1 ms lasts 4."""
    episode = run_fake(API / "time_base.py")
    assert episode.status == "ok", episode.message
    seen = shown(episode.log)
    assert dict(seen)["basic"] == 4.0
    steps = [v for k, v in seen if k == "step"]
    # [asked, returned, ms that passed]; the return value is WbController's "delay": by how
    # much the previous step outlasted the one asked now (30 ms took 32, so 1 ms gets 31)
    assert steps == [[None, 0, 4.0], [0, 0, 0.0], [16, 0, 16.0], [30, 0, 32.0],
                     [1, 31, 4.0], [64, 0, 64.0], [0, 0, 0.0], [32, 32, 32.0]]


def test_each_row_is_stamped_with_the_step_the_controller_took():
    """A controller mixing 32 and 64 ms gets one row per step, at the time it took it
    (WbControlledWorld.cpp answers each request ``deltaTimeRequested`` ms later)."""
    episode = run_fake(API / "mixed_steps.py", 1.0)
    assert episode.status == "ok", episode.message
    rec = episode.recording
    steps = np.round(rec.step_s * 1000).astype(int)
    assert steps[:6].tolist() == [32, 64, 32, 64, 32, 64]
    assert rec.commanded[:4, 8].tolist() == [0.0, 1.0, 2.0, 3.0]
    assert rec.control_steps_ms() == [32, 64]
    assert rec.duration_s <= 1.0


def test_the_wizard_idiom_beats_as_fast_as_in_webots():
    """The Webots wizard's ``robot.step(int(robot.getBasicTimeStep()))`` steps 4 ms in
    Webots (robot.py, salamander.wbt); with a phase term written for 32 ms the wave beats
    at 8 x 1.4 = 11.2 Hz there, and so it does here (the grader used to make it 1.4 Hz)."""
    episode = run_fake(API / "wizard_idiom.py", 1.0)
    assert episode.status == "ok", episode.message
    rec = episode.recording
    assert rec.control_steps_ms() == [4]
    f = estimate_frequency(rec.t, rec.commanded[:, :6], f_min=0.2, f_max=40.0)
    assert f == pytest.approx(11.2, rel=0.02)


def test_the_reference_at_16_ms_gets_full_marks_with_a_note(tmp_path):
    """The handout's controller with CONTROL_STEP = 16 is as right in Webots as at 32
    (phase and step agree): graded on its time stamps, it keeps full marks, and the
    report notes the step. (The grader used to run it at 32 ms a step: a 0.7 Hz wave.)"""
    from grader.grading import grade

    root = Path(__file__).resolve().parents[2]
    source = (root / "reference" / "salamander_reference.py").read_text()
    assert "\nCONTROL_STEP = 32" in source
    path = tmp_path / "salamander.py"
    path.write_text(source.replace("\nCONTROL_STEP = 32", "\nCONTROL_STEP = 16"))
    report = grade(path, task_ids=["swim_body_wave"], jobs=1)
    (task,) = report.tasks
    assert task.score == task.max_score, [d.message for d in task.diagnostics]
    assert [d.code for d in task.diagnostics] == ["control_step"]


LOOP = "while robot.step(CONTROL_STEP) != -1:\n"
MIXED_LOOP = ("k = 0\nwhile robot.step(32 if k % 2 == 0 else 64) != -1:\n"
              "    step_ms = 32 if k % 2 == 0 else 64\n    k += 1\n")
PHASE = "phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0"


@pytest.mark.parametrize(("name", "edit", "full", "hz"), [
    # 32 and 64 ms in turn, the phase advanced by the step just taken: right in Webots
    ("mixed_right", lambda s: s.replace(LOOP, MIXED_LOOP).replace(
        PHASE, PHASE.replace("CONTROL_STEP", "step_ms")), True, 1.4),
    # the same steps with the phase term written for 32 ms: 2 x 32 ms of phase per 96 ms
    ("mixed_phase_32", lambda s: s.replace(LOOP, MIXED_LOOP), False, 1.4 * 64 / 96),
    # 16 ms steps with the phase term written for 32 ms: twice FREQUENCY
    ("at_16_phase_32", lambda s: s.replace("\nCONTROL_STEP = 32", "\nCONTROL_STEP = 16")
     .replace(PHASE, PHASE.replace("CONTROL_STEP", "32")), False, 2.8),
])
def test_the_grade_follows_the_steps_the_controller_took(tmp_path, name, edit, full, hz):
    """WbControlledWorld.cpp answers each ``robot.step(d)`` d ms later (d a multiple of
    4): time is what the controller stepped. The recording's time stamps are those steps,
    so the wave is judged at the frequency it really had: full marks when the phase
    follows the steps taken, ``wrong_frequency`` at the frequency it beat when it does
    not; either way a ``control_step`` note names the steps."""
    from grader.grading import grade

    root = Path(__file__).resolve().parents[2]
    source = (root / "reference" / "salamander_reference.py").read_text()
    assert LOOP in source and PHASE in source
    path = tmp_path / f"{name}.py"
    path.write_text(edit(source))
    (task,) = grade(path, task_ids=["swim_body_wave"], jobs=1).tasks
    codes = [d.code for d in task.diagnostics]
    assert "control_step" in codes
    assert task.metrics["frequency_hz"] == pytest.approx(hz, rel=0.02)
    if full:
        assert task.score == task.max_score, [d.message for d in task.diagnostics]
    else:
        assert "wrong_frequency" in codes and task.score < 0.5 * task.max_score


def test_a_16_ms_controller_is_noted_and_graded_on_its_time_stamps():
    """The template's 32 ms stays the default; a 16 ms step is a note, not a penalty."""
    from grader.config import load_config
    from grader.tasks.context import ScenarioRun, TaskContext
    from grader.tasks.controller_notes import controller_notes

    config = load_config(None)
    scenario = next(iter(config.scenarios.values()))
    run = ScenarioRun(scenario=scenario, status="ok", message="", recording=None,
                      summary={"control_steps_ms": [16], "controller_notes": []})
    task = next(iter(config.assignment.tasks.values()))
    (note,) = controller_notes(TaskContext(config.assignment, task, {scenario.name: run}))
    assert (note.code, note.severity) == ("control_step", "info")
    assert "16 ms" in note.message
    same = ScenarioRun(scenario=scenario, status="ok", message="", recording=None,
                       summary={"control_steps_ms": [32], "controller_notes": []})
    assert controller_notes(TaskContext(config.assignment, task, {scenario.name: same})) == []


# -- motors: motor.c, WbMotor.cpp -------------------------------------------------------------

def test_nan_is_ignored_with_webots_error_and_reported():
    """motor.c: ``wb_motor_set_position`` returns on NaN with "called with an invalid
    'position' argument (NaN)" (the target stays); ``wb_motor_set_velocity`` likewise, and
    refuses a negative velocity in position control; WbMotor.cpp warns above maxVelocity."""
    episode = run_fake(API / "nan_and_inf.py", 0.5)
    assert episode.status == "ok", episode.message
    seen = dict(shown(episode.log))
    assert seen["target_after_nan"] == 0.3
    assert seen["velocity_after_nan"] == 10.0
    assert seen["velocity_after_negative"] == 10.0
    assert seen["leg"] == [math.inf, -2.0]
    assert seen["body_velocity"] == 25.0
    assert ("Error: wb_motor_set_position() called with an invalid 'position' argument "
            "(NaN).") in episode.log
    assert "Error: wb_motor_set_velocity() called with an invalid 'velocity' argument.(NaN)" \
        in episode.log
    assert ("Error: wb_motor_set_velocity() called with negative 'velocity' argument in "
            "position control mode (0.3).") in episode.log
    assert "The requested velocity 25 exceeds 'maxVelocity' = 10." in episode.log
    assert any(n.startswith("ignored NaN: motor_2.setPosition(nan) at nan_and_inf.py line 10")
               for n in episode.controller_notes)
    rec = episode.recording  # (the fake world records what it was sent)
    assert rec.commanded[0, 1] == 0.3 and rec.commanded[0, 6] == math.inf


def test_a_nan_after_a_while_keeps_the_previous_target():
    """motor.c ignores the NaN: the run goes on, with the last target (0.0) held."""
    episode = run_fake(ENDINGS / "nan_position.py", 2.0)
    assert episode.status == "ok", episode.message
    assert np.all(episode.recording.commanded[:, 2] == 0.0)
    assert episode.controller_notes[0].startswith("ignored NaN: motor_3.setPosition(nan)")


def test_the_set_velocity_caps_the_servo_and_inf_is_velocity_control():
    """WbMotor.cpp ``computeCurrentDynamicVelocity``: in position control the P servo's
    output is capped at |targetVelocity| (1 rad/s: at most 0.032 rad per 32 ms, where the
    uncapped servo moves 0.25); with an infinite target the motor turns at the target
    velocity (the legs at 3 rad/s, whatever the infinity's sign)."""
    episode = run_episode(API / "velocity_cap.py", "bench", 1.0, limits=FAST)
    assert episode.status == "ok", episode.message
    rec = episode.recording
    speed = np.diff(rec.measured[:, 0], prepend=0.0) / rec.step_s
    # capped at 1 rad/s all the way: the cap is the motor row's own (maxVelocity), solved
    # with 3 sweeps of the motor rows per solver iteration, so the joint turns at the cap
    # within 1 % (PyBullet's position correction adds that slack on top of the velocity)
    assert np.all(speed <= 1.05)
    assert 0.9 < speed[5:20].mean() <= 1.01
    k = int(np.searchsorted(rec.t, 0.3))
    assert rec.measured[k, 0] < 0.4  # uncapped it is at 1.0 rad within 0.3 s
    legs = rec.measured[:, 6:]
    rate = (legs[-1] - legs[5]) / (rec.t[-1] - rec.t[5])
    assert rate == pytest.approx([3.0] * 4, rel=0.05)
    # a body joint in velocity control turns at its velocity, then its stop holds it
    # (WbMotor: no clamp of an infinite target; the joint's limits are the motor's)
    assert rec.measured[4, 5] == pytest.approx(0.32, abs=0.05)
    assert rec.measured[-1, 5] == pytest.approx(1.13446, abs=0.005)
    # no target to record in velocity control: the angle reached, flagged as such
    assert rec.velocity_control[:, 5:].all() and not rec.velocity_control[:, :5].any()
    assert np.array_equal(rec.commanded[:, 6:], rec.measured[:, 6:])


# -- devices: robot.py, distance_sensor.py/.c, gps.c, keyboard.py, nodes.h, Salamander.proto --

#: include/controller/c/webots/nodes.h, in its order, up to the devices the grader has
NODES_H = (
    "NO_NODE", "APPEARANCE", "BACKGROUND", "BILLBOARD", "BOX", "CAD_SHAPE", "CAPSULE", "COLOR",
    "CONE", "COORDINATE", "CYLINDER", "DIRECTIONAL_LIGHT", "ELEVATION_GRID", "FOG", "GROUP",
    "IMAGE_TEXTURE", "INDEXED_FACE_SET", "INDEXED_LINE_SET", "MATERIAL", "MESH", "MUSCLE",
    "NORMAL", "PBR_APPEARANCE", "PLANE", "POINT_LIGHT", "POINT_SET", "SHAPE", "SPHERE",
    "SPOT_LIGHT", "TEXTURE_COORDINATE", "TEXTURE_TRANSFORM", "TRANSFORM", "VIEWPOINT", "ROBOT",
    "ACCELEROMETER", "ALTIMETER", "BRAKE", "CAMERA", "COMPASS", "CONNECTOR", "DISPLAY",
    "DISTANCE_SENSOR", "EMITTER", "GPS", "GYRO", "INERTIAL_UNIT", "LED", "LIDAR",
    "LIGHT_SENSOR", "LINEAR_MOTOR", "PEN", "POSITION_SENSOR", "PROPELLER", "RADAR",
    "RANGE_FINDER", "RECEIVER", "ROTATIONAL_MOTOR",
)


def test_devices_and_their_values_are_webots():
    episode = run_fake(API / "devices.py", 0.5)
    assert episode.status == "ok", episode.message
    seen = dict(shown(episode.log))
    # Salamander.proto: name "Salamander", no model, 13 devices in its tree's order
    assert (seen["name"], seen["model"], seen["count"]) == ("Salamander", "", 13)
    assert seen["order"] == ["gps", "ds_left", "ds_right", "motor_leg_1", "motor_leg_2",
                             "motor_1", "motor_2", "motor_3", "motor_leg_3", "motor_leg_4",
                             "motor_4", "motor_5", "motor_6"]
    # robot.c: "The index of wb_robot_get_device_by_index() is out of the bounds."
    assert seen["by_index_out"] is True
    assert "Error: The index of wb_robot_get_device_by_index() is out of the bounds." \
        in episode.log
    # robot.py: the message, and None
    assert seen["missing"] is True
    assert 'Device "camera" was not found on robot "Salamander"' in episode.log
    idx = NODES_H.index
    assert seen["node_types"] == [idx("DISTANCE_SENSOR"), idx("GPS"), idx("ROTATIONAL_MOTOR"),
                                  idx("DISTANCE_SENSOR"), idx("GPS"), idx("ROTATIONAL_MOTOR"),
                                  idx("ROBOT")]
    # distance_sensor.py: the table flattened, 3 numbers a row; the proto's table and
    # aperture; type GENERIC and the constants 0..3; min/max of the table's outputs
    assert seen["eye"] == [[0.0, 0.0, 0.0, 0.7, 0.7, 0.0], 0.8, 0, 0, 1, 2, 3, 0.0, 0.7]
    # motor.py over motor.c: acceleration -1 (unlimited), torque 100 (the proto's),
    # multiplier 1, no position sensor or brake; velocity = maxVelocity until set
    assert seen["motor"] == [-1.0, 100.0, 100.0, 1.0, None, None, 0, 0, 20.0, 20.0]
    assert seen["keys"] == [-1, -1]  # keyboard.py: getKeyCode is wb_keyboard_get_key too
    # gps.c: NaN until the first sample; then the head's velocity (fake world: (1, 2, 0))
    assert all(math.isnan(v) for v in seen["gps_speed_before"])
    # robot.py stepBegin/stepEnd over robot.c wb_robot_step_begin/_end: one 32 ms step
    assert seen["step_begin"] == 0 and seen["step_end"] == 0
    assert seen["time_after_begin_end"] == pytest.approx(0.032)
    assert seen["gps_speed"][0] == pytest.approx(math.sqrt(5.0))
    assert seen["gps_speed"][1:] == [[1.0, 2.0, 0.0], 0, 0]


def test_what_the_grader_cannot_simulate_says_so():
    """Webots has them (motor.py ``setTorque``/``setControlPID``, robot.py ``getMouse``/
    ``batterySensorEnable``, supervisor.py, camera.py); the grader does not simulate them,
    and says so with NotAvailableInGrader, never an AttributeError or ImportError."""
    episode = run_fake(API / "devices.py", 0.5)
    seen = dict(shown(episode.log))
    assert seen["unavailable"] == ["Motor.setTorque() (motor_leg_2) is not available in "
                                   "salamander-grader", "Motor.setControlPID() (motor_leg_2) "
                                   "is not available in salamander-grader",
                                   "Robot.getMouse() is not available in salamander-grader",
                                   "Robot.batterySensorEnable() is not available in "
                                   "salamander-grader"]
    assert seen["class_Supervisor"].startswith("Supervisor is not available in "
                                               "salamander-grader")
    assert "the salamander has no such device" in seen["class_Camera"]
    assert seen["supervisor_is_robot"] is True


def test_a_disabled_sensor_prints_webots_error_on_every_read():
    """distance_sensor.c prints the error on each ``wb_distance_sensor_get_value``."""
    episode = run_fake(API / "devices.py", 0.5)
    error = ("Error: wb_distance_sensor_get_value() called for a disabled device! "
             "Please use: wb_distance_sensor_enable().")
    assert episode.log.count(error) == 3


def test_an_unknown_device_is_none_and_the_report_lists_the_devices():
    """robot.py returns None; the 'NoneType' error that follows names the devices."""
    episode = run_fake(ENDINGS / "wrong_device.py", 0.5)
    assert episode.status == "error"
    assert "'NoneType' object has no attribute 'setPosition'" in episode.message
    assert 'Device "motor_7" was not found on robot "Salamander"' in episode.message
    assert "its devices: gps, ds_left, ds_right, motor_leg_1" in episode.message


# -- exact values: WbLookUpTable (the eyes' table clamps) --------------------------------------

def test_an_eye_in_open_space_reads_exactly_its_max():
    """Salamander.proto's lookupTable [0 0 0, 0.7 0.7 0]; WbLookupTable.cpp ``lookup``
    returns the last row's output for ``value >= mInputs[last]`` (the first's below the
    first), so nothing in sight reads 0.7 exactly, never 0.7000000000000001."""
    from grader.world.sensors import through_lookup_table
    from grader.world.simulation import Simulation

    assert through_lookup_table(0.7000000000000001) == 0.7
    assert through_lookup_table(-1e-17) == 0.0
    assert through_lookup_table(0.35) == 0.35
    sim = Simulation("bench", duration_s=0.1)
    readings = sim.reset()
    assert (readings.ds_left, readings.ds_right) == (0.7, 0.7)
    sim.close()


# -- limits, keyboard, sampling: WbMotor.cpp, keyboard.c, WbSensor.cpp ------------------------

def test_a_target_beyond_the_limits_is_clamped_with_webots_warning_bounded_and_noted():
    """WbMotor.cpp ``setTargetPosition``: a finite target beyond [minPosition,
    maxPosition] (when they differ) is clamped and warned ``too big requested position:
    %1 > %2`` (``too low ... <``) each time a step sends it (motor.c sends the step's last
    target; an infinite target is velocity control, never clamped). The grader shows the
    first 10 of a run in the output and notes each motor's first for the report."""
    episode = run_fake(API / "limits_keyboard_sampling.py", 0.5)
    assert episode.status == "ok", episode.message
    log = episode.log
    assert "WARNING: motor_2: too low requested position: -3 < -1.13446" in log
    assert log.count("WARNING: motor_1: too big requested position: 1.5 > 1.13446") == 9
    assert "the next ones are not shown" in log
    assert "motor_3" not in log and "motor_leg_1" not in log
    assert dict(shown(log))["target"] == 1.5  # motor.c keeps what was asked
    notes = [n for n in episode.controller_notes if n.startswith("clamped position: ")]
    assert notes == [
        "clamped position: motor_1.setPosition(1.5) at limits_keyboard_sampling.py line 25: "
        "too big requested position: 1.5 > 1.13446",
        "clamped position: motor_2.setPosition(-3) at limits_keyboard_sampling.py line 29: "
        "too low requested position: -3 < -1.13446"]


def test_the_keyboard_read_while_disabled_prints_webots_error_on_every_call():
    """keyboard.c ``wb_keyboard_get_key``: ``if (keyboard.sampling_period <= 0)`` the
    error, on every call (``getKeyCode`` is the same call in keyboard.py)."""
    episode = run_fake(API / "limits_keyboard_sampling.py", 0.5)
    error = ("Error: wb_keyboard_get_key() called for a disabled device! Please use: "
             "wb_keyboard_enable().")
    assert episode.log.count(error) == 3  # two before enable, one after disable


def test_a_sampling_period_is_counted_in_basic_steps_from_enable():
    """WbSensor.cpp: ``setRefreshRate`` starts the clock at the time of ``enable``;
    ``needToRefresh`` at each basic step once ``elapsedTime() >= mRefreshRate``, then
    ``updateTimer`` restarts it at that step. So 10 ms refreshes at 12, 24, 36 ... (the
    next multiple of 4) and 40 ms at 40, 80, 120 whatever the controller's step; a step
    delivers a new value when a refresh fell within it (8 ms steps here), the value the
    sensor had at that refresh (WbDistanceSensor.cpp ``computeValue`` at the refresh)."""
    episode = run_fake(API / "limits_keyboard_sampling.py", 0.5)
    seen = dict(shown(episode.log))
    assert seen["periods"] == [10, 40]  # getSamplingPeriod: as it was asked
    assert seen["fresh_eye"] == [16, 24, 40, 48, 64, 72, 88, 96]
    assert seen["eye_sampled_at"] == [12, 24, 36, 48, 60, 72, 84, 96]
    assert seen["fresh_gps"] == [40, 80]


def test_a_clamped_target_is_one_note_in_the_report_and_no_penalty():
    """The API's ``clamped position`` notes become one ``clamped_position`` finding per
    task (severity info: Webots clamps and warns, the grade is what the joint did)."""
    from grader.config import load_config
    from grader.tasks.context import ScenarioRun, TaskContext
    from grader.tasks.controller_notes import controller_notes

    config = load_config(None)
    scenario = next(iter(config.scenarios.values()))
    told = ["clamped position: motor_1.setPosition(1.5) at s.py line 9: too big requested "
            "position: 1.5 > 1.13446", "ignored NaN: motor_2.setPosition(nan) at s.py line 3"]
    run = ScenarioRun(scenario=scenario, status="ok", message="", recording=None,
                      summary={"control_steps_ms": [32], "controller_notes": told})
    task = next(iter(config.assignment.tasks.values()))
    notes = controller_notes(TaskContext(config.assignment, task, {scenario.name: run}))
    assert [(n.code, n.severity) for n in notes] == [("ignored_nan", "warning"),
                                                    ("clamped_position", "info")]
    assert "motor_1.setPosition(1.5) at s.py line 9" in notes[1].message
    assert "too big requested position" in notes[1].message


def test_a_target_beyond_the_limits_reaches_the_report_as_one_note(tmp_path):
    """The reference without its clamp and with its swimming amplitude at 1.3 rad asks the
    body joints for more than 1.13446: Webots clamps and warns (WbMotor.cpp); the report
    carries one ``clamped_position`` note (the warnings themselves: the tests above)."""
    from grader.grading import grade

    root = Path(__file__).resolve().parents[2]
    source = (root / "reference" / "salamander_reference.py").read_text()
    clamp = "            angle = min(max(angle, low), high)\n"
    assert clamp in source and "\nSWIM_AMPL = 1.0" in source
    path = tmp_path / "unclamped.py"
    path.write_text(source.replace(clamp, "            pass\n")
                    .replace("\nSWIM_AMPL = 1.0", "\nSWIM_AMPL = 1.3"))
    report = grade(path, task_ids=["swim_body_wave"], jobs=1)
    (task,) = report.tasks
    notes = [d for d in task.diagnostics if d.code == "clamped_position"]
    assert len(notes) == 1 and notes[0].severity == "info"
    assert "unclamped.py line" in notes[0].message
    assert "too big requested position" in notes[0].message


def test_a_sensor_sampled_inside_a_step_reads_the_world_at_that_basic_step():
    """WbSensor.cpp samples at the basic step of the refresh: the grader's world, asked
    to read a sensor k basic steps before a step's end, reads what a step k basic steps
    shorter would have read, and the step's end (and recording) stays what it would have
    been without the sample (bitwise: reading does not move the world)."""
    from grader.world.simulation import Simulation

    targets = np.array([0.4, -0.3, 0.2, -0.1, 0.3, -0.2] + [0.5] * 4)
    sims = [Simulation("walk_flat", duration_s=0.2) for _ in range(4)]
    for sim in sims:
        sim.reset()
    sampled = sims[0].step(targets, 8, None, (2, 0, 5))
    plain = sims[1].step(targets, 8)
    six = sims[2].step(targets, 6)
    three = sims[3].step(targets, 3)
    assert sampled.time == plain.time == 0.032
    assert sampled.ds_left == six.ds_left and sampled.ds_right == plain.ds_right
    assert sampled.gps == three.gps and sampled.gps_velocity == three.gps_velocity
    assert sampled.gps != plain.gps
    a, b = sims[0].recording.trimmed(), sims[1].recording.trimmed()
    assert np.array_equal(a.gps, b.gps) and np.array_equal(a.measured, b.measured)
    for sim in sims:
        sim.close()


def test_a_sample_offset_outside_its_step_breaks_the_protocol():
    """The grader checks what the child says: an offset must fall inside its step."""
    episode = run_fake(API / "bad_sample_offset.py", 0.5)
    assert episode.status == "invalid_command"
    assert "a sensor sample before the step began" in episode.message
    assert episode.recording.n == 1
