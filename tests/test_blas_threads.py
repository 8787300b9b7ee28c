"""The grader's processes run numpy's BLAS on one thread: OpenBLAS's own threads, one per
core, spun between the small products a run makes, on the cores of other workers."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

PROBE = ("import grader, numpy, os; a = numpy.ones((64, 64)); a @ a; "
         "print(len(os.listdir('/proc/self/task')), os.environ['OPENBLAS_NUM_THREADS'])")


def _probe(env: dict[str, str]) -> list[str]:
    return subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                          text=True, check=True).stdout.split()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux's /proc")
def test_importing_the_grader_leaves_numpy_one_thread() -> None:
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    assert _probe(env) == ["1", "1"]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux's /proc")
@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="OpenBLAS starts no thread on 1 core")
def test_a_value_the_caller_set_is_kept() -> None:
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    threads, value = _probe({**env, "OPENBLAS_NUM_THREADS": "2"})
    assert value == "2" and int(threads) == 2  # the test shows something: 2 threads
