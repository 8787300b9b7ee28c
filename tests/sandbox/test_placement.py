"""The grader and its controller child share one core; parallel workers get one each."""

from __future__ import annotations

import os
import subprocess
import sys
import threading

import pytest

from grader.sandbox.placement import CoreSlots, SharedCore, allowed_cores, current_core

needs_two_cores = pytest.mark.skipif(
    not hasattr(os, "sched_setaffinity") or len(allowed_cores()) < 2,
    reason="needs CPU affinity and at least two cores")


def in_thread(fn):
    """Run ``fn`` in a thread of its own: affinity is per thread, keep pytest's intact."""
    out: dict[str, object] = {}

    def target() -> None:
        try:
            out["value"] = fn()
        except BaseException as exc:  # re-raised below, in the test's thread
            out["error"] = exc

    t = threading.Thread(target=target)
    t.start()
    t.join()
    if "error" in out:
        raise out["error"]  # type: ignore[misc]
    return out["value"]


def test_current_core_is_one_this_thread_may_run_on():
    core = current_core()
    if sys.platform.startswith("linux"):
        assert core in allowed_cores()


@needs_two_cores
def test_pairing_pins_the_thread_and_the_child_to_one_core_and_restores_the_thread():
    def scenario():
        before = os.sched_getaffinity(0)
        child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
        try:
            with SharedCore() as core:
                core.pair(child.pid)
                mine = os.sched_getaffinity(0)
                theirs = os.sched_getaffinity(child.pid)
                core.pair(child.pid)  # a second call changes nothing
                again = os.sched_getaffinity(child.pid)
            after = os.sched_getaffinity(0)
        finally:
            child.kill()
            child.wait()
        return before, mine, theirs, again, after

    before, mine, theirs, again, after = in_thread(scenario)
    assert len(mine) == 1 and mine == theirs == again
    assert mine <= before
    assert after == before


@needs_two_cores
def test_a_thread_already_on_one_core_is_left_there():
    def scenario():
        core_id = allowed_cores()[-1]
        os.sched_setaffinity(0, {core_id})
        child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
        try:
            with SharedCore() as core:
                core.pair(child.pid)
                inside = os.sched_getaffinity(0), os.sched_getaffinity(child.pid)
            return core_id, inside, os.sched_getaffinity(0)
        finally:
            child.kill()
            child.wait()

    core_id, (mine, theirs), after = in_thread(scenario)
    assert mine == theirs == after == {core_id}  # the child inherited it at start


def test_pairing_a_child_that_is_gone_is_harmless():
    def scenario():
        child = subprocess.Popen([sys.executable, "-c", "pass"])
        child.wait()
        before = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
        with SharedCore() as core:
            core.pair(child.pid)
            core.pair(None)
        return before, os.sched_getaffinity(0) if before is not None else None

    before, after = in_thread(scenario)
    assert before == after


@needs_two_cores
def test_slots_hand_out_distinct_cores_and_take_them_back():
    cores = allowed_cores()
    slots = CoreSlots(len(cores))
    taken = [slots.take() for _ in cores]
    assert sorted(taken) == cores  # distinct, all of them
    assert slots.take() is None  # none left: the next worker is not pinned
    slots.give_back(taken[0])
    assert slots.take() == taken[0]


def test_slots_pin_nobody_when_workers_outnumber_cores():
    slots = CoreSlots(len(allowed_cores()) + 1)
    assert slots.take() is None


@needs_two_cores
def test_pool_workers_each_take_a_core_of_their_own():
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from grader.sandbox.placement import claim_core

    cores = allowed_cores()[:2]
    context = multiprocessing.get_context()
    claimed = context.Value("i", 0)
    with ProcessPoolExecutor(max_workers=2, mp_context=context, initializer=claim_core,
                             initargs=(claimed, cores)) as pool:
        seen: set[frozenset[int]] = set()
        for _ in range(20):  # until both workers have answered
            seen |= set(pool.map(_my_affinity, range(8)))
            if len(seen) == 2:
                break
    assert seen == {frozenset({cores[0]}), frozenset({cores[1]})}


def _my_affinity(_: int) -> frozenset[int]:
    import time

    time.sleep(0.05)  # long enough for both workers to be busy
    return frozenset(os.sched_getaffinity(0))
