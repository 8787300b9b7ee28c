"""The slip catalogue: each slip named by the values it predicts, and only by them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.analysis.slips import (
    CATALOGUE,
    COMPARE,
    Setting,
    every_other_step,
    explain_frequency,
    matches,
    named,
    switch_times,
)

#: a scripted elevation: from +0.02 m down to -0.03 m and back, over 8 s
_T = np.arange(0, 8, 0.032)
ELEVATION = (_T, 0.02 - 0.05 * np.sin(np.pi * _T / 8))
HANDOUT = Setting(FREQUENCY=1.4, SWIM_AMPL=1.0, WALK_AMPL=0.6, L=5, b=1, dt=0.032)
JOINTS = np.arange(6)


def test_every_slip_is_declared_once_on_a_known_quantity_and_predicts_its_shape():
    names = [s.name for s in CATALOGUE]
    assert len(names) == len(set(names))
    sizes = {"frequency": 1, "lags": 5, "amplitudes": 6, "walk_amplitudes": 6,
             "walk_phases": 6, "leg_rates": 4, "hold_angles": 4, "switch_times": 2,
             "leg_jumps": 4}
    setting = Setting(**{**HANDOUT.__dict__, "eyes": ((0.7, 0.7), (0.3, 0.7)),
                         "elevation": ELEVATION})
    for slip in CATALOGUE:
        assert slip.quantity in COMPARE, slip.name
        for predicted in slip.predict(setting):
            want = sizes.get(slip.quantity, len(setting.eyes))
            assert np.asarray(predicted).shape == (want,), slip.name
        assert slip.tolerance(setting) > 0


def test_the_handouts_own_values_name_no_slip():
    """A correct controller's numbers match no slip: nothing is ever named for them."""
    lags = np.degrees(np.full(5, 2 * math.pi / 5))
    amps = (JOINTS / 5 + 1) / 2
    eyes = ((0.7, 0.7), (0.3, 0.7), (0.7, 0.2))
    s = Setting(**{**HANDOUT.__dict__, "eyes": eyes})
    assert matches("frequency", [1.4], s) == []
    assert matches("lags", lags, s) == []
    assert matches("amplitudes", amps, s) == []
    assert matches("walk_amplitudes", np.full(6, 0.6), s) == []
    assert matches("walk_phases", np.zeros(6), s) == []
    assert matches("leg_rates", [-1.4] * 4, s) == []
    assert matches("hold_angles", [0.0] * 4, s) == []
    assert matches("avoidance", [r - left for left, r in eyes], s) == []
    s = Setting(**{**HANDOUT.__dict__, "elevation": ELEVATION})
    assert matches("switch_times", switch_times(*ELEVATION, -0.015, -0.003), s) == []


@pytest.mark.parametrize(("quantity", "measured", "slip"), [
    ("lags", [60.0] * 5, "L_is_6"),
    ("lags", [90.0] * 5, "L_minus_1"),
    ("lags", [math.degrees(1 / 5)] * 5, "lag_two_pi_missing"),
    ("lags", [165.3] * 5, "lag_degrees_for_radians"),
    ("lags", [72.0, -108.0, -108.0, 72.0, 72.0], "sign_flipped_3"),
    ("amplitudes", [0.5] * 5 + [1.0], "integer_division_i_over_L"),
    ("amplitudes", [0.0] * 5 + [1.0], "integer_division_i_over_L"),
    ("amplitudes", list(((5 - JOINTS) / 5 + 1) / 2), "envelope_reversed"),
    ("walk_amplitudes", [1.0] * 6, "swim_amplitude_in_walk"),
    ("walk_phases", [0, 0, 180, 0, 0, 0], "walk_sign_flipped_3"),
    ("leg_rates", [-1.4, 1.4, -1.4, -1.4], "legs_sign_flipped_2"),
    ("leg_rates", [-2.8] * 4, "legs_double_phase"),
    ("hold_angles", [0.0, math.pi, math.pi, 0.0], "trot_offsets_kept_in_swim"),
])
def test_a_slip_is_named_when_its_predicted_values_are_measured(quantity, measured, slip):
    found = named(quantity, measured, HANDOUT)
    assert found is not None and found.slip.name == slip
    evidence = found.evidence()
    assert evidence["largest_difference"] <= evidence["tolerance"]


def test_a_value_beyond_the_stated_tolerance_names_nothing():
    assert named("lags", [60.0 + 6.5] * 5, HANDOUT) is None  # 6 deg stated
    assert named("lags", [60.0 + 5.5] * 5, HANDOUT) is not None
    assert named("amplitudes", [0.5] * 5 + [0.9], HANDOUT) is None


def test_slips_whose_predictions_differ_but_both_match_name_nothing():
    """Two slips that the numbers cannot tell apart: the finding guesses neither."""
    eyes = ((0.7, 0.7),)  # nothing in sight: every law predicts 0
    s = Setting(**{**HANDOUT.__dict__, "eyes": eyes})
    assert len(matches("avoidance", [0.0], s)) > 1
    assert named("avoidance", [0.0], s) is None


def test_the_eyes_name_the_avoidance_slip_from_every_scripted_pair():
    eyes = ((0.7, 0.7), (0.3, 0.7), (0.7, 0.3), (0.5, 0.7))
    s = Setting(**{**HANDOUT.__dict__, "eyes": eyes})
    left_only = [0.7 - left for left, _ in eyes]
    assert named("avoidance", left_only, s).slip.name == "left_eye_only"
    flipped = [left - r for left, r in eyes]
    assert named("avoidance", flipped, s).slip.name == "avoidance_sign_flipped"
    always_right = [abs(r - left) for left, r in eyes]
    assert named("avoidance", always_right, s).slip.name == "abs_of_difference"


def test_frequency_slips_see_the_sampled_frequency_and_the_second_step_needs_its_evidence():
    degrees = explain_frequency(13.5359, HANDOUT)
    assert degrees is not None and degrees.name == "degrees_for_radians" and degrees.reverses
    # half FREQUENCY: a second robot.step only when the commands show it, else half phase
    held = Setting(**{**HANDOUT.__dict__, "facts": {"every_other_step": True}})
    assert explain_frequency(0.7, held).name == "second_robot_step"
    assert explain_frequency(0.7, HANDOUT).name == "half_phase"
    assert explain_frequency(1.0, HANDOUT) is None


def test_every_other_step_reads_commands_held_for_two_rows():
    t = np.arange(200) * 0.032
    smooth = np.sin(2 * math.pi * 0.7 * t)[:, None]
    held = smooth.copy()
    held[1::2] = held[0::2][: len(held[1::2])]
    assert every_other_step(held)
    assert not every_other_step(smooth)
    assert not every_other_step(np.zeros((200, 1)))


@pytest.mark.parametrize(("to_swim", "to_walk", "slip"), [
    (0.015, 0.003, "switch_thresholds_sign_flipped"),
    (-0.015, 0.0, "walk_threshold_at_water_level"),
    (0.0, -0.003, "swim_threshold_at_water_level"),
    (0.0, 0.0, "switch_at_water_level"),
])
def test_switch_slips_are_named_from_when_the_commands_switch_on_the_same_trace(
        to_swim, to_walk, slip):
    s = Setting(**{**HANDOUT.__dict__, "elevation": ELEVATION})
    seen = switch_times(*ELEVATION, to_swim, to_walk) + 0.032  # one step late, as measured
    assert named("switch_times", seen, s).slip.name == slip
