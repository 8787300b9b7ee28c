"""``align`` takes the grid's references in one call and lands, bit for bit, where one
reference per shift lands: the handout's formulas and a recorded trace (shorter than a
cycle too), moving and still controllers, a slice or a list of columns."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from grader.analysis.reference import (
    SWIM,
    WALK,
    Alignment,
    FormulaReference,
    TraceReference,
    align,
    swim_targets,
)
from grader.config import load_config


def one_shift_at_a_time(ref, t, y, columns) -> Alignment:
    """The straightforward search: a reference per grid shift, then halving steps."""
    y_sel = y[:, columns] - y[:, columns].mean(axis=0)

    def err(shift: float) -> float:
        r = ref.at(t, shift)[:, columns]
        return float(np.mean((y_sel - (r - r.mean(axis=0))) ** 2))

    grid = np.linspace(0, 2 * math.pi, 180, endpoint=False)
    best = float(grid[int(np.argmin([err(s) for s in grid]))])
    step = grid[1] - grid[0]
    for _ in range(20):
        step /= 2
        best = min((best - step, best, best + step), key=err)
    full = ref.at(t, best)
    r = full[:, columns] - full[:, columns].mean(axis=0)
    denom = float(np.sqrt(np.mean((r - r.mean(axis=0)) ** 2)))
    nrmse = float(np.sqrt(np.mean((y_sel - r) ** 2))) / denom if denom > 0 else math.inf
    return Alignment(best % (2 * math.pi), full, nrmse)


@pytest.fixture(scope="module")
def constants():
    return load_config().assignment.constants


def references(constants):
    t_trace = 0.032 * np.arange(1, 94)
    yield FormulaReference(constants, SWIM)
    yield FormulaReference(constants, WALK)
    yield TraceReference(Path("swim.csv"), t_trace,
                         swim_targets(constants, -2 * math.pi * 1.4 * t_trace), 1.4)
    short = t_trace[:12]  # less than a cycle: nothing repeats
    yield TraceReference(Path("short.csv"), short, swim_targets(constants, 1.0 - 9 * short), 1.4)


@pytest.mark.parametrize("seed", range(3))
def test_the_batched_grid_lands_where_one_shift_at_a_time_lands(constants, seed):
    rng = np.random.default_rng(seed)
    t = 0.032 * np.arange(int(rng.integers(20, 250))) + float(rng.uniform(0, 5))
    for ref in references(constants):
        moving = ref.at(t, float(rng.uniform(0, 6))) * rng.uniform(0.3, 1.5) + rng.normal(
            0, 0.1, (len(t), 10))
        for y in (moving, np.zeros((len(t), 10)), np.full((len(t), 10), 0.2)):
            for columns in (slice(0, 6), [0, 2, 5], slice(6, 10)):
                want = one_shift_at_a_time(ref, t, y, columns)
                got = align(ref, t, y, columns)
                assert got.shift == want.shift
                assert np.array_equal(got.reference, want.reference)
                assert got.nrmse == want.nrmse or (math.isnan(got.nrmse)
                                                   and math.isnan(want.nrmse))
