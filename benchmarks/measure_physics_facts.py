"""Measure the world's physics facts (docs/world.md's table), driven by the handout's
formulas or by the Webots sample's own controller.

    python benchmarks/measure_physics_facts.py             # every section (long: land runs)
    python benchmarks/measure_physics_facts.py --only eyes --only course

The same runs as ``tests/world/test_physics_facts.py`` and
``tests/world/test_webots_fidelity.py``, printed as numbers. Sections: eyes, swim,
walls, walk, servo, course, start (the sample's own start, nudged), chaos (the
handout's C-shaped walk from the sample's start, body free, nudged).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from grader.analysis.locomotion import forward_speed_bl_s, yaw_rate_deg_s
from grader.world.bullet import pb
from grader.world.recording import SWIM, Recording
from grader.world.robot import MAX_VELOCITY
from grader.world.sensors import ENVIRONMENT_GROUP, Eyes
from grader.world.simulation import PHYSICS_STEP, SUBSTEPS
from grader.world.worlds import get_world
from tests.world.handout_driver import Gait, drive
from tests.world.webots_sample import drive_sample

SECTIONS = ("eyes", "swim", "walls", "walk", "servo", "course", "start", "chaos")
NUDGES = (0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3)


def servo_rms(rec: Recording, joints: slice) -> float:
    """rms distance (rad) of the joints from Webots' servo solved exactly on the same
    targets: every 4 ms, v = clamp(10 (target - q), +-cap), q += v dt."""
    return float(np.sqrt(np.mean(servo_error(rec)[:, joints] ** 2)))


def servo_error(rec: Recording) -> np.ndarray:
    """Joint angles minus Webots' ideal servo's, one row per control step."""
    q, ideal = np.zeros(10), []
    for target in rec.applied:
        for _ in range(SUBSTEPS):
            q = q + PHYSICS_STEP * np.clip(10.0 * (target - q), -MAX_VELOCITY, MAX_VELOCITY)
        ideal.append(q)
    return rec.measured - np.array(ideal)


def returns_to_walk(rec: Recording) -> tuple[float | None, int]:
    """(time of the first switch to swimming, switches back to walking after it)."""
    swim = rec.mode == SWIM
    if not swim.any():
        return None, 0
    k = int(np.argmax(swim))
    return float(rec.t[k]), int(np.sum(swim[k:-1] & ~swim[k + 1:]))


def eyes() -> None:
    c = pb.connect(pb.DIRECT)
    try:
        floor = pb.createMultiBody(0.0, pb.createCollisionShape(pb.GEOM_PLANE,
                                                                physicsClientId=c),
                                   physicsClientId=c)
        pb.setCollisionFilterGroupMask(floor, -1, ENVIRONMENT_GROUP, 0xFFFF, physicsClientId=c)
        sensors = Eyes(c)
        for pitch in (0.0, 4.0):
            rot = np.array(pb.getMatrixFromQuaternion(pb.getQuaternionFromEuler(
                (0.0, math.radians(pitch), 0.0)))).reshape(3, 3)
            left, right = sensors.read(np.array([0.0, 0.0, 0.044]), rot)
            print(f"eyes over flat land, head 0.044 m up, pitched {pitch:g} deg: "
                  f"{left:.4f} / {right:.4f} m (eyeR - eyeL {right - left:+.5f})")
    finally:
        pb.disconnect(c)
    walk = drive("walk_flat", 4.0, Gait(mode="walk"))
    print(f"walk_flat, handout gait: eyes {walk.eyes[0, 0]:.3f} / {walk.eyes[0, 1]:.3f} m at "
          f"the start, {walk.eyes.min():.2f}..{walk.eyes.max():.2f} while walking, "
          f"eyeR - eyeL within +-{np.abs(walk.eyes[:, 1] - walk.eyes[:, 0]).max():.3f}")


def swim() -> None:
    rec = drive("swim_open_water", 8.0)
    z = rec.gps[:, 2]
    print(f"swim_open_water, handout: {forward_speed_bl_s(rec):.3f} BL/s, head z "
          f"{z.min():.4f}..{z.max():.4f} m (mean {z[len(z) // 4:].mean():.4f}), swim mode "
          f"{100 * np.mean(rec.mode == SWIM):.0f}% of steps; joints off Webots' ideal "
          f"servo {servo_rms(rec, slice(0, 10)):.4f} rad rms")
    sample = drive_sample("swim_open_water", 8.0)
    z = sample.gps[:, 2]
    print(f"swim_open_water, the sample's controller: {forward_speed_bl_s(sample):.3f} BL/s, "
          f"head z {z.min():.4f}..{z.max():.4f} m (mean {z[len(z) // 4:].mean():.4f})")
    back = drive("swim_open_water", 8.0, Gait(direction=+1))
    print(f"reversed wave: {forward_speed_bl_s(back):.3f} BL/s")
    speeds = {f: forward_speed_bl_s(drive("swim_open_water", 8.0, Gait(frequency=f)))
              for f in (1.0, 1.4, 1.8)}
    print("frequency: " + ", ".join(f"{f} Hz {v:.3f}" for f, v in speeds.items()) + " BL/s")
    for offset in (0.1, -0.1, 0.0):
        rate = yaw_rate_deg_s(drive("swim_open_water", 8.0, Gait(spine_offset=offset)))
        print(f"spine offset {offset:+.1f}: yaw rate {rate:+.1f} deg/s")


def walls() -> None:
    for world, mode, seconds in (("swim_wall", "swim", 12.0), ("walk_wall", "walk", 25.0)):
        seen = drive(world, seconds, Gait(mode=mode, spine_offset=None))
        blind = drive(world, seconds, Gait(mode=mode, spine_offset=0.0))
        print(f"{world}, handout: contact steps with eyes {int((seen.wall_contacts > 0).sum())}, "
              f"blind {int((blind.wall_contacts > 0).sum())}")
    seen, blind = drive_sample("walk_wall", 25.0), drive_sample("walk_wall", 25.0, eyes=False)
    print(f"walk_wall, the sample's controller: contact steps with eyes "
          f"{int((seen.wall_contacts > 0).sum())}, blind {int((blind.wall_contacts > 0).sum())}")


def walk() -> None:
    speeds = []
    for nudge in (0.0, 1e-12, 1e-9, 1e-6):
        rec = drive("walk_flat", 10.0, Gait(mode="walk", nudge=nudge))
        speeds.append(forward_speed_bl_s(rec))
        print(f"walk_flat, handout gait (C-shaped body), nudge {nudge:g}: {speeds[-1]:.3f} "
              f"BL/s, lowest up-axis z {rec.spine_up_z.min():.2f}")
    print(f"  spread over the nudges: {max(speeds) - min(speeds):.3f} BL/s")
    held = drive("walk_flat", 10.0, Gait(mode="walk"), hold_body="always")
    print(f"walk_flat, handout legs, body held straight (the graded walk_flat): "
          f"{forward_speed_bl_s(held):.3f} BL/s")
    print(f"walk_flat, the sample's controller: "
          f"{forward_speed_bl_s(drive_sample('walk_flat', 10.0)):.3f} BL/s")
    legs = drive("walk_flat", 6.0, Gait(mode="walk", walk_body=False))
    back = drive("walk_flat", 6.0, Gait(mode="walk", walk_body=False, direction=+1))
    print(f"legs only (body straight): {forward_speed_bl_s(legs):.3f} BL/s, phase increasing "
          f"{forward_speed_bl_s(back):.3f} BL/s")


def servo() -> None:
    for name, rec in (("legs only", drive("walk_flat", 6.0, Gait(mode="walk", walk_body=False))),
                      ("handout walk", drive("walk_flat", 6.0, Gait(mode="walk"))),
                      ("sample walk", drive_sample("walk_flat", 6.0))):
        err = servo_error(rec)[:, 6:]
        print(f"walk_flat, {name}: legs {np.sqrt(np.mean(err ** 2)):.3f} rad rms off Webots' "
              f"ideal servo (at most {np.abs(err).max():.2f}); body "
              f"{servo_rms(rec, slice(0, 6)):.4f}")


def course() -> None:
    slope = get_world("webots_world").with_start(x=-3.0, y=-1.5, z=0.25 * 1.5 / 2.86 + 0.049,
                                                 pitch=math.atan(0.25 / 2.86))
    for nudge in (0.0, 1e-9):
        rec = drive(slope, 20.0, Gait(mode="auto", spine_offset=None, nudge=nudge),
                    hold_body="walking")
        first, back = returns_to_walk(rec)
        print(f"webots_world from the slope, handout (legs parked down), body held on land, "
              f"nudge {nudge:g}: swimming after {first} s, {back} returns to walking, "
              f"furthest y {rec.gps[:, 1].max():.2f} m, end y {rec.gps[-1, 1]:.2f} m")
    rec = drive_sample(slope, 20.0)
    first, back = returns_to_walk(rec)
    print(f"webots_world from the slope, the sample's controller (legs parked backward): "
          f"swimming after {first} s, {back} returns to walking, end y {rec.gps[-1, 1]:.2f} m, "
          f"contact steps {int((rec.wall_contacts > 0).sum())}")


def start() -> None:
    times = []
    for nudge in NUDGES:
        rec = drive_sample("webots_world", 20.0, nudge=nudge)
        first, back = returns_to_walk(rec)
        if first is not None:
            times.append(first)
        print(f"webots_world from the sample's start, the sample's controller, nudge "
              f"{nudge:g}: swimming after {first} s, {back} returns to walking, end y "
              f"{rec.gps[-1, 1]:.2f} m, contact steps {int((rec.wall_contacts > 0).sum())}")
    print(f"  reaches the water after {min(times):.2f}..{max(times):.2f} s "
          f"({len(times)} of {len(NUDGES)})")


def chaos() -> None:
    outcomes = []
    for nudge in NUDGES:
        rec = drive("webots_world", 60.0, Gait(mode="auto", spine_offset=None, nudge=nudge))
        first, back = returns_to_walk(rec)
        outcomes.append((first, float(rec.gps[-1, 1])))
        print(f"webots_world from the sample's start, handout, body free, nudge {nudge:g}: "
              f"swimming after {first} s, {back} returns to walking, end y "
              f"{rec.gps[-1, 1]:.2f} m, contact steps {int((rec.wall_contacts > 0).sum())}")
    reached = [t for t, _ in outcomes if t is not None]
    ends = [y for _, y in outcomes]
    print(f"  reached the water in {len(reached)} of {len(NUDGES)} runs"
          + (f", after {min(reached):.1f}..{max(reached):.1f} s" if reached else "")
          + f"; end y {min(ends):.2f}..{max(ends):.2f} m")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", action="append", choices=SECTIONS,
                        help="run only this section (repeatable)")
    chosen = parser.parse_args().only or SECTIONS
    for name in SECTIONS:
        if name in chosen:
            globals()[name]()


if __name__ == "__main__":
    main()
