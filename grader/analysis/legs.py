"""Leg commands judged as motion of a leg: angles are positions on a circle.

Two targets that differ by a whole turn put the leg in the same place, so positions are
compared modulo 2*pi (Python's ``%`` and C's/``math.fmod`` give parked angles a whole
turn apart: the same leg position, no penalty). How far a leg *turns* is read from the
raw targets, because a motor with unlimited rotation follows a target literally: a
target going from 0 to -2*pi is one full turn, a target jumping back by 2*pi is a turn
the other way. A "parked" leg holds one position modulo 2*pi, except for quick full
turns (a 2*pi step in the target), which is what ``phase - fmod(phase, 2*pi)`` does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TWO_PI = 2 * math.pi


def circular_mean(angles: np.ndarray) -> float:
    """Mean direction of ``angles`` (rad), in [-pi, pi); 0 for an empty array."""
    if len(angles) == 0:
        return 0.0
    return float(np.angle(np.mean(np.exp(1j * np.asarray(angles)))))


def circular_distance(a: np.ndarray | float, b: np.ndarray | float) -> np.ndarray:
    """Absolute angle between positions ``a`` and ``b`` on the circle, in [0, pi]."""
    d = (np.asarray(a, float) - np.asarray(b, float) + math.pi) % TWO_PI - math.pi
    return np.abs(d)


@dataclass(frozen=True)
class LegMotion:
    #: net turning rate from the raw targets (rev/s; negative = the walking direction)
    rate_rev_s: float
    #: most common position modulo 2*pi (rad, in [-pi, pi))
    hold_angle: float
    #: fraction of samples within ``hold_tol`` of ``hold_angle`` (mod 2*pi)
    hold_fraction: float
    #: number of full-turn steps (|jump| close to 2*pi within one control step)
    quick_turns: int


def leg_motion(t: np.ndarray, angle: np.ndarray, hold_tol: float = 0.15) -> LegMotion:
    """Describe one leg's target over time."""
    t = np.asarray(t, float)
    a = np.asarray(angle, float)
    span = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    rate = float((a[-1] - a[0]) / span / TWO_PI) if span > 0 else 0.0
    hold = circular_mean(a)
    # a better "mode" than the mean for a turning leg: the densest position
    hist, edges = np.histogram(np.mod(a, TWO_PI), bins=72, range=(0, TWO_PI))
    centre = float((edges[int(np.argmax(hist))] + edges[int(np.argmax(hist)) + 1]) / 2)
    near = circular_distance(a, centre) <= hold_tol
    if near.any():
        hold = circular_mean(a[near])
    fraction = float(np.mean(circular_distance(a, hold) <= hold_tol))
    jumps = np.abs(np.diff(a))
    quick = int(np.sum(np.abs(jumps - TWO_PI) < 0.5))
    return LegMotion(rate, hold, fraction, quick)


def relative_phases(angles: np.ndarray) -> np.ndarray:
    """Each leg's position relative to leg 1 (rad, [0, 2*pi)), circular mean over time."""
    a = np.asarray(angles, float)
    rel = a - a[:, :1]
    return np.array([circular_mean(rel[:, j]) % TWO_PI for j in range(a.shape[1])])
