"""No rule sits on a value a scenario scripts (issue 10, item 1).

Every scripted reading of the scenario set, sampled at every control step, is compared
with the thresholds the rules apply to it or to what the reference makes of it: the GPS
elevation with the mode switch's two thresholds, the eye readings with the open-space
reading, and the reference's response to them (spine_offset = eyeR_val - eyeL_val) with
the avoidance tolerances. Each must be clear of every threshold by a margin, so that a
controller computing the same value a rounding error apart gets the same verdict. A
hidden set can be scanned with SALAMANDER_SCENARIOS=DIR.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from grader.config import load_config
from grader.world.gait_mode import TO_SWIM_BELOW_SURFACE, TO_WALK_BELOW_SURFACE

#: how far (m or rad) a scripted value must stay from a threshold
MARGIN = 1e-3
#: the same for the GPS elevation, which a ramp sweeps through the thresholds on
#: purpose: no sample may land on one (a ramp's step is about 1 mm)
ELEVATION_MARGIN = 1e-5


@pytest.fixture(scope="module")
def scanned():
    config = load_config(os.environ.get("SALAMANDER_SCENARIOS") or None)
    dt = config.assignment.constants.CONTROL_STEP / 1000.0
    out = []
    for s in config.scenarios.values():
        if s.sensors is None:
            continue
        t = dt * np.arange(1, math.floor(s.duration_s / dt + 1e-9) + 1)
        eyes = np.array([s.sensors.eyes(x) for x in t]) if s.sensors.eyes else None
        gps = np.array([s.sensors.gps(x)[2] for x in t]) if s.sensors.gps else None
        out.append((s.name, eyes, gps))
    return config, out


def _clear_of(values: np.ndarray, threshold: float, margin: float = MARGIN) -> bool:
    return bool(np.all(np.abs(np.asarray(values) - threshold) >= margin))


def test_scripted_elevations_are_clear_of_the_mode_switch(scanned):
    config, runs = scanned
    level = config.assignment.constants.WATER_LEVEL
    for name, _, gps in runs:
        if gps is None:
            continue
        for below in (TO_SWIM_BELOW_SURFACE, TO_WALK_BELOW_SURFACE):
            assert _clear_of(gps, level - below, ELEVATION_MARGIN), (name, below)


def test_scripted_eyes_are_open_space_or_clearly_nearer(scanned):
    _, runs = scanned
    readings = [e for _, e, _ in runs if e is not None]
    open_reading = max(float(e.max()) for e in readings)
    for (name, eyes, _) in runs:
        if eyes is None:
            continue
        seeing = eyes[eyes < open_reading]
        assert _clear_of(seeing, open_reading), name
        # the nearness the rules compare among stretches: distinct levels, well apart
        levels = np.unique(np.round(open_reading - seeing, 9))
        assert np.all(np.diff(levels) >= MARGIN), (name, levels)


def test_the_reference_response_is_clear_of_the_avoidance_tolerances(scanned):
    config, runs = scanned
    tol = config.assignment.tasks["obstacle_avoidance"].tolerances
    for name, eyes, _ in runs:
        if eyes is None:
            continue
        response = np.abs(eyes[:, 1] - eyes[:, 0])
        seen = response[response > 0]
        for key in ("min_response_rad", "clear_offset_rad"):
            assert _clear_of(seen, tol[key]), (name, key)
            # and a proportional response of half the gain is answered too
            assert _clear_of(0.5 * seen, tol[key]), (name, key)
        assert np.all(0.5 * seen > tol["min_response_rad"]), name


def test_the_wavelength_tolerance_is_midway_to_the_next_wavelength():
    config = load_config()
    c = config.assignment.constants
    lag = 360 / c.L
    nearest_wrong = min(abs(lag - 360 / (c.L + 1)), abs(360 / (c.L - 1) - lag))
    tol = config.assignment.tasks["swim_body_wave"].tolerances["lag_deg"]
    assert tol == pytest.approx(nearest_wrong / 2, rel=0.05)
