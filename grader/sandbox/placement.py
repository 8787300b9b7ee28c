"""Where a run's two processes execute: the grader and its controller child, on one core.

The episode loop and the controller alternate strictly: one waits on the pipe while the
other computes. When the kernel puts them on two cores, every hand-over is a wake-up of
another core (about 45 us each on the benchmark machine, twice per control step: the
controller's share of a run doubled). On one core a hand-over is a plain context
switch and nothing is lost, since the two never run at the same time.

So an episode pairs them (:class:`SharedCore`): once the child is up, the calling thread
and the child are pinned to the core the thread is on, and the thread's old affinity is
restored at the end. Parallel graders give each worker a core of its own
(:class:`CoreSlots`, :func:`pin_to`) so that two workers never end up pinned together;
a thread that already runs on a single core (a worker, or ``taskset -c 3``) is left
alone. Linux only: elsewhere these do nothing.
"""

from __future__ import annotations

import contextlib
import os
from typing import Any


def allowed_cores() -> list[int]:
    """The cores this thread may run on (all of them where affinity is not supported)."""
    if hasattr(os, "sched_getaffinity"):
        return sorted(os.sched_getaffinity(0))
    return list(range(os.cpu_count() or 1))


def current_core() -> int | None:
    """The core this thread is running on now (Linux), else None."""
    try:
        with open("/proc/thread-self/stat", encoding="ascii") as stat:
            fields = stat.read().rsplit(")", 1)[1].split()
        return int(fields[36])  # field 39 of proc(5), "processor"; 2 fields precede it
    except (OSError, IndexError, ValueError):
        return None


def pin_to(core: int | None) -> None:
    """Pin the calling thread (and the processes it starts from now on) to ``core``."""
    if core is None or not hasattr(os, "sched_setaffinity"):
        return
    with contextlib.suppress(OSError):
        os.sched_setaffinity(0, {core})


class SharedCore:
    """Context manager: :meth:`pair` puts this thread and a child process on one core.

    The pairing is done once the child has started up (its first ``robot.step``), so that
    its interpreter can boot on another core while this one builds the world. On leaving,
    the thread's affinity is restored (the child is gone by then).
    """

    def __init__(self) -> None:
        self._before: set[int] | None = None
        self._paired = False

    def __enter__(self) -> SharedCore:
        return self

    def pair(self, pid: int | None) -> None:
        """Pin this thread and process ``pid`` to this thread's core (once; cheap after)."""
        if self._paired or pid is None:
            return
        self._paired = True
        if not hasattr(os, "sched_setaffinity"):
            return
        before = os.sched_getaffinity(0)
        core = current_core()
        if len(before) <= 1 or core is None or core not in before:
            return  # already on one core, which the child inherited; or unknown
        try:
            os.sched_setaffinity(0, {core})
            self._before = before
            os.sched_setaffinity(pid, {core})
        except OSError:  # the child may be gone already: nothing to pair
            pass

    def __exit__(self, *exc: object) -> None:
        if self._before is not None:
            with contextlib.suppress(OSError):
                os.sched_setaffinity(0, self._before)
            self._before = None


class CoreSlots:
    """Hands out distinct cores to at most ``jobs`` workers at a time.

    With more workers than cores nobody is pinned (:meth:`take` returns None): the
    kernel shares an oversubscribed machine better than fixed pairs would.
    """

    def __init__(self, jobs: int) -> None:
        cores = allowed_cores()
        self._free = cores if jobs <= len(cores) and len(cores) > 1 else []

    def take(self) -> int | None:
        return self._free.pop(0) if self._free else None

    def give_back(self, core: int | None) -> None:
        if core is not None:
            self._free.append(core)
            self._free.sort()


def claim_core(claimed: Any, cores: list[int]) -> None:
    """Pool initializer: pin this worker to the next of ``cores`` (from :class:`CoreSlots`;
    none once they are all taken). ``claimed``: a shared ``multiprocessing.Value`` counting
    the workers served so far (a counter, not a queue: no feeder thread, no race)."""
    with claimed.get_lock():
        index = claimed.value
        claimed.value += 1
    if index < len(cores):
        pin_to(cores[index])
