"""The frequency search's power, computed for all frequencies at once, is the power a
least-squares fit at each frequency explains, and the search lands where a search on
those least-squares fits lands (random signals, uneven sampling, degenerate columns)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.analysis import waveform
from grader.analysis.waveform import estimate_frequency

#: the refinement's own resolution, relative to the grid step: its rounds leave a
#: bracket of 2 grid steps / 32**rounds; below that, which point is best is decided by
#: the last bits of two equal powers, for either way of computing them
ZOOM_BRACKET = 2 * (2 / (waveform.ZOOM_POINTS - 1)) ** waveform.ZOOM_ROUNDS


def lstsq_power(t: np.ndarray, Y: np.ndarray, freqs: np.ndarray) -> np.ndarray:
    """The straightforward way: one least-squares fit of sin, cos, 1 per frequency."""
    Yc = Y - Y.mean(axis=0)
    out = np.empty(len(freqs))
    for k, f in enumerate(freqs):
        w = 2 * math.pi * f
        X = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
        coef, *_ = np.linalg.lstsq(X, Yc, rcond=None)
        out[k] = float(np.sum((X @ coef) ** 2))
    return out


def random_signal(rng: np.random.Generator, uneven: bool) -> tuple[np.ndarray, np.ndarray]:
    n = int(rng.integers(20, 400))
    dt = float(rng.choice([0.004, 0.016, 0.032]))
    t = float(rng.uniform(0, 30)) + np.arange(n) * dt
    if uneven:
        t = np.sort(t + rng.uniform(-0.3, 0.3, n) * dt)
    cols = int(rng.integers(1, 11))
    f = float(rng.uniform(0.3, 0.4 / dt))
    Y = np.column_stack([
        rng.uniform(-1, 1) + rng.uniform(0, 1) * np.sin(2 * math.pi * f * t + rng.uniform(-3, 3))
        + rng.normal(0, float(rng.choice([0.0, 0.01, 0.3, 3.0])), n)
        for _ in range(cols)])
    return t, Y


@pytest.mark.parametrize("seed", range(40))
def test_power_at_every_frequency_is_the_least_squares_fits(seed: int) -> None:
    rng = np.random.default_rng(seed)
    t, Y = random_signal(rng, uneven=seed % 2 == 1)
    freqs = np.sort(rng.uniform(0.01, 0.5 / float(np.median(np.diff(t))), 300))
    want = lstsq_power(t, Y, freqs)
    got = waveform._explained(t, Y, freqs)
    assert np.max(np.abs(got - want)) <= 1e-10 * float(np.max(want))


@pytest.mark.parametrize("seed", range(40))
def test_the_search_lands_where_a_search_on_least_squares_fits_lands(
        seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(1000 + seed)
    t, Y = random_signal(rng, uneven=seed % 3 == 0)
    got = estimate_frequency(t, Y)
    assert estimate_frequency(t, Y) == got  # deterministic, bit for bit
    monkeypatch.setattr(waveform, "_explained", lstsq_power)
    want = estimate_frequency(t, Y)
    step = 1.0 / (8 * (t[-1] - t[0]))
    assert got == pytest.approx(want, abs=4 * ZOOM_BRACKET * step, rel=0)


def test_columns_that_a_solver_finds_dependent_are_solved_as_it_solves_them() -> None:
    # sampled at every half period of 1 Hz: the sine column is zero (to rounding) there
    t = np.arange(40) * 0.5
    Y = np.column_stack([np.cos(2 * math.pi * t) + 0.1 * t, np.sin(0.3 * t)])
    freqs = np.array([1.0, 2.0, 0.7, 1e-9])
    assert np.allclose(waveform._explained(t, Y, freqs), lstsq_power(t, Y, freqs),
                       rtol=1e-9, atol=1e-12)


def test_many_frequencies_are_taken_in_chunks_with_the_same_result(
        monkeypatch: pytest.MonkeyPatch) -> None:
    t, Y = random_signal(np.random.default_rng(7), uneven=False)
    freqs = np.linspace(0.2, 5.0, 257)
    whole = waveform._explained(t, Y, freqs)
    monkeypatch.setattr(waveform, "_CHUNK", 3 * len(t) + 1)  # 3 frequencies at a time
    assert np.array_equal(waveform._explained(t, Y, freqs), whole)
