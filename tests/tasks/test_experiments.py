"""Cause by experiment: a failed world part run again with one term replaced.

The seam (grader.episode.TargetTransform) changes only what the world applies; the
experiments run only on a failed world part whose bench parts pass, at most
grader.experiment.MAX_RUNS times, and name the replacement that makes the part pass, in
C and in Python.
"""

from __future__ import annotations

import numpy as np
import pytest

from grader.episode import run_in_simulation
from grader.experiment import MAX_RUNS, Experimenter
from grader.grading import grade
from grader.tasks.result import Diagnostic, TaskResult
from tests.controllers import c_variants, variants
from tests.sandbox.fake_simulation import FakeSimulation
from tests.tasks.conftest import scenario_subset

OFFSET = 0.2


@pytest.fixture(scope="module")
def swim_config(tmp_path_factory):
    """The swimming bench and open water: what swim_body_wave feeds on."""
    return scenario_subset(tmp_path_factory.mktemp("swim_set"), lambda f, text:
                           f.stem == "swim_open_water" or "world: bench" in text)


def _offset_controllers(folder):
    """The references with a constant offset added to spine_offset (Python and C)."""
    py = variants.REFERENCE.read_text().replace(
        c_variants.OFFSET_PY, f"{c_variants.OFFSET_PY} + {OFFSET}")
    c = c_variants.C_REFERENCE.read_text().replace(
        c_variants.OFFSET_C, c_variants.OFFSET_C.replace(";", f" + {OFFSET};"))
    (folder / "py").mkdir()
    (folder / "c").mkdir()
    (folder / "py" / "offset.py").write_text(py)
    (folder / "c" / "offset.c").write_text(c)
    return folder / "py" / "offset.py", folder / "c" / "offset.c"


def test_the_seam_changes_what_the_world_applies_and_nothing_else():
    seen = []

    def transform(targets, readings):
        seen.append(readings)
        out = targets.copy()
        out[:6] += 0.5
        return out

    sims = []

    def make():
        sims.append(FakeSimulation(0.32))
        return sims[-1]

    path = variants.REFERENCE
    plain = run_in_simulation(path, make, world="fake", duration_s=0.32)
    changed = run_in_simulation(path, make, world="fake", duration_s=0.32, transform=transform)
    assert plain.ok and changed.ok
    a, b = plain.recording.commanded, changed.recording.commanded
    assert np.allclose(b[:, :6], a[:, :6] + 0.5) and np.array_equal(b[:, 6:], a[:, 6:])
    assert seen[0] is None and all(r is not None for r in seen[1:])


@pytest.mark.parametrize("language", ["python", "c"])
def test_an_offset_with_nothing_in_sight_is_named_by_experiment(language, swim_config,
                                                                tmp_path):
    py, c = _offset_controllers(tmp_path)
    report = grade(c if language == "c" else py, task_ids=["swim_body_wave"],
                   config=swim_config, jobs=1)
    task = report.tasks[0]
    components = task.metrics["components"]
    assert not components["swims_forward"]["passed"]
    assert all(v["passed"] for k, v in components.items() if k != "swims_forward")
    slow = next(d for d in task.diagnostics if d.code == "slow_swim")
    assert slow.cause is not None and slow.cause.kind == "experiment"
    assert slow.cause.evidence["replacement"] == "no_offset"
    assert "With no offset when nothing is in sight your robot swims +" in slow.message
    speed = float(slow.message.split("your robot swims ")[1].split(" ")[0])
    assert speed >= 0.10  # it passes with the offset removed


def _result(components: dict[str, bool], diagnostics: list[Diagnostic]) -> TaskResult:
    return TaskResult("swim_body_wave", "t", 0.0, 25.0, "partial", diagnostics, metrics={
        "components": {k: {"passed": v} for k, v in components.items()}})


class _Ctx:
    """What Experimenter reads of a context, for a task whose world part failed."""

    def __init__(self, config, runs):
        from grader.tasks.context import TaskContext

        cfg = config.assignment.tasks["swim_body_wave"]
        self.ctx = TaskContext(config.assignment, cfg, runs)


def test_experiments_run_only_when_the_bench_passes_and_within_their_budget(swim_config):
    py_runs = {}
    report = grade(variants.REFERENCE, task_ids=["swim_body_wave"], config=swim_config, jobs=1)
    assert report.tasks[0].score == report.tasks[0].max_score  # no experiment for a pass
    from grader.grading import run_scenario

    for s in swim_config.scenarios_for(["swim_body_wave"]):
        py_runs[s.name] = run_scenario(str(variants.REFERENCE), s)
    # an offset the bench shows, so that the replacement has a term to take off
    bench = next(n for n, r in py_runs.items() if r.scenario.is_bench)
    py_runs[bench].recording.commanded[:, :6] += OFFSET
    ctx = _Ctx(swim_config, py_runs).ctx
    calls = []

    def run(world, transform):
        calls.append(world.name)
        return world

    failing = _result({"match": True, "swims_forward": False},
                      [Diagnostic("slow_swim", "slow")])
    exp = Experimenter(run, lambda tid, runs: failing, budget=MAX_RUNS)
    for _ in range(5):
        exp.explain(ctx, _result({"match": True, "swims_forward": False},
                                 [Diagnostic("slow_swim", "slow")]))
    assert 0 < len(calls) <= MAX_RUNS
    calls.clear()
    exp = Experimenter(run, lambda tid, runs: failing)
    exp.explain(ctx, _result({"match": False, "swims_forward": False},
                             [Diagnostic("slow_swim", "slow")]))
    assert calls == []  # the bench failed: what the world shows follows from it
