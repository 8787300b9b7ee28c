"""Digests of the recordings of a few fixed runs: proof that a change left the physics alone.

    python benchmarks/recording_digest.py            # this checkout
    PYTHONPATH=/path/to/other/checkout python benchmarks/recording_digest.py
    python benchmarks/recording_digest.py --save DIR  # also keep the recordings
    python benchmarks/recording_digest.py --compare DIR_A DIR_B
    python benchmarks/recording_digest.py --nudge --save DIR  # the yardstick, see below

Drives each world in-process with the handout's formulas (the eyes steering, so the
sensors feed back into the motion) and prints one SHA-256 per run over every array of
its recording, bit for bit. A speed-up that is to leave the physics unchanged must
print the same lines as the code before it; run both and compare (``diff``).
A change that is to leave the physics unchanged up to floating-point rounding (the same
formulas evaluated in another order) prints other digests; ``--save`` on both checkouts
and ``--compare`` then print, per run and array, the largest difference against the
largest value, which must stay at rounding's scale. Where the motion is sensitive (the
shore, contacts under way) rounding grows: ``--nudge`` moves every start by one ulp of a metre
along x (2.2e-16 m), and the same checkout's recordings with and without it show how far
a difference in the last bit carries in each run; a change that only rounds differently
stays within that.
The runs cover swimming (every geometry wet), land (no water), the hand-over from land
to water (geometries partly wet, some dry), a wall (contacts, the eyes seeing it) and
the bench (a fixed base, scripted sensors).
"""

from __future__ import annotations

import argparse
import hashlib
import math
from pathlib import Path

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
    slope = get_world("webots_world").with_start(x=-3.0, y=-1.5, z=-0.25 * -1.5 / 2.86 + 0.049,
                                                 pitch=math.atan(0.25 / 2.86))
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


def _file(folder: Path, name: str) -> Path:
    return folder / (name.replace(" ", "_") + ".npz")


def compare(a: Path, b: Path) -> None:
    """Per run, the largest difference of each array of B's recording from A's, and the
    largest magnitude in A's (so that the difference reads against its scale)."""
    for name in runs():
        ra, rb = Recording.load(_file(a, name)), Recording.load(_file(b, name))
        worst = []
        for array in ARRAYS:
            xa = getattr(ra, array)[: ra.n].astype(float)
            xb = getattr(rb, array)[: rb.n].astype(float)
            if xa.shape != xb.shape:
                worst.append(f"{array}: {xa.shape} against {xb.shape}")
                continue
            diff = float(np.max(np.abs(xa - xb))) if xa.size else 0.0
            if diff:
                worst.append(f"{array} {diff:.1e} of {float(np.max(np.abs(xa))):.2g}")
        print(f"{name:34s} " + ("identical" if not worst else "; ".join(worst)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--save", type=Path, help="also write each run's recording here")
    parser.add_argument("--nudge", action="store_true",
                        help="start every run one ulp of a metre further along x")
    parser.add_argument("--compare", type=Path, nargs=2, metavar=("DIR_A", "DIR_B"),
                        help="compare the recordings two --save runs wrote")
    args = parser.parse_args()
    if args.compare:
        compare(*args.compare)
        return
    for name, sim in runs().items():
        if args.nudge:
            x = sim.spec.start[0]
            sim.spec = sim.spec.with_start(x=x + math.ulp(max(abs(x), 1.0)))
        rec = drive(sim)
        print(f"{name:34s} {rec.n:5d} rows  {digest(rec)}")
        if args.save:
            args.save.mkdir(parents=True, exist_ok=True)
            rec.save(_file(args.save, name))


if __name__ == "__main__":
    main()
