"""One run: a student's controller file driving the salamander in one world.

The glue between the physics (:mod:`grader.world`) and the controller's process
(:mod:`grader.sandbox.process`): this process owns the simulation and the recording;
the controller only ever sees sensor readings and sends motor targets.

When the controller ends early (an exception, a timeout, an exit, an invalid command),
the episode ends there: the world is not run on with the last targets, so the recording
is shorter and holds exactly what the controller drove, and the run's status says it did
not reach the end. The recording up to the ending is always kept.

A step that lasts past the end of the run (``robot.step(-1)`` is 2**32 - 1 ms, as Webots
reads it) is a controller waiting: in Webots the world goes on meanwhile with the last
commands. So it does here, to the end of the run, a row every :data:`HOLD_STEP_MS`: an
``ok`` run's recording always covers the scenario, whatever the controller asked for.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from grader.sandbox.limits import Limits
from grader.sandbox.placement import SharedCore
from grader.sandbox.process import Command, ControllerProcess, Ending, Status
from grader.world.recording import Recording

#: the rows of the rest of a run that a step past its end leaves to the world: the
#: template's control step (the recording's own), in basic time steps
HOLD_STEP_MS = 32


class TargetTransform(Protocol):
    """The grader's seam between what a controller sends and what the world applies.

    Given the targets the controller sent for this step and the readings it was given
    before sending them (None before the first step), the targets to apply instead.
    Grading uses it to run an experiment (grader.experiment: one term of the student's
    commands replaced); the physics knows nothing of it, and a normal run has none.
    """

    def __call__(self, targets: np.ndarray, readings: Any) -> np.ndarray: ...


class SimulationLike(Protocol):
    """What an episode needs of a simulation (``grader.world.simulation.Simulation``)."""

    recording: Recording
    motor_limits: list[tuple[float, float]]
    #: each motor's maxVelocity (rad/s), told to the controller in HELLO
    max_velocities: list[float]

    @property
    def done(self) -> bool: ...

    @property
    def physics_steps_left(self) -> int: ...

    def reset(self) -> Any: ...

    def step(self, targets: np.ndarray, physics_steps: int = ...,
             velocities: Sequence[float] | None = None,
             sample_offsets: Sequence[int] = ...) -> Any: ...

    def close(self) -> None: ...


@dataclass
class Episode:
    """What a run leaves: the trimmed recording and how the controller behaved."""

    recording: Recording
    status: Status
    message: str
    world: str
    duration_s: float
    seed: int
    traceback: str = ""
    log: str = ""
    #: what of the sandbox did not hold in this run (see ControllerProcess.confinement_notes)
    confinement: list[str] = field(default_factory=list)
    #: simulated time reached (s)
    sim_time_s: float = 0.0
    #: whole episode, simulation included (s)
    wall_time_s: float = 0.0
    #: time spent waiting for the controller (s)
    controller_wall_s: float = 0.0
    #: CPU time of the controller's process (s)
    cpu_time_s: float = 0.0
    limits: Limits = field(default_factory=Limits)
    #: path of the GIF written when ``replay`` was given, else None
    replay_path: str | None = None
    #: what the controller's API noticed and told (ignored NaN commands, missing devices)
    controller_notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def _hold_to_end(sim: SimulationLike, command: Command,
                 last: Any) -> tuple[str, float | None]:
    """Run the rest of the run with ``command``'s targets held: what to tell of it, and
    the time it ended (None: nothing was left to run)."""
    hold = Command(command.targets, command.velocities, HOLD_STEP_MS).physics_steps
    targets = np.asarray(command.targets, dtype=float)
    asked_at = float(last.time) if last is not None else 0.0
    held = 0
    while sim.physics_steps_left >= hold:
        last = sim.step(targets, hold, command.velocities)
        held += 1
    if not held:  # less than a row was left: the usual end of a run
        return "", None
    return (f"its robot.step({command.duration_ms}) at t = {asked_at:.3f} s lasts past the "
            f"end, so the world went on with its last commands (as in Webots, where the "
            f"controller waits meanwhile)", float(last.time))


def run_episode(
    controller_path: str | Path,
    world: str,
    duration_s: float,
    *,
    sensor_script: Any = None,
    limits: Limits | None = None,
    replay: Any = None,
    gui: bool = False,
    seed: int = 0,
    hold_body: str = "never",
    live_output: Any = None,
    transform: TargetTransform | None = None,
) -> Episode:
    """Run ``controller_path`` in ``world`` for ``duration_s`` simulated seconds.

    ``hold_body`` ("never", "walking", "always") is passed to the simulation: its fixture
    holds the six body joints straight then, whatever the controller sends.
    ``transform``: the grader's change to the targets sent (see :class:`TargetTransform`).
    """
    from grader.world.simulation import Simulation

    def make() -> SimulationLike:
        return Simulation(world, duration_s=duration_s, seed=seed,
                          sensor_script=sensor_script, replay=replay, gui=gui,
                          hold_body=hold_body)

    return run_in_simulation(controller_path, make, world=world, duration_s=duration_s,
                             limits=limits, seed=seed, live_output=live_output,
                             transform=transform)


def run_in_simulation(
    controller_path: str | Path,
    make_simulation: Callable[[], SimulationLike],
    *,
    world: str,
    duration_s: float,
    limits: Limits | None = None,
    seed: int = 0,
    live_output: Any = None,
    transform: TargetTransform | None = None,
) -> Episode:
    """The episode loop, for any simulation with :class:`SimulationLike`'s interface."""
    if limits is None:
        limits = Limits()
    started = time.perf_counter()
    sim = make_simulation()
    controller = ControllerProcess(controller_path, limits=limits,
                                   motor_limits=sim.motor_limits, seed=seed,
                                   run_duration_s=duration_s, live_output=live_output,
                                   max_velocities=sim.max_velocities)
    targets = np.zeros(len(sim.motor_limits))
    ending: Ending
    with SharedCore() as core:
        try:
            # The child's interpreter starts (on another core, if there is one) while
            # the world is built; once it is up, the two share one core, since from
            # then on they take turns (see sandbox.placement).
            controller.start()
            sim.reset()
            readings = None
            while True:
                if sim.done:
                    ending = controller.finish()
                    break
                reply = controller.request()
                core.pair(controller.pid)
                if isinstance(reply, Ending):
                    ending = reply
                    break
                assert isinstance(reply, Command)
                if reply.physics_steps > sim.physics_steps_left:
                    # the run ends within this step: the controller waits past the end,
                    # and the world goes on with these commands (whole 32 ms rows; a
                    # last part shorter than that is not taken, as at 32 ms it never is)
                    ending = controller.finish(*_hold_to_end(sim, reply, readings))
                    break
                targets[:] = (reply.targets if transform is None
                              else transform(np.asarray(reply.targets, float), readings))
                # one row per step the controller took, however long (any multiple of 4 ms)
                readings = sim.step(targets, reply.physics_steps, reply.velocities,
                                    reply.sample_offsets)
                controller.send_readings(readings.time, readings.ds_left,
                                         readings.ds_right, readings.gps,
                                         readings.gps_velocity)
        finally:
            controller.close()
            sim.close()
    recording = sim.recording.trimmed()
    return Episode(
        recording=recording,
        status=ending.status,
        message=ending.message,
        traceback=ending.traceback,
        log=controller.log_text,
        confinement=controller.confinement_notes(),
        world=world,
        duration_s=duration_s,
        seed=seed,
        sim_time_s=recording.duration_s,
        wall_time_s=time.perf_counter() - started,
        controller_wall_s=controller.controller_wall_s,
        cpu_time_s=controller.cpu_time_s,
        limits=limits,
        replay_path=(str(getattr(sim, "replay_path", None))
                     if getattr(sim, "replay_path", None) else None),
        controller_notes=controller.notes,
    )
