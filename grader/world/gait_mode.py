"""The sample's rule for choosing the locomotion mode from the GPS elevation.

The official controller starts in WALK, switches to SWIM when the head sinks below
``water_level - 0.015`` and back to WALK when it rises above ``water_level - 0.003``.
The world records the mode this rule gives, so graders know which mode a correct
controller is in at every step, whatever the student's controller did.
"""

from __future__ import annotations

from dataclasses import dataclass

from grader.world.recording import SWIM, WALK

#: when a world's fixture holds the six body joints straight (a scenario's hold_body):
#: never, while this rule says walk, or always
HOLD_BODY_CHOICES: tuple[str, ...] = ("never", "walking", "always")

TO_WALK_BELOW_SURFACE = 0.003
TO_SWIM_BELOW_SURFACE = 0.015


@dataclass
class GaitModeRule:
    water_level: float = 0.0
    mode: int = WALK

    def update(self, elevation: float) -> int:
        if self.mode == SWIM and elevation > self.water_level - TO_WALK_BELOW_SURFACE:
            self.mode = WALK
        elif self.mode == WALK and elevation < self.water_level - TO_SWIM_BELOW_SURFACE:
            self.mode = SWIM
        return self.mode
