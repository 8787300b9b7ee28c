"""World recordings built by hand (no physics): a path, an attitude, the modes and commands.

For the closed-loop components of the tasks (walk_legs in walk_flat, amphibious_course in
webots_world), which read the run summary's speed, the centre of mass and head paths,
the spine's up axes, the GPS mode and the commands after the switch to swimming. The
speed in the summary is computed from the recording by grader.analysis.locomotion, as
in a real run.
"""

from __future__ import annotations

import math

import numpy as np

from grader.analysis.locomotion import forward_speed_bl_s
from grader.analysis.reference import swim_targets, walk_targets
from grader.config.model import Constants, Scenario
from grader.tasks.context import ScenarioRun
from grader.world.recording import N_SPINE, SWIM, WALK, Recording

DT = 0.032
BODY_LENGTH_M = 0.3


def world_run(scenario: Scenario, constants: Constants, *, speed_m_s: float,
              heading_rad: float = 0.0, tip_at_s: float | None = None,
              swim_from_s: float | None = None, switches: bool = True,
              stops_at_s: float | None = None) -> ScenarioRun:
    """A run of ``scenario`` moving straight along ``heading_rad`` at ``speed_m_s``.

    ``tip_at_s``: from then on the spine is upside down. ``swim_from_s``: from then on
    the GPS elevation is below the water (mode SWIM); the commands become the swimming
    wave unless ``switches`` is False. ``stops_at_s``: the robot stops moving then.
    """
    n = math.floor(scenario.duration_s / DT + 1e-9)
    rec = Recording(capacity=n, world=scenario.world, body_length_m=BODY_LENGTH_M)
    t = DT * np.arange(1, n + 1)
    ahead = np.array([math.cos(heading_rad), math.sin(heading_rad), 0.0])
    moving = t if stops_at_s is None else np.minimum(t, stops_at_s)
    com = np.array([-3.0, -1.5, 0.1]) + speed_m_s * moving[:, None] * ahead
    swim = np.zeros(n, bool) if swim_from_s is None else t >= swim_from_s
    phase = -2 * math.pi * constants.FREQUENCY * t
    walking = walk_targets(constants, phase)
    rec.t[:] = t
    rec.commanded[:] = np.where((swim & switches)[:, None], swim_targets(constants, phase),
                                walking)
    rec.applied[:] = rec.commanded
    rec.measured[:] = rec.commanded
    rec.com_pos[:] = com
    rec.base_pos[:] = com + 0.1 * ahead
    rec.base_quat[:] = (0.0, 0.0, 0.0, 1.0)
    # head ahead of the pelvis along the heading, the rest in between
    offsets = np.linspace(0.1, -0.2, N_SPINE)
    rec.spine[:] = com[:, None, :] + offsets[None, :, None] * ahead[None, None, :]
    rec.spine_up_z[:] = 1.0
    if tip_at_s is not None:
        rec.spine_up_z[t >= tip_at_s] = -0.5
    rec.eyes[:] = 0.7
    rec.gps[:] = rec.base_pos
    rec.gps[:, 2] = np.where(swim, -0.05, 0.1)
    rec.mode[:] = np.where(swim, SWIM, WALK)
    rec.n = n
    rec = rec.trimmed()
    summary = {"scenario": scenario.name, "forward_speed_bl_s": forward_speed_bl_s(rec),
               "wall_contacts": 0}
    return ScenarioRun(scenario, "ok", "", rec, summary)
