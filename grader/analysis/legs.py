"""Leg commands judged as motion of a leg: angles are positions on a circle.

Two targets that differ by a whole turn put the leg in the same place, so positions are
compared modulo 2*pi (Python's ``%`` and C's/``math.fmod`` give parked angles a whole
turn apart: the same leg position, no penalty). How far a leg *turns* is read from the
raw targets, because a motor with unlimited rotation follows a target literally: a
target going from 0 to -2*pi is one full turn, a target jumping back by 2*pi is a turn
the other way. A "parked" leg holds one position modulo 2*pi, except for quick full
turns (a 2*pi step in the target), which is what ``phase - fmod(phase, 2*pi)`` does.

A leg's *shape* is judged on its whole trajectory, not on its end points (where a window
ends would decide a staircase's net rate): ``continuous`` (turns the same way at a
steady rate: the walking legs), ``staircase`` (holds, then a whole turn at once: the
swimming legs' ``phase - fmod(phase, 2*pi)``), ``sawtooth`` (turns steadily but jumps
back a whole turn each time: a wrapped phase), ``back_and_forth`` (swings one way then
the other: ``sin(phase)``), ``still`` (holds one angle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from grader.analysis.median import median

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


#: the shapes :func:`leg_shape` tells apart, with what each means for a walking leg
SHAPES: dict[str, str] = {
    "continuous": "turns continuously",
    "staircase": "holds, then makes a whole turn at once (a staircase)",
    "sawtooth": "turns with phase but jumps back a whole turn each cycle (a sawtooth)",
    "back_and_forth": "swings back and forth",
    "still": "holds still",
    "irregular": "moves irregularly",
}


@dataclass(frozen=True)
class LegShape:
    #: one of SHAPES
    kind: str
    #: the turning rate without the whole-turn jumps (rev/s; negative: the walking
    #: direction): where the window ends changes it by a fraction of a step at most
    steady_rate_rev_s: float
    #: fraction of control steps in which the target holds still
    held_fraction: float
    #: whole-turn jumps per second (signed: negative jumps decrease the target)
    jumps_per_s: float
    #: sign reversals of the moving steps per second
    reversals_per_s: float


def leg_shape(t: np.ndarray, angle: np.ndarray, *, still_rad: float = 0.05) -> LegShape:
    """The shape of one leg's target trajectory (see :data:`SHAPES`)."""
    t = np.asarray(t, float)
    a = np.asarray(angle, float)
    if len(a) < 3 or float(np.ptp(a)) < still_rad:
        return LegShape("still", 0.0, 1.0, 0.0, 0.0)
    span = float(t[-1] - t[0])
    d = np.diff(a)
    # a jump is a whole turn (or several) at once among small steps: a leg whose every
    # step is large (a phase in degrees) is turning fast, not jumping
    still_step = np.abs(d) < 1e-6
    typical = median(np.abs(d))
    whole = np.abs(d - np.round(d / TWO_PI) * TWO_PI) < 0.5
    jump = (np.abs(d) >= math.pi) & whole & (typical < 1.0)
    held = still_step & ~jump
    moving = ~jump & ~held
    held_fraction = float(np.mean(held))
    n_jumps = int(np.sum(jump))
    at = t[1:][jump]
    if n_jumps >= 2 and at[-1] > at[0]:
        # from the first jump to the last: no window end decides how many there are
        jumps_per_s = float(np.sum(np.sign(d[jump][1:]))) / float(at[-1] - at[0])
    else:
        jumps_per_s = float(np.sum(np.sign(d[jump]))) / span if span > 0 else 0.0
    steps = d[moving]
    steady = float(np.sum(steps)) / span / TWO_PI if span > 0 else 0.0
    signs = np.sign(steps)
    reversals = float(np.sum(signs[1:] != signs[:-1])) / span if len(steps) > 1 and span else 0.0
    one_way = len(steps) > 0 and float(np.mean(signs == np.sign(median(steps)))) >= 0.95
    if held_fraction >= 0.6 and n_jumps:
        kind = "staircase"
    elif held_fraction >= 0.9:
        kind = "still"
    elif one_way and n_jumps and np.sign(jumps_per_s) == -np.sign(steady):
        kind = "sawtooth"
    elif one_way:
        kind = "continuous"
    elif reversals > 0 and float(np.mean(moving)) >= 0.5:
        kind = "back_and_forth"
    else:
        kind = "irregular"
    return LegShape(kind, steady, held_fraction, jumps_per_s, reversals)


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
