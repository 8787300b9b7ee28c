"""The Webots sample's own controller, ported as a test controller, driven in-process.

A line-by-line port of ``projects/robots/epfl/biorob/controllers/salamander/
salamander.c`` (Cyberbotics), AUTO mode (no keyboard): ``spine_offset = right - left``
from the eyes, the phase decreasing at 1.4 Hz, the GPS rule with its hysteresis, an
S-shaped standing wave on land (``A = {-0.7, 1, 1, 0, -1, -1}``, WALK_AMPL 0.6) with the
legs turning in a trot, and in water a travelling wave of ``2*pi/6`` per joint with the
``(i+5)/10`` envelope (SWIM_AMPL 1.0), the legs left parked backwards.

The world uses Webots' leg frame (angle 0 points the leg down), so the targets go to
the motors unchanged. ``eyes=False`` is the same controller blind: its spine offset stays 0.
"""

from __future__ import annotations

import math

import numpy as np

from grader.world.recording import Recording
from grader.world.robot import clamp_to_limits
from grader.world.simulation import CONTROL_STEP, Simulation
from grader.world.worlds import WorldSpec

FREQUENCY = 1.4
WALK_AMPL = 0.6
SWIM_AMPL = 1.0
WATER_LEVEL = 0.0
A = (-0.7, 1.0, 1.0, 0.0, -1.0, -1.0)
WALK, SWIM = "walk", "swim"


class WebotsSample:
    """``main()``'s loop body of salamander.c: :meth:`step` maps readings to targets."""

    def __init__(self, eyes: bool = True, nudge: float = 0.0) -> None:
        """``nudge`` (rad) is added to target_position[0] every step, after the clamp: a
        tiny difference, to probe how sensitive a run is."""
        self.eyes = eyes
        self.nudge = nudge
        self.phase = 0.0
        self.locomotion = WALK
        self.spine_offset = 0.0
        #: target_position[]
        self.target = np.zeros(10)

    def step(self, left: float, right: float, elevation: float) -> np.ndarray:
        if self.eyes:
            self.spine_offset = right - left
        self.phase -= CONTROL_STEP * FREQUENCY * 2.0 * math.pi
        phase, target = self.phase, self.target
        if self.locomotion == SWIM and elevation > WATER_LEVEL - 0.003:
            self.locomotion = WALK
            phase = self.phase = target[6]
        elif self.locomotion == WALK and elevation < WATER_LEVEL - 0.015:
            self.locomotion = SWIM
            target[6:] = phase - math.fmod(phase, 2.0 * math.pi) - math.pi / 2
        if self.locomotion == WALK:
            for i in range(6):
                target[i] = WALK_AMPL * A[i] * math.sin(phase) + self.spine_offset
            target[6:] = (phase, phase + math.pi, phase + math.pi, phase)
        else:
            for i in range(6):
                target[i] = (SWIM_AMPL * math.sin(phase + i * (2 * math.pi / 6)) * ((i + 5) / 10.0)
                             + self.spine_offset)
        target[:] = clamp_to_limits(target)
        out = target.copy()
        out[0] += self.nudge
        return out


def drive_sample(world: str | WorldSpec, duration_s: float, *, eyes: bool = True,
                 nudge: float = 0.0) -> Recording:
    """Run the sample's controller in ``world`` for ``duration_s``; the recording."""
    sim = Simulation(world, duration_s=duration_s)
    readings = sim.reset()
    controller = WebotsSample(eyes, nudge)
    while not sim.done:
        readings = sim.step(controller.step(readings.ds_left, readings.ds_right,
                                            readings.gps[2]))
    sim.close()
    return sim.recording.trimmed()
