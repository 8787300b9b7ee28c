"""What a run leaves behind: one row per control step the controller took, in arrays.

The recording is the only thing that crosses from the physics to the grading side.
It is plain numpy (picklable, savable with :meth:`Recording.save`), so analysis and
tasks never touch PyBullet.

Timing convention, matching Webots: at control step ``k`` the controller's targets
``commanded[k]`` are applied for as long as its ``robot.step`` lasted (32 ms for the
template; any multiple of Webots' 4 ms basic time step); at the end of that step the
world is measured (``measured``, ``base_*``, ``spine``, ...) and the sensors are read
(``eyes``, ``gps``), and those readings are what the controller sees when it computes
``commanded[k + 1]``. ``t[k]`` is the simulated time at the end of step ``k``: every
analysis works from these time stamps (:attr:`Recording.step_s` is each row's length),
never from a row count times 32 ms, so a controller stepping 16 ms, or mixing 32 and 64,
is measured on what it did.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from grader.analysis.median import median
from grader.world import robot_model

#: Order of the 10 motors in every (N, 10) array: target_angle[0..9] of the handout.
MOTOR_NAMES: tuple[str, ...] = robot_model.MOTORS
N_BODY = 6
N_LEGS = 4
N_MOTORS = N_BODY + N_LEGS
#: Number of rigid bodies along the spine (head, thorax, seg1-3, pelvis, seg4-6).
N_SPINE = 9

WALK = 0
SWIM = 1
MODE_NAMES = {WALK: "walk", SWIM: "swim"}


@dataclass
class Recording:
    """Per-control-step record of one run. Arrays hold ``capacity`` rows; ``n`` are filled."""

    capacity: int
    #: the template's control step (nominal; the real ones are in ``t``, see ``step_s``)
    control_step_s: float = 0.032
    world: str = ""
    seed: int = 0
    water_level: float = 0.0
    body_length_m: float = 0.0
    n: int = 0
    t: np.ndarray = field(init=False)
    #: targets the controller sent for this step, as received (after validation); for a
    #: motor in velocity control (``setPosition(inf)``), which has no target, the angle
    #: it reached at the end of the step (see ``velocity_control``)
    commanded: np.ndarray = field(init=False)
    #: True where a motor was in velocity control during the step
    velocity_control: np.ndarray = field(init=False)
    #: targets after clamping to the motor limits (what the motors were driven to)
    applied: np.ndarray = field(init=False)
    #: joint angles measured at the end of the step
    measured: np.ndarray = field(init=False)
    #: head (root link frame) position, orientation (x, y, z, w), velocities, world frame
    base_pos: np.ndarray = field(init=False)
    base_quat: np.ndarray = field(init=False)
    base_lin_vel: np.ndarray = field(init=False)
    base_ang_vel: np.ndarray = field(init=False)
    #: whole-robot centre of mass
    com_pos: np.ndarray = field(init=False)
    #: world position of each of the 9 spine body frames (head first)
    spine: np.ndarray = field(init=False)
    #: world z of each spine body's up axis (1 upright, < 0 upside down)
    spine_up_z: np.ndarray = field(init=False)
    #: readings given to the controller after this step: ds_left, ds_right (m)
    eyes: np.ndarray = field(init=False)
    #: GPS reading (world position of the head; z is the elevation)
    gps: np.ndarray = field(init=False)
    #: locomotion mode by the sample's GPS rule with hysteresis (WALK=0, SWIM=1)
    mode: np.ndarray = field(init=False)
    #: number of contact points between the robot and any wall or obstacle
    wall_contacts: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        c = self.capacity
        self.t = np.zeros(c)
        self.commanded = np.zeros((c, N_MOTORS))
        self.velocity_control = np.zeros((c, N_MOTORS), dtype=bool)
        self.applied = np.zeros((c, N_MOTORS))
        self.measured = np.zeros((c, N_MOTORS))
        self.base_pos = np.zeros((c, 3))
        self.base_quat = np.zeros((c, 4))
        self.base_lin_vel = np.zeros((c, 3))
        self.base_ang_vel = np.zeros((c, 3))
        self.com_pos = np.zeros((c, 3))
        self.spine = np.zeros((c, N_SPINE, 3))
        self.spine_up_z = np.zeros((c, N_SPINE))
        self.eyes = np.zeros((c, 2))
        self.gps = np.zeros((c, 3))
        self.mode = np.zeros(c, dtype=np.int8)
        self.wall_contacts = np.zeros(c, dtype=np.int32)

    # -- access -------------------------------------------------------------------------
    _ARRAYS = (
        "t",
        "commanded",
        "velocity_control",
        "applied",
        "measured",
        "base_pos",
        "base_quat",
        "base_lin_vel",
        "base_ang_vel",
        "com_pos",
        "spine",
        "spine_up_z",
        "eyes",
        "gps",
        "mode",
        "wall_contacts",
    )

    def grow(self, capacity: int) -> None:
        """Make room for ``capacity`` rows, keeping the filled ones (a controller that
        steps faster than the 32 ms the arrays were sized for)."""
        if capacity <= self.capacity:
            return
        for name in self._ARRAYS:
            old = getattr(self, name)
            new = np.zeros((capacity, *old.shape[1:]), dtype=old.dtype)
            new[: self.n] = old[: self.n]
            setattr(self, name, new)
        self.capacity = capacity

    def trimmed(self) -> Recording:
        """A copy holding only the ``n`` filled rows (what analysis should use)."""
        out = Recording.__new__(Recording)
        for f in fields(self):
            if f.name not in self._ARRAYS:
                setattr(out, f.name, getattr(self, f.name))
        for name in self._ARRAYS:
            setattr(out, name, getattr(self, name)[: self.n].copy())
        out.capacity = self.n
        return out

    @property
    def duration_s(self) -> float:
        return float(self.t[self.n - 1]) if self.n else 0.0

    @property
    def step_s(self) -> np.ndarray:
        """How long each of the ``n`` rows' control step lasted (s): the time stamps'
        differences, the first from 0."""
        t = self.t[: self.n]
        return np.diff(t, prepend=0.0)

    @property
    def typical_step_s(self) -> float:
        """The median control step (s); the template's 32 ms for an empty recording."""
        return median(self.step_s) if self.n else 0.032

    def rows_spanning(self, seconds: float) -> int:
        """How many rows of :attr:`typical_step_s` make ``seconds`` (at least 1): for a
        rule written in rows of the template's 32 ms, the same time at any step."""
        return max(1, round(seconds / self.typical_step_s))

    def control_steps_ms(self) -> list[int]:
        """The distinct control steps the controller took, in whole ms, shortest first."""
        return sorted({round(float(v) * 1000.0) for v in self.step_s})

    def save(self, path: str | Path) -> None:
        """Write to a compressed ``.npz`` (used for replays and debugging)."""
        meta = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in self._ARRAYS}
        arrays = {name: getattr(self, name)[: self.n] for name in self._ARRAYS}
        np.savez_compressed(path, **arrays, **{f"meta_{k}": np.asarray(v) for k, v in meta.items()})

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        data = np.load(path)
        n = int(data["meta_n"])
        rec = cls(capacity=n)
        for f in fields(rec):
            if f.name not in cls._ARRAYS and f"meta_{f.name}" in data:
                value = data[f"meta_{f.name}"].item()
                setattr(rec, f.name, value)
        for name in cls._ARRAYS:
            if name in data:  # (a file from before an array existed keeps its zeros)
                getattr(rec, name)[:n] = data[name]
        rec.capacity = n
        return rec
