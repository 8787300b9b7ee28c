"""Digests of the recordings of a few fixed runs: proof that a change left the physics alone.

    python benchmarks/recording_digest.py            # this checkout
    PYTHONPATH=/path/to/other/checkout python benchmarks/recording_digest.py

Drives each world in-process with the handout's formulas (the eyes steering, so the
sensors feed back into the motion) and prints one SHA-256 per run over every array of
its recording, bit for bit. A speed-up that is to leave the physics unchanged must
print the same lines as the code before it; run both and compare (``diff``).
The runs cover swimming (every geometry wet), land (no water), the hand-over from land
to water (geometries partly wet, some dry), a wall (contacts, the eyes seeing it) and
the bench (a fixed base, scripted sensors).
"""

from __future__ import annotations

import argparse
import hashlib
import math

import numpy as np

from grader.world.gait_mode import GaitModeRule
from grader.world.recording import SWIM, Recording
from grader.world.sensors import SensorScript
from grader.world.simulation import CONTROL_STEP, Simulation
from grader.world.worlds import get_world

ARRAYS = ("t", "commanded", "applied", "measured", "base_pos", "base_quat", "base_lin_vel",
          "base_ang_vel", "com_pos", "spine", "spine_up_z", "eyes", "gps", "mode",
          "wall_contacts")


def drive(sim: Simulation) -> Recording:
    """The handout's controller (swim and walk, the GPS rule, the eyes), in-process."""
    readings = sim.reset()
    rule, phase, target = GaitModeRule(), 0.0, np.zeros(10)
    while not sim.done:
        offset = readings.ds_right - readings.ds_left
        phase -= 1.4 * 2 * math.pi * CONTROL_STEP
        before = rule.mode
        mode = rule.update(readings.gps[2])
        if before != mode and mode == SWIM:
            target[6:] = phase - math.fmod(phase, 2 * math.pi)
        if mode == SWIM:
            for i in range(6):
                target[i] = (i / 5 + 1) / 2 * math.sin(2 * math.pi * i / 5 + phase) + offset
            target[6:] = phase - math.fmod(phase, 2 * math.pi)
        else:
            target[:6] = 0.6 * math.sin(phase) + offset
            target[6:] = [phase, phase + math.pi, phase + math.pi, phase]
        readings = sim.step(target)
    sim.close()
    return sim.recording


def runs() -> dict[str, Simulation]:
    slope = get_world("webots_world").with_start(x=-3.0, y=-1.5, z=-0.25 * -1.5 / 2.86 + 0.049)
    bench_script = SensorScript(eyes=lambda t: (0.7, 0.3 if t > 1.0 else 0.7),
                                gps=lambda t: (0.0, 0.0, -0.1 if t < 1.5 else 0.1))
    return {
        "swim_open_water 4 s": Simulation("swim_open_water", duration_s=4.0),
        "swim_wall 6 s": Simulation("swim_wall", duration_s=6.0),
        "walk_flat 3 s": Simulation("walk_flat", duration_s=3.0),
        "walk_wall 4 s": Simulation("walk_wall", duration_s=4.0),
        "webots_world slope to pool 10 s": Simulation(slope, duration_s=10.0,
                                                      hold_body="walking"),
        "bench 3 s": Simulation("bench", duration_s=3.0, sensor_script=bench_script),
    }


def digest(rec: Recording) -> str:
    h = hashlib.sha256()
    for name in ARRAYS:
        h.update(np.ascontiguousarray(getattr(rec, name)[: rec.n]).tobytes())
    return h.hexdigest()[:24]


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    for name, sim in runs().items():
        rec = drive(sim)
        print(f"{name:34s} {rec.n:5d} rows  {digest(rec)}")


if __name__ == "__main__":
    main()
