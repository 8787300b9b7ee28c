"""Telling walk from swim in motor commands: by the legs, or by the body when legs can't."""

from __future__ import annotations

import math

import numpy as np

from grader.analysis.mode_switch import command_modes, expected_modes, smooth_runs, switches
from grader.world.recording import SWIM, WALK

STEP = 2 * math.pi * 1.4 * 0.032


def _commands(modes: np.ndarray, swim_legs_turn: bool = False) -> np.ndarray:
    """The handout's formulas for a given mode per row (eyes clear)."""
    out = np.zeros((len(modes), 10))
    phase = 0.0
    for k, m in enumerate(modes):
        phase -= STEP
        if m == SWIM:
            out[k, :6] = [((i / 5 + 1) / 2) * math.sin(2 * math.pi * i / 5 + phase)
                          for i in range(6)]
            out[k, 6:] = phase if swim_legs_turn else phase - math.fmod(phase, 2 * math.pi)
        else:
            out[k, :6] = 0.6 * math.sin(phase)
            out[k, 6:] = [phase, phase + math.pi, phase + math.pi, phase]
    return out


def _run(swim_legs_turn: bool = False):
    modes = np.array([WALK] * 60 + [SWIM] * 80 + [WALK] * 60)
    t = 0.032 * np.arange(1, len(modes) + 1)
    z = np.where(modes == SWIM, -0.02, 0.01)
    return modes, t, z, _commands(modes, swim_legs_turn)


def test_switches_of_the_reference_are_found_at_their_rows():
    modes, t, z, cmd = _run()
    found_modes, feature = command_modes(cmd, modes, (1,) * 6, 0.05)
    assert feature == "legs"
    found = switches(found_modes, t, z)
    assert [(s.row, s.to_mode) for s in found] == [(60, SWIM), (140, WALK)]
    assert found[0].elevation == 0.01 and found[1].elevation == -0.02


def test_turning_swim_legs_fall_back_to_the_body():
    modes, t, z, cmd = _run(swim_legs_turn=True)
    found_modes, feature = command_modes(cmd, modes, (1,) * 6, 0.05)
    assert feature == "body"
    assert [(s.row, s.to_mode) for s in switches(found_modes, t, z)] == [(60, SWIM), (140, WALK)]


def test_never_switching_commands_show_no_switch():
    modes, t, z, _ = _run()
    cmd = _commands(np.full(len(modes), WALK))
    found_modes, _ = command_modes(cmd, modes, (1,) * 6, 0.05)
    assert switches(found_modes, t, z) == []


def test_short_flickers_are_merged_and_expected_modes_lag_one_row():
    flicker = np.array([WALK] * 10 + [SWIM] * 2 + [WALK] * 10)
    assert np.all(smooth_runs(flicker, 4) == WALK)
    assert list(expected_modes(np.array([WALK, SWIM, SWIM]))) == [WALK, WALK, SWIM]


def test_the_first_row_before_the_first_step_is_not_a_switch() -> None:
    """Row 0 holds the targets set before the controller's first step (zeros, read as
    walking); a controller that swims from its first command has not switched."""
    import numpy as np

    from grader.analysis.mode_switch import switches
    from grader.world.recording import SWIM, WALK

    modes = np.array([WALK] + [SWIM] * 20)
    t = np.arange(21) * 0.032
    assert switches(modes, t, np.full(21, -0.1), min_rows=4) == []
    # a real switch after a long enough first run is still found
    modes = np.array([WALK] * 6 + [SWIM] * 15)
    found = switches(modes, t, np.full(21, -0.1), min_rows=4)
    assert [(s.row, s.to_mode) for s in found] == [(6, SWIM)]
