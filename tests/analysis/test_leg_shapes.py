"""Walking legs judged on the shape of their trajectory, not on its end points."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.analysis.legs import leg_shape

F = 1.4
T = np.arange(0, 3.0, 0.032)
PHASE = -2 * math.pi * F * T


@pytest.mark.parametrize(("target", "kind"), [
    (PHASE, "continuous"),
    (PHASE + math.pi, "continuous"),
    (-PHASE, "continuous"),
    (PHASE - np.fmod(PHASE, 2 * math.pi), "staircase"),
    (np.mod(PHASE, 2 * math.pi), "sawtooth"),
    (np.sin(PHASE), "back_and_forth"),
    (np.zeros_like(T), "still"),
    (np.full_like(T, 0.3), "still"),
])
def test_each_shape_is_named(target, kind):
    assert leg_shape(T, target).kind == kind


@pytest.mark.parametrize("end", [1.2, 1.5, 2.0, 2.3, 3.0])
def test_a_staircase_is_a_staircase_wherever_the_window_ends(end):
    """Its net rate between the end points swings with where the window ends; its shape
    and its jumps per cycle do not."""
    t = T[: int(np.searchsorted(T, end))]
    stairs = PHASE[: len(t)] - np.fmod(PHASE[: len(t)], 2 * math.pi)
    shape = leg_shape(t, stairs)
    assert shape.kind == "staircase"
    if np.sum(np.abs(np.diff(stairs)) > 1) >= 2:
        assert shape.jumps_per_s / F == pytest.approx(-1.0, abs=0.1)
    assert shape.steady_rate_rev_s == pytest.approx(0.0, abs=1e-9)


def test_the_steady_rate_of_a_continuous_leg_is_its_turning_rate():
    assert leg_shape(T, PHASE).steady_rate_rev_s == pytest.approx(-F, rel=1e-6)
    held = PHASE.copy()
    held[1::2] = held[0::2][: len(held[1::2])]  # a second robot.step per loop: half the rate
    shape = leg_shape(T, held)
    assert shape.kind == "continuous"
    assert shape.steady_rate_rev_s == pytest.approx(-F, rel=0.05)
