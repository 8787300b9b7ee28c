"""Assignment and scenario files: the shipped set loads; bad files name file, key, line."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from grader.config import ConfigError, default_scenarios_dir, load_config, load_scenario
from grader.tasks.registry import TASK_IDS
from tests.bench_only import bench_only_set


def test_shipped_set_loads_with_the_handout_constants():
    cfg = load_config()
    c = cfg.assignment.constants
    assert (c.CONTROL_STEP, c.FREQUENCY, c.SWIM_AMPL, c.WALK_AMPL, c.L, c.b, c.WATER_LEVEL) == (
        32, 1.4, 1.0, 0.6, 5, 1, 0.0)
    assert c.WALK_BODY_PROFILE == (1, 1, 1, 1, 1, 1)
    assert tuple(cfg.assignment.tasks) == TASK_IDS
    assert cfg.assignment.max_score() == 100
    points = {t: cfg.assignment.tasks[t].points for t in TASK_IDS}
    assert points == {"swim_body_wave": 25, "swim_legs": 10, "walk_body": 15, "walk_legs": 20,
                      "obstacle_avoidance": 20, "amphibious_course": 10}
    assert cfg.assignment.tasks["obstacle_avoidance"].option("bang_bang_penalty") == 0


def test_bench_scripted_sensors_fix_mode_and_play_obstacles():
    cfg = load_config()
    swim = cfg.scenarios["bench_swim"].sensors
    assert swim.gps(1.0)[2] == -0.1 and swim.eyes(2.0) == (0.7, 0.7)
    eyes = cfg.scenarios["bench_swim_eyes"].sensors.eyes
    assert eyes(0.2) == (0.7, 0.7)
    assert eyes(1.0) == (0.5, 0.7) and eyes(3.0) == (0.1, 0.7) and eyes(6.0) == (0.7, 0.1)


def _copy_set(tmp_path: Path) -> Path:
    d = tmp_path / "set"
    shutil.copytree(default_scenarios_dir(), d)
    return d


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def test_unknown_key_names_file_line_key_and_allowed_keys(tmp_path):
    d = _copy_set(tmp_path)
    _edit(d / "bench_swim.yaml", "duration_s: 6.5", "duration_s: 6.5\ndurration: 4")
    with pytest.raises(ConfigError) as err:
        load_config(d)
    text = str(err.value)
    assert "bench_swim.yaml" in text and "line 8" in text
    assert "unknown key 'durration'" in text and "duration_s" in text


def test_wrong_type_in_assignment_names_key_path(tmp_path):
    d = _copy_set(tmp_path)
    _edit(d / "assignment.yaml", "FREQUENCY: 1.4", "FREQUENCY: fast")
    with pytest.raises(ConfigError) as err:
        load_config(d)
    assert "assignment.yaml" in str(err.value)
    assert "constants.FREQUENCY" in str(err.value) and "expected number" in str(err.value)


def test_unknown_tolerance_key_is_an_error(tmp_path):
    d = _copy_set(tmp_path)
    _edit(d / "assignment.yaml", "swim_body_wave: {}",
          "swim_body_wave: {tolerances: {lag_degrees: 12}}")
    with pytest.raises(ConfigError, match="unknown key 'lag_degrees'"):
        load_config(d)


def test_yaml_syntax_error_gives_line(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_text("world: bench\nduration_s: [3\nfeeds: [swim_legs]\n")
    with pytest.raises(ConfigError) as err:
        load_scenario(p)
    assert "broken.yaml, line" in str(err.value) and "YAML syntax error" in str(err.value)


def test_duplicate_key_is_an_error(tmp_path):
    p = tmp_path / "dup.yaml"
    p.write_text("world: bench\nduration_s: 3\nduration_s: 4\nfeeds: [swim_legs]\n")
    with pytest.raises(ConfigError, match=r"line 3.*duplicate key 'duration_s'"):
        load_scenario(p)


def test_unknown_world_lists_known_worlds(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("world: moon\nduration_s: 3\nfeeds: [swim_legs]\n")
    with pytest.raises(ConfigError, match=r"unknown world 'moon'; known worlds: .*bench"):
        load_scenario(p)


def test_eye_reading_out_of_range(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("world: bench\nduration_s: 3\nfeeds: [obstacle_avoidance]\n"
                 "sensors:\n  eyes: {left: 0.9, right: 0.7}\n")
    with pytest.raises(ConfigError, match=r"0 to 0\.7"):
        load_scenario(p)


def test_hidden_set_without_assignment_uses_the_default(tmp_path):
    d = tmp_path / "hidden"
    d.mkdir()
    for name in ("bench_swim", "bench_walk", "bench_swim_eyes", "webots_world"):
        shutil.copy(default_scenarios_dir() / f"{name}.yaml", d)
    cfg = load_config(d)
    assert sorted(cfg.scenarios) == ["bench_swim", "bench_swim_eyes", "bench_walk",
                                     "webots_world"]
    assert cfg.assignment.max_score() == 100


def test_task_without_scenario_is_an_error(tmp_path):
    d = tmp_path / "hidden"
    d.mkdir()
    shutil.copy(default_scenarios_dir() / "bench_swim.yaml", d)
    with pytest.raises(ConfigError, match="no scenario feeds task 'walk_body'"):
        load_config(d)


def test_prerequisite_must_be_a_task(tmp_path):
    d = _copy_set(tmp_path)
    _edit(d / "assignment.yaml", "obstacle_avoidance: {}",
          "obstacle_avoidance: {prerequisites: [swim_body_wav]}")
    with pytest.raises(ConfigError, match=r"tasks\.obstacle_avoidance\.prerequisites"):
        load_config(d)


def test_hold_body_and_start_pose_are_read_and_default_to_never():
    cfg = load_config()
    assert cfg.scenarios["walk_flat"].hold_body == "always"
    course = cfg.scenarios["webots_world"]
    assert course.hold_body == "walking"
    assert course.start.position == (-3.0, -1.5, 0.18) and course.start.yaw_deg == 90
    assert course.start.pitch_deg == 5.0
    assert cfg.scenarios["walk_flat"].start is None
    assert cfg.scenarios["walk_wall"].hold_body == "never"
    assert cfg.scenarios["swim_wall"].hold_body == "never"


def test_a_start_pitch_beyond_a_quarter_turn_is_an_error(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("world: webots_world\nduration_s: 5\nfeeds: [amphibious_course]\n"
                 "start: {position: [0, 0, 0.1], pitch_deg: 120}\n")
    with pytest.raises(ConfigError, match="pitch_deg"):
        load_config(tmp_path)


def test_hold_body_must_be_a_known_choice(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("world: walk_flat\nduration_s: 3\nhold_body: sometimes\nfeeds: [walk_legs]\n")
    with pytest.raises(ConfigError, match=r"line 3.*hold_body.*never, walking, always"):
        load_scenario(p)


def test_walk_wall_carries_no_points_by_default():
    weights = load_config().assignment.tasks["obstacle_avoidance"].weights
    assert weights["walking_avoids_walls"] == 0 and weights["world_avoids_walls"] > 0


def test_the_assignment_file_holds_only_overrides_and_the_defaults_are_the_specs():
    from grader.tasks.registry import TASK_SPECS

    cfg = load_config()
    for tid, spec in TASK_SPECS.items():
        task = cfg.assignment.tasks[tid]
        assert task.points == spec.points and task.prerequisites == spec.prerequisites
        assert task.weights == spec.weights
        assert task.tolerances == {k: v[0] for k, v in spec.tolerances.items()}
        assert task.options == {k: o.default for k, o in spec.options.items()}


def test_a_required_gait_must_be_named(tmp_path):
    d = _copy_set(tmp_path)
    _edit(d / "assignment.yaml", "walk_legs: {}", "walk_legs: {required_gaits: [gallop]}")
    with pytest.raises(ConfigError, match=r"tasks\.walk_legs\.required_gaits") as err:
        load_config(d)
    assert "'gallop'" in str(err.value) and "trot" in str(err.value)
    _edit(d / "assignment.yaml", "walk_legs: {required_gaits: [gallop]}",
          "walk_legs: {required_gaits: [pace]}")
    assert load_config(d).assignment.tasks["walk_legs"].option("required_gaits") == ("pace",)


def test_the_eye_range_and_hold_body_choices_are_the_worlds():
    from grader.config.model import EYE_RANGE_M
    from grader.world import sensors, simulation
    from grader.world.gait_mode import HOLD_BODY_CHOICES

    assert EYE_RANGE_M == sensors.EYE_RANGE
    assert simulation.HOLD_BODY_CHOICES is HOLD_BODY_CHOICES


def test_a_set_that_cannot_show_a_part_it_pays_for_is_refused(tmp_path):
    """A part no run can show would be left out of its task's score (its weight going to
    the parts shown): a set without world scenarios must say so by giving it weight 0."""
    from grader.config import require_every_part_shown

    config = load_config(bench_only_set(tmp_path / "bench", assignment=False))
    with pytest.raises(ConfigError) as err:
        require_every_part_shown(config)
    message = str(err.value)
    for part in ("swim_body_wave: swims_forward", "walk_legs: walks_forward, upright",
                 "obstacle_avoidance: world_avoids_walls",
                 "amphibious_course: reached_water, mode_transition, swims_on, avoids_walls"):
        assert part in message
    assert "walking_avoids_walls" not in message  # weight 0 by default: nothing paid for it
    assert "tasks.walk_legs.weights: {walks_forward: 0, upright: 0}" in message
    # asked for the bench tasks only, nothing is missing
    require_every_part_shown(config, ["swim_legs", "walk_body"])
    require_every_part_shown(load_config())  # the shipped set shows every part


def test_a_set_that_gives_the_parts_it_cannot_show_weight_0_is_accepted(tmp_path):
    from grader.config import require_every_part_shown

    require_every_part_shown(load_config(bench_only_set(tmp_path / "bench")))


def test_the_package_names_load_on_first_use_and_all_resolve() -> None:
    """grader.config loads each public name from its module when it is first asked for
    (a command that needs only ConfigError does not load the validator): every name of
    ``__all__`` resolves, to the defining module's object."""
    import importlib

    import grader.config as config

    for name in config.__all__:
        value = getattr(config, name)
        module = importlib.import_module(f"grader.config.{config._WHERE[name]}")
        assert value is getattr(module, name)
    assert sorted(config.__all__) == sorted(config._WHERE)
    with pytest.raises(AttributeError):
        config.no_such_name  # noqa: B018
