"""How the robot moved over a run: speed, distance, turning, modes, wall contacts.

From a :class:`~grader.world.recording.Recording` only (numpy, no physics). Conventions:

- Position is the whole robot's centre of mass (``com_pos``): it does not swing with the
  body wave the way the head does.
- Heading is the direction, seen from above, from the pelvis (spine body 5) to the head
  (spine body 0). It oscillates with the wave; the yaw rate is the slope of a
  least-squares line through the unwrapped heading, which the oscillation barely moves.
- The *starting heading* is the heading in the first recorded step, when the body is
  still straight.
- Speed and yaw rate are taken after a settling time (:data:`SETTLE_S`), so that the
  start-up transient (a robot settling onto the floor or the water) does not count;
  a run shorter than that uses all its steps.
- A metric that a run too short to measure cannot give is ``None``, never 0.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from grader.world.recording import SWIM, WALK, Recording

if TYPE_CHECKING:
    from grader.episode import Episode

#: seconds at the start of a run left out of speed and yaw rate
SETTLE_S = 1.0
HEAD, PELVIS = 0, 5


def headings(rec: Recording) -> np.ndarray:
    """Unwrapped heading (rad, anticlockwise from +x seen from above) at every step."""
    axis = rec.spine[:, HEAD, :2] - rec.spine[:, PELVIS, :2]
    return np.unwrap(np.arctan2(axis[:, 1], axis[:, 0]))


def _settled(rec: Recording) -> slice:
    """Rows after the settling time, or all rows if fewer than two would be left."""
    first = int(np.searchsorted(rec.t, SETTLE_S - 1e-9))
    if rec.n - first < 2:
        first = 0
    return slice(first, rec.n)


def forward_speed_bl_s(rec: Recording) -> float | None:
    """Mean speed of the centre of mass along the starting heading, body lengths/s.

    Negative when the robot goes backward. Over the settled part of the run.
    """
    if rec.n < 2 or rec.body_length_m <= 0:
        return None
    rows = _settled(rec)
    h0 = headings(rec)[0]
    ahead = np.array([math.cos(h0), math.sin(h0)])
    start, end = rows.start, rows.stop - 1
    elapsed = rec.t[end] - rec.t[start]
    if elapsed <= 0:
        return None
    moved = rec.com_pos[end, :2] - rec.com_pos[start, :2]
    return float(moved @ ahead / elapsed / rec.body_length_m)


def distance_m(rec: Recording) -> float | None:
    """Straight-line horizontal distance of the centre of mass, first step to last (m)."""
    if rec.n < 1:
        return None
    return float(np.hypot(*(rec.com_pos[-1, :2] - rec.com_pos[0, :2])))


def yaw_rate_deg_s(rec: Recording) -> float | None:
    """Mean turning rate, deg/s, positive anticlockwise seen from above (settled part)."""
    if rec.n < 2:
        return None
    rows = _settled(rec)
    t = rec.t[rows]
    if t[-1] - t[0] <= 0:
        return None
    slope = np.polyfit(t - t[0], headings(rec)[rows], 1)[0]
    return float(math.degrees(slope))


def final_position(rec: Recording) -> list[float] | None:
    """Centre of mass at the last step, [x, y, z] (m)."""
    if rec.n < 1:
        return None
    return [float(v) for v in rec.com_pos[-1]]


def mode_time_s(rec: Recording) -> dict[str, float]:
    """Simulated time spent in each mode by the sample's GPS rule (as the world recorded)."""
    step = rec.step_s
    return {
        "walk": float(np.sum(step[rec.mode[: rec.n] == WALK])),
        "swim": float(np.sum(step[rec.mode[: rec.n] == SWIM])),
    }


def wall_contacts(rec: Recording) -> int:
    """Number of control steps with any contact between the robot and a wall or obstacle."""
    return int(np.count_nonzero(rec.wall_contacts))


def _rounded(value: Any, digits: int = 6) -> Any:
    if isinstance(value, float):
        return round(value, digits)
    if isinstance(value, list):
        return [_rounded(v, digits) for v in value]
    if isinstance(value, dict):
        return {k: _rounded(v, digits) for k, v in value.items()}
    return value


def run_summary(episode: Episode, world_name: str) -> dict[str, Any]:
    """The summary of one run, as ``salamander-grader run --json`` writes it.

    Everything but ``wall_time_s`` and ``realtime_factor`` is the same for the same
    controller, scenario and seed.
    """
    rec = episode.recording
    sim_time = float(rec.duration_s)
    wall = float(episode.wall_time_s)
    summary = {
        "scenario": world_name,
        "sim_time_s": sim_time,
        "wall_time_s": wall,
        "realtime_factor": sim_time / wall if wall > 0 else None,
        "body_length_m": float(rec.body_length_m),
        "forward_speed_bl_s": forward_speed_bl_s(rec),
        "distance_m": distance_m(rec),
        "yaw_rate_deg_s": yaw_rate_deg_s(rec),
        "final_position": final_position(rec),
        "mode_time_s": mode_time_s(rec),
        "wall_contacts": wall_contacts(rec),
        "controller_status": episode.status,
        "controller_message": episode.message,
        #: the control steps the controller took (ms): [32] for the template
        "control_steps_ms": rec.control_steps_ms(),
        #: what the controller's API noticed (ignored NaN commands, missing devices)
        "controller_notes": list(episode.controller_notes),
    }
    return _rounded(summary)
