"""grader.analysis.median is np.median, float for float, without importing numpy.ma."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from grader.analysis.median import median


@pytest.mark.parametrize("seed", range(40))
def test_it_is_numpys_median_to_the_last_bit(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 60))
    values = rng.normal(0.0, 10.0 ** rng.integers(-6, 6), n)
    if seed % 4 == 0:
        values = np.round(values, 1)  # ties
    if seed % 5 == 0:
        values = np.diff(np.cumsum(np.full(n + 1, 0.032)))  # a recording's steps
    assert median(values) == float(np.median(values))
    assert median(values.reshape(-1, 1)) == float(np.median(values))


def test_nan_and_empty_are_nan() -> None:
    assert math.isnan(median([1.0, math.nan, 2.0]))
    assert math.isnan(median([]))


def test_it_does_not_import_numpy_ma() -> None:
    code = ("import sys; from grader.analysis.median import median; median([3.0, 1.0, 2.0, 4.0]); "
            "print('numpy.ma' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
