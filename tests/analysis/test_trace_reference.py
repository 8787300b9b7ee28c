"""TraceReference outside its time span: cycle by cycle, the legs whole turns further on."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from grader.analysis.reference import FormulaReference, TraceReference, swim_targets
from grader.config import load_config
from grader.world.recording import SWIM

F = 1.4


@pytest.fixture(scope="module")
def constants():
    return load_config().assignment.constants


def trace(constants, t):
    return TraceReference(Path("swim.csv"), t, swim_targets(constants, -2 * math.pi * F * t), F)


def test_beyond_its_end_the_trace_goes_on_as_the_formula(constants):
    t = 0.032 * np.arange(1, 94)  # 3 s
    q = np.linspace(0.5, 4.5, 200)  # up to 1.5 s past the end
    got = trace(constants, t).at(q)
    want = swim_targets(constants, -2 * math.pi * F * q)
    assert np.max(np.abs(got[:, :6] - want[:, :6])) < 0.05
    # the legs step by whole turns; apart from the step instants they agree exactly
    same = np.isclose(got[:, 6:], want[:, 6:], atol=1e-6).all(axis=1)
    assert same.mean() > 0.85
    assert got[-1, 6] == pytest.approx(want[-1, 6])


def test_before_its_start_too(constants):
    t = 2.0 + 0.032 * np.arange(1, 94)
    q = np.linspace(0.2, 2.0, 50)
    got = trace(constants, t).at(q)
    want = swim_targets(constants, -2 * math.pi * F * q)
    assert np.max(np.abs(got[:, :6] - want[:, :6])) < 0.05


def test_turns_per_cycle(constants):
    tr = trace(constants, 0.032 * np.arange(1, 94))
    assert [tr.turns_per_cycle(j) for j in range(10)] == [0.0] * 6 + [-1.0] * 4
    formula = FormulaReference(constants, SWIM)
    assert [formula.turns_per_cycle(j) for j in (0, 6)] == [0.0, -1.0]


def test_a_trace_shorter_than_a_cycle_holds_its_ends(constants):
    t = 0.032 * np.arange(1, 11)  # 0.32 s < 1/1.4 s
    tr = trace(constants, t)
    got = tr.at(np.array([5.0]))
    assert np.allclose(got[0], tr.targets[-1])
