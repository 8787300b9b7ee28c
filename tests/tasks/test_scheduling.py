"""A check hands out its costliest scenarios first, by the wall time each took here last
time; the record names no scenario, and a record that is missing, partial, corrupt or
unwritable only leaves the order by simulated duration."""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path

import pytest

from grader import scheduling
from grader.config import load_config
from grader.grading import grade


@pytest.fixture
def costs(tmp_path, monkeypatch):
    path = tmp_path / "cache" / "scenario-seconds.json"
    monkeypatch.setenv("SALAMANDER_GRADER_COSTS", str(path))
    return path


@pytest.fixture(scope="module")
def scenarios():
    return list(load_config().scenarios.values())


def names(ordered):
    return [s.name for s in ordered]


def test_without_a_record_the_longest_simulation_goes_first(costs, scenarios):
    got = scheduling.costliest_first(scenarios)
    assert names(got) == names(sorted(scenarios, key=lambda s: (-s.duration_s, s.name)))


def test_with_a_time_for_every_scenario_the_costliest_goes_first(costs, scenarios):
    # the reverse of the simulated durations: the record alone decides
    by_duration = sorted(scenarios, key=lambda s: (-s.duration_s, s.name))
    scheduling.remember((s, float(k)) for k, s in enumerate(by_duration))
    assert names(scheduling.costliest_first(scenarios)) == names(by_duration[::-1])
    # a scenario without a time (a new one): back to the durations, no mixed units
    extra = replace(scenarios[0], name="new_one", duration_s=99.0)
    got = scheduling.costliest_first([*scenarios, extra])
    assert got[0] is extra and names(got[1:]) == names(by_duration)


def test_the_record_holds_no_scenario_name_and_keeps_the_newest_time(costs, scenarios):
    first = scenarios[0]
    scheduling.remember([(first, 1.0)])
    scheduling.remember([(first, 2.5), (scenarios[1], 0.25)])
    text = costs.read_text()
    assert all(s.name not in text and s.world not in text for s in scenarios[:2])
    assert sorted(json.loads(text).values()) == [0.25, 2.5]
    assert oct(costs.parent.stat().st_mode & 0o777) == "0o700"  # the folder it made
    assert oct(costs.stat().st_mode & 0o777) == "0o600"


def test_a_folder_it_finds_keeps_its_mode(tmp_path, monkeypatch, scenarios):
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o1777)  # as /tmp is: the record must never take it private
    monkeypatch.setenv("SALAMANDER_GRADER_COSTS", str(shared / "costs.json"))
    scheduling.remember([(scenarios[0], 1.0)])
    assert (shared / "costs.json").is_file()
    assert oct(shared.stat().st_mode & 0o7777) == "0o1777"


def test_a_changed_scenario_is_a_new_one(scenarios):
    s = scenarios[0]
    key = scheduling.scenario_key(s)
    assert scheduling.scenario_key(replace(s, duration_s=s.duration_s + 1)) != key
    assert scheduling.scenario_key(replace(s, world="other")) != key
    assert scheduling.scenario_key(replace(s, description="words")) == key


def test_a_corrupt_or_unwritable_record_is_no_error(costs, scenarios, tmp_path,
                                                    monkeypatch):
    costs.parent.mkdir(parents=True)
    for junk in ("{not json", "[1, 2]", '{"a": "slow", "b": -1}'):
        costs.write_text(junk)
        assert names(scheduling.costliest_first(scenarios)) == names(
            sorted(scenarios, key=lambda s: (-s.duration_s, s.name)))
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    monkeypatch.setenv("SALAMANDER_GRADER_COSTS", str(blocker / "sub" / "costs.json"))
    scheduling.remember([(scenarios[0], 1.0)])  # its folder cannot be made: nothing raised
    assert scheduling.costliest_first(scenarios)


def test_a_check_records_the_time_of_each_scenario_it_ran(costs, bench_config):
    reference = Path(__file__).resolve().parents[2] / "reference" / "salamander_reference.py"
    report = grade(reference, config=bench_config, jobs=2)  # the pool's path
    assert report.score == report.max_score
    recorded = json.loads(costs.read_text())
    ran = bench_config.scenarios_for(list(bench_config.assignment.tasks))
    assert len(ran) >= 2 and {scheduling.scenario_key(s) for s in ran} == set(recorded)
    assert all(v > 0 for v in recorded.values())
