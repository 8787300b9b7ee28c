"""When a controller switched between walking and swimming, told from its motor commands.

On the bench (scripted GPS elevation) the world records the mode the sample's GPS rule
gives after every step; the controller reads that reading before it computes its next
command, so the mode expected of command row ``k`` is the rule's mode at row ``k - 1``.

Which mode the controller is in is told from what it sends, by one of two features:

- the legs: parked (all four at one angle, modulo a full turn, and not moving from the
  row before or after) in swim mode, turning in walk mode;
- the body: a standing bend (``WALK_BODY_PROFILE[i]`` times one value) in walk mode, a
  travelling wave in swim mode.

A controller with one of these wrong (swim legs that keep turning, a travelling wave on
land) still shows its switches in the other, so the feature that agrees better with the
expected modes is used. Neither feature flickers for a controller that keeps to one
mode (parked legs are held, a standing body is one value times the profile), so the
graders count every switch (``min_rows=1``): a changed switch that chatters between the
modes at every step (thresholds swapped, hysteresis removed) shows as many switches.
``min_rows`` > 1 merges shorter runs into their neighbours.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grader.analysis.legs import circular_distance
from grader.world.recording import SWIM, WALK

#: legs (or body joints) equal within this (rad) tell the mode; amphibious_course's
#: ``mode_feature_rad`` tolerance has this default
FEATURE_TOL_RAD = 0.05


@dataclass(frozen=True)
class Switch:
    #: first command row in the new mode
    row: int
    #: WALK or SWIM, the mode switched to
    to_mode: int
    #: the GPS elevation read just before that row (what made the switch)
    elevation: float
    #: simulated time of that row (s)
    t: float


def expected_modes(rec_mode: np.ndarray) -> np.ndarray:
    """The mode expected of each command row (the rule's mode one row earlier)."""
    mode = np.asarray(rec_mode, dtype=int)
    if len(mode) == 0:
        return mode
    return np.concatenate([[WALK], mode[:-1]])


def parked_rows(legs: np.ndarray, tol_rad: float) -> np.ndarray:
    """Rows where the four leg targets are one angle (mod 2*pi) held from a neighbour row."""
    legs = np.asarray(legs, dtype=float)
    n = len(legs)
    if n == 0:
        return np.zeros(0, dtype=bool)
    together = np.all(circular_distance(legs, legs[:, :1]) <= tol_rad, axis=1)
    still = np.all(circular_distance(np.diff(legs, axis=0), 0.0) <= tol_rad, axis=1)
    held = np.zeros(n, dtype=bool)
    held[1:] |= still
    held[:-1] |= still
    return together & held


def standing_body_rows(body: np.ndarray, profile: tuple[float, ...] | np.ndarray,
                       tol_rad: float) -> np.ndarray:
    """Rows where the six body targets are ``profile[i]`` times one common value."""
    body = np.asarray(body, dtype=float)
    p = np.asarray(profile, dtype=float)
    if len(body) == 0:
        return np.zeros(0, dtype=bool)
    # least-squares common value per row, then the largest deviation from it
    scale = body @ p / max(float(p @ p), 1e-12)
    fit = np.outer(scale, p)
    return np.max(np.abs(body - fit), axis=1) <= tol_rad


def command_modes(commanded: np.ndarray, expected: np.ndarray, profile: tuple[float, ...],
                  tol_rad: float) -> tuple[np.ndarray, str]:
    """Mode of each command row by the more telling feature, and that feature's name."""
    by_legs = np.where(parked_rows(commanded[:, 6:], tol_rad), SWIM, WALK)
    by_body = np.where(standing_body_rows(commanded[:, :6], profile, tol_rad), WALK, SWIM)
    legs_fit = float(np.mean(by_legs == expected)) if len(expected) else 0.0
    body_fit = float(np.mean(by_body == expected)) if len(expected) else 0.0
    return (by_legs, "legs") if legs_fit >= body_fit else (by_body, "body")


def smooth_runs(modes: np.ndarray, min_rows: int) -> np.ndarray:
    """``modes`` with runs shorter than ``min_rows`` given the mode of the run before.

    A short first run takes the mode of the run after it: the first recorded row holds
    the targets set before the controller's first ``step`` (usually all zeros, which read
    as walking), and must not count as a switch.
    """
    out = np.asarray(modes, dtype=int).copy()
    n = len(out)
    k = 0
    while k < n:
        end = k
        while end < n and out[end] == out[k]:
            end += 1
        if end - k < min_rows and k > 0:
            out[k:end] = out[k - 1]
        elif end - k < min_rows and end < n:
            out[k:end] = out[end]
        k = end
    return out


def switches(modes: np.ndarray, t: np.ndarray, gps_z: np.ndarray, min_rows: int = 4,
             start: int = 1) -> list[Switch]:
    """Switches of a (smoothed) mode sequence, from row ``start`` on."""
    m = smooth_runs(modes, min_rows)
    out = []
    for k in range(max(start, 1), len(m)):
        if m[k] != m[k - 1]:
            out.append(Switch(row=k, to_mode=int(m[k]), elevation=float(gps_z[k - 1]),
                              t=float(t[k])))
    return out
