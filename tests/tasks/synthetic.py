"""Recordings built by hand from a controller written in Python, without physics.

A :class:`Student` follows the template's loop (phase update, the sample's mode switch
with hysteresis, the six formulas), each piece replaceable, so task tests can feed the
graders exact commands in a few milliseconds.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from grader.config.model import Scenario
from grader.tasks.context import ScenarioRun
from grader.world.recording import SWIM, WALK, Recording

TWO_PI = 2 * math.pi
DT = 0.032
BODY_LIMIT = 1.13446


def swim_body(i: int, phase: float, off: float) -> float:
    return 1.0 * ((i / 5 + 1) / 2) * math.sin(TWO_PI * i / 5 + phase) + off


def swim_legs(j: int, phase: float) -> float:
    return phase - math.fmod(phase, TWO_PI)


def walk_body(i: int, phase: float, off: float) -> float:
    return 0.6 * math.sin(phase) + off


def walk_legs(j: int, phase: float) -> float:
    return phase + (0.0, math.pi, math.pi, 0.0)[j]


def spine(left: float, right: float) -> float:
    return right - left


@dataclass
class Student:
    swim_body: Callable[[int, float, float], float] = swim_body
    swim_legs: Callable[[int, float], float] = swim_legs
    walk_body: Callable[[int, float, float], float] = walk_body
    walk_legs: Callable[[int, float], float] = walk_legs
    spine: Callable[[float, float], float] = spine
    dphase: float = -TWO_PI * 1.4 * DT
    #: the given mode switch's thresholds (elevation below the water, m)
    to_walk_above: float = -0.003
    to_swim_below: float = -0.015
    #: the given handover: the walking phase from the parked legs' targets
    handover: Callable[[np.ndarray, float], float] = lambda targets, phase: targets[6]
    #: keep phase in [0, 2*pi) after each update (phase %= 2*pi)
    wrap_phase: bool = False
    state: dict = field(default_factory=dict)


def record(student: Student, scenario: Scenario) -> Recording:
    """Run ``student`` against a bench scenario's scripted sensors."""
    n = math.floor(scenario.duration_s / DT + 1e-9)
    rec = Recording(capacity=n, world=scenario.world)
    eyes_fn = scenario.sensors.eyes if scenario.sensors else None
    gps_fn = scenario.sensors.gps if scenario.sensors else None
    phase, mode = 0.0, SWIM
    targets = np.zeros(10)
    reading_eyes, reading_z = (0.7, 0.7), 0.0
    for k in range(n):
        t = (k + 1) * DT
        # the controller computes this step's targets from the previous readings
        if k > 0:
            z = reading_z
            if mode == SWIM and z > student.to_walk_above:
                mode = WALK
                phase = student.handover(targets, phase)
            elif mode == WALK and z < student.to_swim_below:
                mode = SWIM
                targets[6:] = phase - math.fmod(phase, TWO_PI)
            phase += student.dphase
            if student.wrap_phase:
                phase %= TWO_PI
            off = student.spine(*reading_eyes)
            if mode == SWIM:
                targets = np.array([student.swim_body(i, phase, off) for i in range(6)]
                                   + [student.swim_legs(j, phase) for j in range(4)])
            else:
                targets = np.array([student.walk_body(i, phase, off) for i in range(6)]
                                   + [student.walk_legs(j, phase) for j in range(4)])
        rec.t[k] = t
        # the template clamps the body to the motor limits before sending
        targets[:6] = np.clip(targets[:6], -BODY_LIMIT, BODY_LIMIT)
        rec.commanded[k] = targets
        rec.applied[k] = targets
        rec.measured[k] = targets
        reading_eyes = eyes_fn(t) if eyes_fn else (0.7, 0.7)
        reading_z = gps_fn(t)[2] if gps_fn else 0.1
        rec.eyes[k] = reading_eyes
        rec.gps[k] = (0.0, 0.0, reading_z)
        # the world's record of the sample's GPS rule, with its hysteresis
        previous = rec.mode[k - 1] if k else WALK
        rec.mode[k] = (SWIM if reading_z < -0.015 else
                       WALK if reading_z > -0.003 else previous)
        rec.spine_up_z[k] = 1.0
    rec.n = n
    return rec.trimmed()


def bench_run(student: Student, scenario: Scenario) -> ScenarioRun:
    return ScenarioRun(scenario, "ok", "", record(student, scenario), {})
