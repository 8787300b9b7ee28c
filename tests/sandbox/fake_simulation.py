"""A stand-in for ``grader.world.simulation.Simulation`` where the world does not matter.

It records what it was sent and answers with readings that are simple functions of
time, so the protocol and the process manager are tested without physics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grader.world.recording import N_MOTORS, Recording

BODY_LIMIT = 1.13446
MOTOR_LIMITS = [(-BODY_LIMIT, BODY_LIMIT)] * 6 + [(0.0, 0.0)] * 4


@dataclass(frozen=True)
class Readings:
    time: float
    ds_left: float
    ds_right: float
    gps: tuple[float, float, float]
    gps_velocity: tuple[float, float, float]


def readings_at(t: float) -> Readings:
    """What the fake sensors read at simulated time ``t``."""
    return Readings(t, 0.7 - t / 100.0, 0.7 - t / 200.0, (t, 2.0 * t, -0.1), (1.0, 2.0, 0.0))


class FakeSimulation:
    """Time in 4 ms basic steps, as the real one; a row per control step."""

    physics_step_ms = 4

    def __init__(self, duration_s: float) -> None:
        self.n_physics_steps = int(duration_s * 1000 / self.physics_step_ms + 1e-9)
        self.recording = Recording(capacity=self.n_physics_steps)
        self.motor_limits = list(MOTOR_LIMITS)
        self.max_velocities = [10.0] * 6 + [20.0] * 4
        #: (physics steps, velocities) of every step, as the episode passed them
        self.steps: list[tuple[int, tuple[float, ...]]] = []
        self.closed = False
        self._k = 0
        self._physics_k = 0

    @property
    def done(self) -> bool:
        return self._physics_k >= self.n_physics_steps

    @property
    def physics_steps_left(self) -> int:
        return self.n_physics_steps - self._physics_k

    def reset(self) -> Readings:
        self._k = 0
        self._physics_k = 0
        self.recording = Recording(capacity=self.n_physics_steps, world="fake")
        return readings_at(0.0)

    def step(self, targets: np.ndarray, physics_steps: int = 8,
             velocities: tuple[float, ...] | None = None,
             sample_offsets: tuple[int, ...] = (0, 0, 0)) -> Readings:
        assert not self.done
        assert targets.shape == (N_MOTORS,)
        assert 1 <= physics_steps <= self.physics_steps_left
        self.steps.append((physics_steps, tuple(velocities) if velocities is not None else ()))
        k = self._k
        self._physics_k += physics_steps
        t = self._physics_k * self.physics_step_ms / 1000.0
        r = readings_at(t)
        rec = self.recording
        rec.t[k] = t
        rec.commanded[k] = targets
        rec.gps[k] = r.gps
        rec.eyes[k] = (r.ds_left, r.ds_right)
        rec.n = k + 1
        self._k += 1
        if any(sample_offsets):  # each sensor as it read that many basic steps earlier
            dt = self.physics_step_ms / 1000.0
            left, right, gps = (readings_at(t - n * dt) for n in sample_offsets)
            r = Readings(t, left.ds_left, right.ds_right, gps.gps, gps.gps_velocity)
        return r

    def close(self) -> None:
        self.closed = True
