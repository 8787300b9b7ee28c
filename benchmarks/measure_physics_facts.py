"""Measure the world's physics facts (the README's table), driven by the handout's formulas.

    python benchmarks/measure_physics_facts.py

The same runs as ``tests/world/test_physics_facts.py`` and
``tests/world/test_webots_fidelity.py``, printed as numbers.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from grader.analysis.locomotion import forward_speed_bl_s, yaw_rate_deg_s
from grader.world.recording import SWIM, Recording
from grader.world.robot import MAX_VELOCITY
from grader.world.simulation import PHYSICS_STEP, SUBSTEPS
from grader.world.worlds import get_world
from tests.world.handout_driver import Gait, drive
from tests.world.webots_sample import drive_sample


def servo_rms(rec: Recording, joints: slice) -> float:
    """rms distance (rad) of the joints from Webots' servo solved exactly on the same
    targets: every 4 ms, v = clamp(10 (target - q), +-cap), q += v dt."""
    q, ideal = np.zeros(10), []
    for target in rec.applied:
        for _ in range(SUBSTEPS):
            q = q + PHYSICS_STEP * np.clip(10.0 * (target - q), -MAX_VELOCITY, MAX_VELOCITY)
        ideal.append(q)
    return float(np.sqrt(np.mean((rec.measured - np.array(ideal))[:, joints] ** 2)))


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    swim = drive("swim_open_water", 8.0)
    print(f"swim_open_water: {forward_speed_bl_s(swim):.3f} BL/s, head z "
          f"{swim.gps[:, 2].min():.3f}..{swim.gps[:, 2].max():.3f} m, "
          f"swim mode {100 * np.mean(swim.mode == SWIM):.0f}% of steps")
    print(f"  joints off Webots' ideal servo: {servo_rms(swim, slice(0, 10)):.4f} rad rms")
    sample = drive_sample("swim_open_water", 8.0)
    print(f"the Webots sample's controller (salamander.c), swim_open_water: "
          f"{forward_speed_bl_s(sample):.3f} BL/s")
    back = drive("swim_open_water", 8.0, Gait(direction=+1))
    print(f"reversed wave: {forward_speed_bl_s(back):.3f} BL/s")
    speeds = {f: forward_speed_bl_s(drive("swim_open_water", 8.0, Gait(frequency=f)))
              for f in (1.0, 1.4, 1.8)}
    print("frequency: " + ", ".join(f"{f} Hz {v:.3f}" for f, v in speeds.items()) + " BL/s")
    for offset in (0.1, -0.1, 0.0):
        rate = yaw_rate_deg_s(drive("swim_open_water", 8.0, Gait(spine_offset=offset)))
        print(f"spine offset {offset:+.1f}: yaw rate {rate:+.1f} deg/s")
    for world, gait, seconds in (("swim_wall", Gait(), 12.0),
                                 ("walk_wall", Gait(mode="walk"), 25.0)):
        eyes = drive(world, seconds, Gait(mode=gait.mode, spine_offset=None))
        blind = drive(world, seconds, Gait(mode=gait.mode, spine_offset=0.0))
        print(f"{world}: contact steps with eyes {int((eyes.wall_contacts > 0).sum())}, "
              f"blind {int((blind.wall_contacts > 0).sum())}")
    eyes, blind = drive_sample("walk_wall", 25.0), drive_sample("walk_wall", 25.0, eyes=False)
    print(f"walk_wall, the sample's controller: contact steps with eyes "
          f"{int((eyes.wall_contacts > 0).sum())}, blind {int((blind.wall_contacts > 0).sum())}")
    walk = drive("walk_flat", 10.0, Gait(mode="walk"))
    print(f"walk_flat, handout gait: {forward_speed_bl_s(walk):.3f} BL/s, "
          f"lowest up-axis z {walk.spine_up_z.min():.2f}, eyes in open space "
          f"{walk.eyes[0, 0]:.3f} / {walk.eyes[0, 1]:.3f} m at the start, "
          f"{walk.eyes.min():.2f}..{walk.eyes.max():.2f} while walking")
    speeds = [forward_speed_bl_s(walk)]
    for nudge in (1e-12, 1e-9, 1e-6):
        nudged = drive("walk_flat", 10.0, Gait(mode="walk", nudge=nudge))
        speeds.append(forward_speed_bl_s(nudged))
        print(f"  the same with target_angle[0] nudged by {nudge:g}: "
              f"{speeds[-1]:.3f} BL/s")
    print(f"  spread over the nudges: {max(speeds) - min(speeds):.3f} BL/s")
    sample_walk = drive_sample("walk_flat", 10.0)
    print(f"walk_flat, the sample's controller: {forward_speed_bl_s(sample_walk):.3f} BL/s")
    legs = drive("walk_flat", 6.0, Gait(mode="walk", walk_body=False))
    legs_back = drive("walk_flat", 6.0, Gait(mode="walk", walk_body=False, direction=+1))
    print(f"legs only (body straight): {forward_speed_bl_s(legs):.3f} BL/s, "
          f"phase increasing {forward_speed_bl_s(legs_back):.3f} BL/s; legs off the "
          f"ideal servo {servo_rms(legs, slice(6, 10)):.2f} rad rms")
    slope = get_world("webots_world").with_start(x=-3.0, y=-1.5, z=0.25 * 1.5 / 2.86 + 0.049)
    course = drive(slope, 30.0, Gait(mode="auto", spine_offset=None), hold_body="walking")
    first = int(np.argmax(course.mode == SWIM)) if course.mode.any() else None
    if first is None:
        print("webots_world from the slope: never reached the water")
    else:
        print(f"webots_world from the slope (body held on land): swimming after "
              f"{course.t[first]:.1f} s, at y = {course.gps[first, 1]:.2f} m; "
              f"end y = {course.gps[-1, 1]:.2f} m; contact steps "
              f"{int((course.wall_contacts > 0).sum())}")
    for nudge in (0.0, 1e-12, 1e-9, 1e-6, 1e-4):
        free = drive("webots_world", 60.0, Gait(mode="auto", spine_offset=None, nudge=nudge))
        swim = free.mode == SWIM
        when = f"swimming after {free.t[int(np.argmax(swim))]:.1f} s" if swim.any() else \
            "never in the water"
        print(f"webots_world from the sample's start, body free, nudge {nudge:g}: {when}; "
              f"end y = {free.gps[-1, 1]:.2f} m; contact steps "
              f"{int((free.wall_contacts > 0).sum())}")


if __name__ == "__main__":
    main()
