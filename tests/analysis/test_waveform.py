"""Sinusoid fitting recovers each term of a wave; the reference formulas are the handout's."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.analysis.reference import TraceError, align, load_trace, swim_targets, walk_targets
from grader.analysis.waveform import estimate_frequency, fit_body, fit_sine
from grader.config.model import Constants

T = np.arange(1, 90) * 0.032


def test_fit_sine_recovers_amplitude_phase_offset():
    y = 0.3 + 0.8 * np.sin(2 * math.pi * 1.4 * T + 0.5)
    fit = fit_sine(T, y, 1.4)
    assert fit.amplitude == pytest.approx(0.8, abs=1e-9)
    assert fit.phase == pytest.approx(0.5, abs=1e-9)
    assert fit.offset == pytest.approx(0.3, abs=1e-9)


@pytest.mark.parametrize("f", [0.7, 1.4, 2.8, 4.1])
def test_frequency_estimate(f):
    Y = np.column_stack([np.sin(2 * math.pi * f * T + k) for k in range(6)])
    assert estimate_frequency(T, Y) == pytest.approx(f, rel=0.01)


def test_handout_wave_lags_forward_by_2pi_over_L():
    c = Constants()
    phase = -2 * math.pi * 1.4 * T
    wave = fit_body(T, swim_targets(c, phase)[:, :6])
    assert wave.frequency == pytest.approx(1.4, rel=0.005)
    assert np.degrees(wave.lags) == pytest.approx([72] * 5, abs=0.5)
    assert wave.wavelength_joints == pytest.approx(5, rel=0.01)
    assert wave.amplitudes == pytest.approx([0.5, 0.6, 0.7, 0.8, 0.9, 1.0], abs=0.01)
    reversed_wave = fit_body(T, swim_targets(c, -phase)[:, :6])
    assert reversed_wave.mean_lag == pytest.approx(-math.radians(72), abs=0.01)


def test_reference_legs_parked_and_walk_trot():
    c = Constants()
    phase = -2 * math.pi * 1.4 * T
    legs = swim_targets(c, phase)[:, 6:]
    assert np.allclose(np.mod(legs + 1e-9, 2 * math.pi), 0, atol=1e-6)
    walk = walk_targets(c, phase)
    assert np.allclose(walk[:, 7] - walk[:, 6], math.pi)
    assert np.allclose(walk[:, 9], walk[:, 6])
    assert np.allclose(walk[:, :6], 0.6 * np.sin(phase)[:, None])


def test_align_finds_the_start_phase():
    from grader.analysis.reference import FormulaReference
    from grader.world.recording import SWIM

    ref = FormulaReference(Constants(), SWIM)
    y = ref.at(T, 2.0)
    a = align(ref, T, y, slice(0, 6))
    assert a.shift == pytest.approx(2.0, abs=1e-3)
    assert a.nrmse < 1e-3


def test_trace_errors_name_file_and_line(tmp_path):
    good = "time," + ",".join(f"motor_{i}" for i in range(1, 7)) + "," + ",".join(
        f"motor_leg_{i}" for i in range(1, 5))
    p = tmp_path / "trace.csv"
    p.write_text(good + "\n0.0" + ",0" * 10 + "\n0.032" + ",0" * 9 + ",x\n")
    with pytest.raises(TraceError, match=r"trace.csv, line 3, column motor_leg_4"):
        load_trace(p, 1.4)
    p.write_text("t,a\n")
    with pytest.raises(TraceError, match="line 1: expected the header"):
        load_trace(p, 1.4)
    p.write_text(good + "\n0.1" + ",0" * 10 + "\n0.1" + ",0" * 10 + "\n")
    with pytest.raises(TraceError, match="does not increase"):
        load_trace(p, 1.4)
