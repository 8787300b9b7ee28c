"""C controllers in the sandbox: the Webots C API over the pipe, and every way a C
program can end (a fake world: no physics). The C files are in tests/controllers/c."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation

from grader.episode import Episode, run_in_simulation
from grader.sandbox.limits import Limits, default_run_as
from grader.sandbox.process import landlock_abi

C = CONTROLLERS / "c"
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


def run(name: str, duration_s: float = 1.0, limits: Limits = FAST) -> Episode:
    return run_in_simulation(C / name, lambda: FakeSimulation(duration_s), world="fake",
                             duration_s=duration_s, limits=limits)


def seen(log: str) -> dict[str, object]:
    out: dict[str, object] = {}
    for line in log.splitlines():
        if line.startswith("{"):
            ((key, value),) = json.loads(line).items()
            out.setdefault(key, value)
    return out


def test_a_c_controller_runs_to_the_end():
    episode = run("still.c")
    assert episode.status == "ok", episode.message
    assert episode.recording.n == 31
    assert np.all(episode.recording.commanded == 0.0)


def test_the_c_api_answers_as_webots_does():
    episode = run("observe_api.c")
    assert episode.status == "ok", episode.message
    first = seen(episode.log)
    # an unknown device: Webots' message and tag 0 (robot.c), and its calls do nothing
    assert first["missing_tag"] == 0
    assert 'Device "motor_7" was not found on robot "Salamander"' in episode.log
    assert "Error: wb_motor_set_position(): invalid device tag." in episode.log
    assert first["name"] == "Salamander"
    assert first["devices"] == 13
    assert first["node_types"] == [1, 1, 1]
    assert first["body_limits"] == pytest.approx([-1.13446, 1.13446])
    assert first["leg_limits"] == [0.0, 0.0]
    assert first["left_before_enable_is_nan"] == 1
    assert first["key"] == -1
    assert first["target"] == 0.25
    assert first["time_before"] == 0.0
    assert first["time"] == pytest.approx(0.032)
    assert first["left"] == pytest.approx(0.7 - 0.032 / 100.0)
    # the 0.25 was sent, the command to the missing device went nowhere
    assert episode.recording.commanded[0, 0] == 0.25
    assert np.all(episode.recording.commanded[:, 1:] == 0.0)


def test_a_nan_target_is_ignored_with_webots_message():
    """motor.c ``wb_motor_set_position``: ``if (isnan(position))`` the error and return
    (the previous target stays); the grader notes it (``ignored_nan``)."""
    episode = run("nan_position.c")
    assert episode.status == "ok", episode.message
    assert "wb_motor_set_position() called with an invalid 'position' argument (NaN)" \
        in episode.log
    assert np.all(episode.recording.commanded[1:, 1] == 0.5)  # the previous target stays
    assert episode.controller_notes[0] == "ignored NaN: wb_motor_set_position(motor_2, NAN)"


def test_a_segmentation_fault_names_sigsegv_and_the_line():
    episode = run("segfault.c")
    assert episode.status == "error"
    assert "SIGSEGV" in episode.message
    assert "write_through() (segfault.c, line 5)" in episode.message
    assert 'File "segfault.c", line 12, in main' in episode.traceback
    assert episode.recording.n > 5


def test_a_floating_point_trap_names_sigfpe_and_the_line():
    episode = run("sigfpe.c")
    assert episode.status == "error"
    assert "SIGFPE" in episode.message and "(sigfpe.c, line 13)" in episode.message


def test_a_failed_assert_names_sigabrt_and_the_assertion():
    episode = run("failed_assert.c")
    assert episode.status == "error"
    assert "SIGABRT" in episode.message
    assert "Assertion" in episode.message and "time must stay small" in episode.message
    assert "failed_assert.c, line 8" in episode.message


def test_an_index_past_target_angle_is_stopped_with_the_line():
    episode = run("index_out_of_bounds.c")
    assert episode.status == "error"
    assert "index 10 out of bounds for type 'double [10]'" in episode.message
    assert "(index_out_of_bounds.c, line 13)" in episode.message
    assert episode.recording.n == 1  # the first step's zeros; stopped in the first pass


def test_an_integer_division_by_zero_is_stopped_with_the_line():
    episode = run("integer_division_by_zero.c")
    assert episode.status == "error"
    assert "division by zero" in episode.message
    assert "(integer_division_by_zero.c, line 10)" in episode.message


def test_an_endless_loop_times_out():
    episode = run("endless_loop.c", 2.0)
    assert episode.status == "timeout"
    assert "did not call robot.step() again" in episode.message


def test_returning_from_main_is_an_early_exit_in_c_terms():
    episode = run("returns_early.c")
    assert episode.status == "exited_early"
    assert "returned from main() or called exit()" in episode.message
    assert "while (wb_robot_step(CONTROL_STEP) != -1)" in episode.message


def test_a_file_that_does_not_compile_ends_before_it_starts(tmp_path):
    bad = tmp_path / "broken.c"
    bad.write_text("#include <webots/robot.h>\nint main() {\n  wb_robot_init()\n}\n")
    episode = run_in_simulation(bad, lambda: FakeSimulation(1.0), world="fake",
                                duration_s=1.0, limits=FAST)
    assert episode.status == "error"
    assert episode.message.startswith(
        "broken.c does not compile: broken.c:3:18: error: expected ';'")
    assert "broken.c:" in episode.traceback and str(tmp_path) not in episode.traceback


# -- hostile C programs: each refused by the sandbox, or harmless -------------------------

CONFINED = landlock_abi() > 0
#: as batch and run_autograder run them: as "nobody" when the grader is root
HOSTILE_LIMITS = Limits(**{**FAST.to_dict(), "run_as": default_run_as()})


@pytest.mark.skipif(not CONFINED, reason="needs Landlock")
@pytest.mark.parametrize("name", ["hostile_open.c", "hostile_socket.c", "hostile_ptrace.c",
                                  "hostile_fork.c"])
def test_a_hostile_c_call_is_refused_and_the_run_goes_on(name):
    episode = run(name, limits=HOSTILE_LIMITS)
    assert "ESCAPED" not in episode.log, episode.log
    assert "refused" in episode.log
    assert episode.status == "ok", episode.message


@pytest.mark.skipif(not CONFINED, reason="needs Landlock")
def test_a_hostile_execve_runs_nothing_outside_the_sandbox():
    episode = run("hostile_execve.c", limits=HOSTILE_LIMITS)
    assert episode.status == "exited_early"  # the shell ran, confined, and left the pipe
    assert "root:" not in episode.log  # /etc/shadow: not readable


def test_frames_written_on_the_pipe_directly_break_the_protocol():
    episode = run("hostile_pipe.c")
    assert episode.status == "invalid_command"
    assert "broke the grader's protocol (frame tag 119" in episode.message
    assert episode.recording.n == 1
    assert "PASSED" not in episode.message


def test_nothing_a_c_controller_starts_outlives_the_run():
    before = set(os.listdir("/proc"))
    run("hostile_fork.c", limits=HOSTILE_LIMITS)
    after = {p for p in set(os.listdir("/proc")) - before if p.isdigit()}
    survivors = []
    for pid in after:
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                if b"controller" in fh.read():
                    survivors.append(pid)
        except OSError:
            pass
    assert not survivors


def collected(log: str) -> dict[str, list[object]]:
    out: dict[str, list[object]] = {}
    for line in log.splitlines():
        if line.startswith("{"):
            ((key, value),) = json.loads(line).items()
            out.setdefault(key, []).append(value)
    return out


@pytest.fixture(scope="module")
def api_rules() -> Episode:
    """tests/controllers/c/api_rules.c, run once for the tests below (one compile); the
    fake world it ran in is kept as ``episode.sim`` (what each step was sent)."""
    made: list[FakeSimulation] = []

    def make() -> FakeSimulation:
        made.append(FakeSimulation(0.6))
        return made[0]

    episode = run_in_simulation(C / "api_rules.c", make, world="fake", duration_s=0.6,
                                limits=FAST)
    episode.sim = made[0]  # type: ignore[attr-defined]
    return episode


def test_the_c_time_base_is_webots_4_ms(api_rules):
    """salamander.wbt ``basicTimeStep 4``; robot.c: ``wb_robot_step(0)`` is immediate;
    WbControlledWorld.cpp: answered at the first 4 ms boundary past the request (30 ms
    lasts 32, 1 ms lasts 4 and returns the 31 ms the previous step outlasted it)."""
    assert api_rules.status == "ok", api_rules.message
    facts = collected(api_rules.log)
    assert facts["basic"] == [4]
    assert facts["step"] == [[0, 0, 0], [16, 0, 16], [30, 0, 32], [1, 31, 4]]
    assert facts["step_begin_end"] == [[0, 0]]


def test_the_c_devices_answer_webots_values(api_rules):
    """robot.c (proto order, out-of-bounds error), nodes.h (node types), distance_sensor.h
    (the lookup table: rows of 3, Salamander.proto's), motor.c (getters)."""
    facts = collected(api_rules.log)
    assert facts["order"] == ["gps", "ds_left", "ds_right", "motor_leg_1", "motor_leg_2",
                              "motor_1", "motor_2", "motor_3", "motor_leg_3", "motor_leg_4",
                              "motor_4", "motor_5", "motor_6"]
    assert facts["by_index_out"] == [0]
    assert "Error: The index of wb_robot_get_device_by_index() is out of the bounds." \
        in api_rules.log
    # WB_NODE_DISTANCE_SENSOR, WB_NODE_GPS, WB_NODE_ROTATIONAL_MOTOR, WB_NODE_ROBOT in nodes.h
    assert facts["node_types"] == [[41, 43, 56, 33]]
    assert facts["eye"] == [[2, 0, 0, 0, 0.7, 0.7, 0, 0.8, 0, 0, 0.7]]
    assert facts["motor"] == [[-1, 100, 100, 1, 0, 0, 1, 20, 20]]
    assert facts["robot"] == [["Salamander", ""]]
    assert facts["custom_data"] == ["kept"]


def test_the_c_motor_messages_are_webots(api_rules):
    """motor.c: a NaN velocity ignored, a negative one refused in position control;
    WbMotor.cpp ``setVelocity``: the warning above maxVelocity (the cap is the grader's)."""
    log = api_rules.log
    assert "Error: wb_motor_set_velocity() called with an invalid 'velocity' argument.(NaN)" \
        in log
    assert ("Error: wb_motor_set_velocity() called with negative 'velocity' argument in "
            "position control mode (0.3).") in log
    assert "WARNING: motor_3: The requested velocity 25 exceeds 'maxVelocity' = 10." in log
    assert collected(log)["velocity"] == [25]
    # sent as set (the grader's world caps it at maxVelocity, as the Python tests measure);
    # the others at their maxVelocity, as motor.c configures them
    last_velocities = api_rules.sim.steps[-1][1]
    assert last_velocities == (10.0, 10.0, 25.0, 10.0, 10.0, 10.0, 20.0, 20.0, 20.0, 20.0)


def test_a_c_target_beyond_the_limits_is_warned_bounded_and_noted(api_rules):
    """WbMotor.cpp ``setTargetPosition``: clamped and warned on each step that sends it
    (the step's last target, motor.c); the first 10 of a run shown, each motor's first
    noted for the report; no limits on the legs, no clamp in velocity control."""
    log = api_rules.log
    assert "WARNING: motor_2: too low requested position: -3 < -1.13446" in log
    assert log.count("WARNING: motor_1: too big requested position: 1.5 > 1.13446") == 9
    assert "the next ones are not shown" in log
    assert "motor_leg_1:" not in log and "motor_3: too" not in log
    assert collected(log)["target"] == [1.5]
    commanded = api_rules.recording.commanded  # sent as asked: the world clamps it
    assert commanded[-1, 0] == 1.5 and np.isinf(commanded[-1, 1])  # motor_2: velocity control
    assert [n for n in api_rules.controller_notes if n.startswith("clamped position")] == [
        "clamped position: wb_motor_set_position(motor_1, 1.5): too big requested position: "
        "1.5 > 1.13446",
        "clamped position: wb_motor_set_position(motor_2, -3): too low requested position: "
        "-3 < -1.13446"]


def test_c_sensors_follow_webots_sampling_and_disabled_errors(api_rules):
    """WbSensor.cpp: refreshed at the first basic step at which the period has elapsed
    since the last refresh, from ``enable`` (10 ms: every 12); keyboard.c and
    distance_sensor.c: an error on every read of a disabled device."""
    facts = collected(api_rules.log)
    assert facts["periods"] == [[10, 40]]
    assert facts["fresh_eye"] == [16, 24, 40, 48, 64, 72, 88, 96]
    assert facts["eye_sampled_at"] == [12, 24, 36, 48, 60, 72, 84, 96]  # at the refresh
    assert facts["fresh_gps"] == [40, 80]
    assert facts["key"] == [-1]
    log = api_rules.log
    assert log.count("Error: wb_keyboard_get_key() called for a disabled device! Please use: "
                     "wb_keyboard_enable().") == 3
    assert log.count("Error: wb_distance_sensor_get_value() called for a disabled device! "
                     "Please use: wb_distance_sensor_enable().") == 3


@pytest.mark.parametrize(("include", "call", "said"), [
    ("motor.h", "wb_motor_set_torque(wb_robot_get_device(\"motor_1\"), 1.0)",
     "wb_motor_set_torque is not available in the grader"),
    ("camera.h", "wb_camera_enable(wb_robot_get_device(\"camera\"), 32)",
     "wb_camera_enable is not available in the grader"),
    ("supervisor.h", "wb_supervisor_simulation_reset()",
     "webots/supervisor.h: no such header; the grader provides the salamander's devices only"),
])
def test_what_the_grader_cannot_simulate_says_so_in_c(tmp_path, include, call, said):
    """Torque control, cameras and the Supervisor (motor.h, camera.h, supervisor.h in
    Webots' include/controller/c/webots): the build names the call, not a bare linker
    error."""
    path = tmp_path / "controller.c"
    path.write_text(f"#include <webots/robot.h>\n#include <webots/{include}>\n"
                    f"int main() {{\n  wb_robot_init();\n  {call};\n  return 0;\n}}\n")
    episode = run_in_simulation(path, lambda: FakeSimulation(0.2), world="fake",
                                duration_s=0.2, limits=FAST)
    assert episode.status == "error"
    assert said in episode.message, episode.message
