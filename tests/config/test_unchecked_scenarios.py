"""A check starts its scenarios from the folder read without validation
(``unchecked_scenarios``), and keeps the runs only if the validated folder gives the
same scenarios: for a valid folder the two agree, scenario for scenario, hidden flags
included; a folder that is not valid stops what was started and is reported as ever."""

from __future__ import annotations

import multiprocessing
import shutil
from pathlib import Path

import pytest

import grader.grading as grading
from grader.config import ConfigError, default_scenarios_dir, load_config
from grader.config.loader import unchecked_scenarios
from grader.tasks.registry import TASK_IDS

REFERENCE = Path(__file__).resolve().parents[2] / "reference" / "salamander_reference.py"


@pytest.mark.parametrize("tasks", [None, *([t] for t in TASK_IDS), ["swim_legs", "walk_legs"]])
def test_the_shipped_set_reads_as_the_validated_load_gives_it(tasks) -> None:
    expected = load_config().scenarios_for(tasks or list(TASK_IDS))
    assert unchecked_scenarios(None, tasks) == expected
    assert expected  # (an empty list would agree with anything)


def test_a_hidden_set_reads_with_its_hidden_flags(tmp_path: Path) -> None:
    for f in default_scenarios_dir().glob("*.yaml"):
        shutil.copy(f, tmp_path / f.name)
    edited = tmp_path / "swim_pool.yaml"
    edited.write_text(edited.read_text().replace("duration_s: 15.0", "duration_s: 14.0"))
    expected = load_config(tmp_path).scenarios_for(list(TASK_IDS))
    read = unchecked_scenarios(tmp_path)
    assert read == expected
    assert [s.name for s in read if s.hidden] == ["swim_pool"]


@pytest.mark.parametrize("broken", [
    "world: [unclosed\n",                      # not YAML
    "duration_s: 5\nfeeds: [swim_legs]\n",     # no world
    "world: bench\nduration_s: five\nfeeds: [swim_legs]\n",
])
def test_files_it_cannot_read_give_nothing(tmp_path: Path, broken: str) -> None:
    shutil.copy(default_scenarios_dir() / "bench_swim.yaml", tmp_path)
    (tmp_path / "broken.yaml").write_text(broken)
    assert unchecked_scenarios(tmp_path) is None


def test_an_unknown_task_gives_nothing() -> None:
    assert unchecked_scenarios(None, ["swim_legs", "no_such_task"]) is None


def _started_runs(monkeypatch) -> list[list[str]]:
    """The scenario names each pool of workers was given, as grade() submits them."""
    submitted: list[list[str]] = []
    real = grading._Workers.submit

    def submit(self, controller, scenarios, *args):
        submitted.append([s.name for s in scenarios])
        return real(self, controller, scenarios, *args)

    monkeypatch.setattr(grading._Workers, "submit", submit)
    return submitted


def test_the_runs_start_before_the_folder_is_validated(monkeypatch) -> None:
    submitted = _started_runs(monkeypatch)
    real_load = load_config
    seen: list[int] = []

    def load(directory=None):
        seen.append(len(submitted))
        return real_load(directory)

    monkeypatch.setattr("grader.config.load_config", load)
    tasks = ["swim_legs", "walk_body"]
    report = grading.grade(REFERENCE, task_ids=tasks, jobs=2)
    assert seen == [1]  # one pool was running when the validated load began
    assert submitted == [[s.name for s in real_load().scenarios_for(tasks)]]
    assert len(submitted[0]) > 1 and report.score == report.max_score


def test_a_folder_that_reads_but_is_not_valid_stops_its_runs(tmp_path: Path,
                                                             monkeypatch) -> None:
    """Two bench files that read, one with a key the schema refuses: their runs were
    started, they are stopped, and the folder's error is the one a check reports."""
    submitted = _started_runs(monkeypatch)
    for name in ("bench_swim", "bench_walk"):
        shutil.copy(default_scenarios_dir() / f"{name}.yaml", tmp_path)
    bad = tmp_path / "bench_swim.yaml"
    bad.write_text(bad.read_text() + "colour: blue\n")
    with pytest.raises(ConfigError) as error:
        grading.grade(REFERENCE, scenarios_dir=tmp_path, task_ids=["swim_legs", "walk_body"],
                      jobs=2)
    assert "bench_swim.yaml" in str(error.value) and "colour" in str(error.value)
    assert len(submitted) == 1
    assert not multiprocessing.active_children()  # ended before the error is raised
