"""Benchmark: the stand-in ``controller`` module's own cost per control step.

What the child spends in the API on each step of the handout's loop (ten
``setPosition`` calls within the limits, three sensor reads, one ``robot.step``),
without the pipe: the module runs over a link that answers every step at once. This
is the path a check of the targets (the joint limits, NaN) must not slow down.

``--api DIR`` runs the ``controller.py``, ``_grader_link.py`` and ``_grader_protocol.py``
found in DIR instead of this checkout's (to time another version side by side, e.g. one
written out with ``git show``). Prints microseconds per step.
Run: ``python benchmarks/bench_api_step_path.py [--steps N] [--api DIR]``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1] / "grader" / "sandbox" / "webots"
BODY_LIMIT = 1.13446


class InstantLink:
    """A ``_grader_link.Link`` that answers a step at once (no pipe, no world)."""

    def __init__(self, proto) -> None:
        self.over = False
        self.basic_time_step_ms = float(proto.BASIC_TIME_STEP_MS)
        self.seed = 0
        self.min_positions = (-BODY_LIMIT,) * 6 + (0.0,) * 4
        self.max_positions = (BODY_LIMIT,) * 6 + (0.0,) * 4
        self.max_velocities = (10.0,) * 6 + (20.0,) * 4
        self._ms = 0

    def step(self, duration_ms, targets, velocities, offsets=(0, 0, 0)):
        self._ms += -(-duration_ms // 4) * 4
        t = self._ms / 1000.0
        return (t, 0.7, 0.7, t, 0.0, -0.1, 1.0, 0.0, 0.0)

    def send_text(self, tag, text) -> None:
        pass


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--api", type=Path, default=HERE,
                        help="folder holding the controller module to time")
    args = parser.parse_args()
    sys.path.insert(0, str(args.api))
    import _grader_link
    import _grader_protocol

    _grader_link.current = InstantLink(_grader_protocol)
    import controller

    robot = controller.Robot()
    motors = [robot.getDevice(n) for n in _grader_protocol.MOTOR_NAMES]
    eyes = robot.getDevice("ds_left"), robot.getDevice("ds_right")
    gps = robot.getDevice("gps")
    for device in (*eyes, gps):
        device.enable(32)
    targets = [0.5 * math.sin(2 * math.pi * i / 5) for i in range(10)]
    started = time.perf_counter()
    for _ in range(args.steps):
        robot.step(32)
        eyes[0].getValue()
        eyes[1].getValue()
        gps.getValues()
        for motor, target in zip(motors, targets, strict=True):
            motor.setPosition(target)
    elapsed = time.perf_counter() - started
    print(f"{elapsed / args.steps * 1e6:.3f} us per step ({args.steps} steps, API in "
          f"{args.api})")


if __name__ == "__main__":
    main()
