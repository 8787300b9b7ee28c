"""The contract every runtime (grader/sandbox/runtimes) keeps, checked for each registered
one: a controller in its language is prepared once (again: the same program), runs to the
end in the sandbox, and an early ending is read in its terms. A new runtime must add its
controllers here, or the first test fails."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation

from grader.episode import run_in_simulation
from grader.sandbox.process import Ending
from grader.sandbox.runtimes import RUNTIMES, EndingFacts, Prepared, PrepareError, runtime_for

#: per runtime: (a controller that runs to the end, one that exits at once)
CONTROLLERS_BY_RUNTIME: dict[str, tuple[Path, Path]] = {
    "python": (CONTROLLERS / "endings" / "still.py",
               CONTROLLERS / "endings" / "sys_exit_at_start.py"),
    "c": (CONTROLLERS / "c" / "still.c", CONTROLLERS / "c" / "returns_early.c"),
}


def test_every_runtime_has_its_contract_controllers():
    assert sorted(CONTROLLERS_BY_RUNTIME) == sorted(RUNTIMES)


def test_suffixes_name_exactly_one_runtime():
    suffixes = [s for r in RUNTIMES.values() for s in r.suffixes]
    assert len(suffixes) == len(set(suffixes))
    for runtime in RUNTIMES.values():
        for suffix in runtime.suffixes:
            assert runtime_for(f"x{suffix}") is runtime


def test_an_unknown_language_is_refused_and_cpp_says_why():
    with pytest.raises(PrepareError, match=r"C\+\+ controllers are not supported yet"):
        runtime_for("salamander.cpp")
    with pytest.raises(PrepareError, match=r"runs \.py, \.c files"):
        runtime_for("salamander.m")


@pytest.mark.parametrize("name", sorted(RUNTIMES))
def test_a_runtime_prepares_once_and_runs_to_the_end(name):
    runtime = RUNTIMES[name]
    still, _ = CONTROLLERS_BY_RUNTIME[name]
    prepared = runtime.prepare(still)
    assert isinstance(prepared, Prepared) and prepared.runtime == name
    assert prepared.source == still.resolve()
    assert prepared == runtime.prepare(still)  # the same program: cached by content
    if prepared.program is not None:
        assert prepared.program.is_file()
    episode = run_in_simulation(still, lambda: FakeSimulation(0.5), world="fake",
                                duration_s=0.5, limits=FAST)
    assert episode.status == "ok", episode.message


@pytest.mark.parametrize("name", sorted(RUNTIMES))
def test_a_runtime_reads_an_early_ending(name):
    runtime = RUNTIMES[name]
    _, early = CONTROLLERS_BY_RUNTIME[name]
    episode = run_in_simulation(early, lambda: FakeSimulation(1.0), world="fake",
                                duration_s=1.0, limits=FAST)
    assert episode.status == "exited_early"
    # read_ending keeps any status it is given that it has nothing to add to
    timeout = Ending("timeout", "stopped")
    assert runtime.read_ending(timeout, EndingFacts(returncode=-9),
                               runtime.prepare(early)) == timeout
