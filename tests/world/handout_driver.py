"""Drive the world in-process with the handout's formulas (no controller process).

The physics facts of the world are stated for these formulas, so the world's tests
use them directly: FREQUENCY 1.4 Hz, SWIM_AMPL 1.0, WALK_AMPL 0.6, L = 5, b = 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from grader.world.gait_mode import GaitModeRule
from grader.world.recording import SWIM, WALK, Recording
from grader.world.simulation import CONTROL_STEP, Simulation
from grader.world.worlds import WorldSpec

L, B = 5.0, 1.0


@dataclass(frozen=True)
class Gait:
    frequency: float = 1.4
    swim_ampl: float = 1.0
    walk_ampl: float = 0.6
    #: -1: the phase decreases (the handout); +1: the wave runs tail to head
    direction: int = -1
    #: "swim", "walk", or "auto" (the sample's GPS rule with its hand-over)
    mode: str = "swim"
    #: constant spine offset, or None to use ``eyeR - eyeL``
    spine_offset: float | None = 0.0
    walk_body: bool = True
    #: added to target_angle[0] every step: a tiny difference, to probe sensitivity
    nudge: float = 0.0


def drive(world: str | WorldSpec, duration_s: float, gait: Gait = Gait(),
          hold_body: str = "never") -> Recording:
    sim = Simulation(world, duration_s=duration_s, hold_body=hold_body)
    readings = sim.reset()
    rule = GaitModeRule()
    phase = 0.0
    target = np.zeros(10)
    while not sim.done:
        offset = (readings.ds_right - readings.ds_left if gait.spine_offset is None
                  else gait.spine_offset)
        phase += gait.direction * gait.frequency * 2 * math.pi * CONTROL_STEP
        if gait.mode == "auto":
            before = rule.mode
            mode = rule.update(readings.gps[2])
            if before == SWIM and mode == WALK:
                phase = target[6]
            elif before == WALK and mode == SWIM:
                target[6:] = phase - math.fmod(phase, 2 * math.pi)
        else:
            mode = SWIM if gait.mode == "swim" else WALK
        if mode == SWIM:
            for i in range(6):
                target[i] = (gait.swim_ampl * ((i / L + B) / (1 + B))
                             * math.sin(2 * math.pi * i / L + phase) + offset)
            target[6:] = phase - math.fmod(phase, 2 * math.pi)
        else:
            target[:6] = (gait.walk_ampl * math.sin(phase) if gait.walk_body else 0.0) + offset
            target[6:] = [phase, phase + math.pi, phase + math.pi, phase]
        target[0] += gait.nudge
        readings = sim.step(target)
    sim.close()
    return sim.recording.trimmed()
