"""Who sees what: each task's Gradescope visibility, and which scenarios are hidden."""

from __future__ import annotations

import shutil

import pytest

from grader.config import ConfigError, default_scenarios_dir, load_config
from grader.config.model import VISIBILITIES
from grader.reports.gradescope_schema import VISIBILITY
from tests.bench_only import bench_only_assignment, bench_only_set


def test_the_visibilities_are_gradescopes_own_words() -> None:
    assert sorted(VISIBILITIES) == sorted(VISIBILITY)


def test_every_task_is_visible_unless_the_assignment_says_otherwise(tmp_path) -> None:
    assert {t.visibility for t in load_config().assignment.tasks.values()} == {"visible"}
    d = bench_only_set(tmp_path / "set")
    text = bench_only_assignment().replace(
        "  swim_legs: {}", "  swim_legs: {visibility: after_due_date}").replace(
        "  walk_body: {}", "  walk_body: {visibility: hidden}")
    (d / "assignment.yaml").write_text(text)
    tasks = load_config(d).assignment.tasks
    assert tasks["swim_legs"].visibility == "after_due_date"
    assert tasks["walk_body"].visibility == "hidden"
    assert tasks["swim_body_wave"].visibility == "visible"


def test_an_unknown_visibility_is_an_error_naming_line_and_choices(tmp_path) -> None:
    d = bench_only_set(tmp_path / "set")
    (d / "assignment.yaml").write_text(bench_only_assignment().replace(
        "  swim_legs: {}", "  swim_legs: {visibility: secret}"))
    with pytest.raises(ConfigError) as err:
        load_config(d)
    text = str(err.value)
    assert "tasks.swim_legs.visibility" in text and "line " in text
    assert all(v in text for v in VISIBILITIES) and "'secret'" in text


def test_a_scenario_is_hidden_unless_the_students_have_it_byte_for_byte(tmp_path) -> None:
    assert load_config().hidden_scenarios == ()
    d = bench_only_set(tmp_path / "set")
    eyes = d / "bench_swim_eyes.yaml"
    eyes.write_text(eyes.read_text().replace("[1.5, 0.3]", "[1.5, 0.35]"))
    shutil.copy(d / "bench_swim.yaml", d / "bench_swim_copy.yaml")  # a new name: hidden
    config = load_config(d)
    assert config.hidden_scenarios == ("bench_swim_copy", "bench_swim_eyes")
    assert not config.scenarios["bench_swim"].hidden  # an unchanged copy is public
    assert set(config.tasks_fed_by_hidden()) == {"swim_body_wave", "swim_legs",
                                                 "obstacle_avoidance"}
    assert (default_scenarios_dir() / "bench_swim_eyes.yaml").is_file()
