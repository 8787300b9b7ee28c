"""A failed grading run (our exception, a dead worker, a hang) never stops the batch and
never replaces an earlier grade; --force regrades; a changed file is regraded."""

from __future__ import annotations

import json
import os
import shutil
import signal
import time

import pytest

import grader.batch.worker as worker
from grader.batch import BatchOptions, run_batch
from tests.batch.conftest import FAST, REFERENCE
from tests.controllers import variants

TASKS = ["swim_legs"]  # bench_swim only: 3 s of simulation per file


@pytest.fixture
def small_class(tmp_path):
    folder = tmp_path / "class"
    folder.mkdir()
    shutil.copy(REFERENCE, folder / "alice.py")
    variants.write("swim_legs_turning", folder, "bob.py")
    return folder


def options(tmp_path, **kw) -> BatchOptions:
    return BatchOptions(out=tmp_path / "out", task_ids=TASKS, jobs=2, limits=FAST,
                        progress=False, **kw)


def rows(result) -> dict[str, dict]:
    return {r["submission"]: r for r in result.rows}


def test_a_grader_exception_keeps_the_earlier_grade(tmp_path, small_class, monkeypatch):
    first = rows(run_batch(small_class, options(tmp_path)))
    record = (tmp_path / "out" / ".records" / "alice.json").read_text()
    report = (tmp_path / "out" / "reports" / "alice" / "report.json").read_text()

    def broken(*args, **kwargs):
        raise RuntimeError("a bug of ours")

    monkeypatch.setattr(worker, "grade_with_probe", broken)  # inherited by forked workers
    again = run_batch(small_class, options(tmp_path, force=True))
    second = rows(again)
    assert again.failed == 2 and again.graded == 0
    for name in ("alice", "bob"):
        assert second[name]["status"] == "grader_error"
        assert "a bug of ours" in second[name]["message"]
        assert "earlier one" in second[name]["message"]
        assert second[name]["score"] == first[name]["score"]  # the grade is kept
    assert (tmp_path / "out" / ".records" / "alice.json").read_text() == record
    assert (tmp_path / "out" / "reports" / "alice" / "report.json").read_text() == report


def test_a_grader_exception_without_an_earlier_grade_is_not_gradable(tmp_path, small_class,
                                                                     monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("a bug of ours")

    monkeypatch.setattr(worker, "grade_with_probe", broken)
    result = rows(run_batch(small_class, options(tmp_path)))
    assert result["alice"]["status"] == "grader_error"
    assert result["alice"]["gradable"] is False and result["alice"]["score"] is None
    monkeypatch.undo()  # the next run retries it, and grades it
    assert rows(run_batch(small_class, options(tmp_path)))["alice"]["status"] == "ok"


def test_a_dead_or_hung_worker_does_not_stop_the_batch(tmp_path, small_class, monkeypatch):
    real = worker.grade_with_probe

    def dies_on_bob(controller, config, task_ids, limits):
        if controller.name == "bob.py":
            os.kill(os.getpid(), signal.SIGKILL)
        return real(controller, config, task_ids, limits)

    monkeypatch.setattr(worker, "grade_with_probe", dies_on_bob)
    result = rows(run_batch(small_class, options(tmp_path)))
    assert result["alice"]["status"] == "ok" and result["alice"]["score"] > 0
    assert result["bob"]["status"] == "grader_error"
    assert "the grading process died (signal 9)" in result["bob"]["message"]

    def hangs(controller, config, task_ids, limits):
        time.sleep(3600)

    monkeypatch.setattr(worker, "grade_with_probe", hangs)
    started = time.perf_counter()
    result = rows(run_batch(small_class, options(tmp_path, force=True, submission_timeout_s=2.0)))
    assert time.perf_counter() - started < 15
    assert result["alice"]["status"] == "grader_error"
    assert "longer than" in result["alice"]["message"]
    assert result["alice"]["score"] > 0  # the earlier grade, kept


def test_a_changed_file_is_regraded_and_an_unchanged_one_is_not(tmp_path, small_class):
    first = run_batch(small_class, options(tmp_path))
    assert first.graded == 2
    shutil.copy(REFERENCE, small_class / "bob.py")
    second = run_batch(small_class, options(tmp_path))
    assert (second.graded, second.reused) == (1, 1)
    assert rows(second)["bob"]["score"] == rows(second)["alice"]["score"]
    data = json.loads((tmp_path / "out" / "grades.json").read_text())
    assert [s["submission"] for s in data["submissions"]] == ["alice", "bob"]


def test_a_scenario_set_that_cannot_show_a_part_it_pays_for_is_refused_before_any_work(
        tmp_path, small_class):
    """As ``check`` and ``gradescope build`` do: a set without a world scenario for a task
    whose world parts carry points is refused, with the parts named, and nothing graded."""
    from grader.config import ConfigError
    from tests.bench_only import bench_only_set

    bench = bench_only_set(tmp_path / "bench", assignment=False)
    wanted = ["swim_legs", "swim_body_wave"]
    with pytest.raises(ConfigError, match="swim_body_wave: swims_forward"):
        run_batch(str(small_class), BatchOptions(out=tmp_path / "out", scenarios=bench,
                                                 task_ids=wanted, jobs=2, limits=FAST,
                                                 progress=False))
    assert not (tmp_path / "out" / "grades.csv").exists()
    # swim_legs alone has no world part: the same set grades it
    result = run_batch(str(small_class), options(tmp_path, scenarios=bench))
    assert rows(result)["alice"]["gradable"]
