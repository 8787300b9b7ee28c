"""Run-summary metrics on synthetic recordings with known motion."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from grader.analysis import locomotion as loco
from grader.world.recording import SWIM, WALK, Recording

BL = 0.8
DT = 0.032


def synthetic(duration_s: float, com_xy, heading, *, mode=None, contacts=None) -> Recording:
    """A recording whose centre of mass and heading follow the given functions of t."""
    n = round(duration_s / DT)
    rec = Recording(capacity=n, body_length_m=BL)
    t = DT * np.arange(1, n + 1)
    rec.t[:] = t
    xy = np.array([com_xy(ti) for ti in t])
    h = np.array([heading(ti) for ti in t])
    axis = np.stack([np.cos(h), np.sin(h)], axis=1)
    rec.com_pos[:, :2] = xy
    rec.com_pos[:, 2] = 0.02
    rec.spine[:, loco.HEAD, :2] = xy + 0.4 * axis
    rec.spine[:, loco.PELVIS, :2] = xy - 0.1 * axis
    if mode is not None:
        rec.mode[:] = [mode(ti) for ti in t]
    if contacts is not None:
        rec.wall_contacts[:] = [contacts(ti) for ti in t]
    rec.n = n
    return rec


def wave(t: float) -> float:
    """The heading's swing with a 1.4 Hz body wave."""
    return 0.3 * math.sin(2 * math.pi * 1.4 * t)


def starting_wave(t: float) -> float:
    """The same swing growing in over half a second: the body starts straight."""
    return wave(t) * min(1.0, t / 0.5)


def test_forward_speed_in_body_lengths_along_the_starting_heading():
    rec = synthetic(10, lambda t: (0.2 * t, 0.0), starting_wave)
    assert loco.forward_speed_bl_s(rec) == pytest.approx(0.2 / BL, rel=1e-3)


def test_backward_motion_gives_a_negative_speed():
    rec = synthetic(10, lambda t: (-0.1 * t, 0.0), lambda t: 0.0)
    assert loco.forward_speed_bl_s(rec) == pytest.approx(-0.1 / BL, rel=1e-6)


def test_speed_is_along_the_starting_heading_not_along_x():
    facing_y = math.pi / 2
    sideways = synthetic(10, lambda t: (0.2 * t, 0.0), lambda t: facing_y)
    ahead = synthetic(10, lambda t: (0.0, 0.2 * t), lambda t: facing_y)
    assert loco.forward_speed_bl_s(sideways) == pytest.approx(0.0, abs=1e-9)
    assert loco.forward_speed_bl_s(ahead) == pytest.approx(0.2 / BL, rel=1e-6)


def test_the_settling_second_is_left_out_of_the_speed():
    # a 0.5 m lurch during the first half second, then 0.1 m/s
    rec = synthetic(10, lambda t: (0.5 * min(t, 0.5) / 0.5 + 0.1 * t, 0.0), lambda t: 0.0)
    assert loco.forward_speed_bl_s(rec) == pytest.approx(0.1 / BL, rel=1e-6)


@pytest.mark.parametrize("rate_deg_s", [30.0, -30.0, 70.0])
def test_yaw_rate_sign_and_size_despite_the_wave(rate_deg_s):
    # 70 deg/s for 10 s turns through 700 deg: the heading must be unwrapped
    rate = math.radians(rate_deg_s)
    rec = synthetic(10, lambda t: (0.0, 0.0), lambda t: rate * t + wave(t))
    assert loco.yaw_rate_deg_s(rec) == pytest.approx(rate_deg_s, abs=0.5)


def test_distance_and_final_position_use_the_centre_of_mass():
    rec = synthetic(156 * DT, lambda t: (0.3 * t, 0.4 * t), wave)
    assert loco.distance_m(rec) == pytest.approx(0.5 * 155 * DT, rel=1e-6)
    assert loco.final_position(rec) == pytest.approx([0.3 * 156 * DT, 0.4 * 156 * DT, 0.02])


def test_mode_time_and_wall_contact_steps():
    rec = synthetic(4, lambda t: (0.0, 0.0), lambda t: 0.0,
                    mode=lambda t: WALK if t < 1.0 else SWIM,
                    contacts=lambda t: 3 if 2.0 <= t < 2.5 else 0)
    times = loco.mode_time_s(rec)
    assert times["walk"] == pytest.approx(31 * DT)
    assert times["swim"] == pytest.approx((125 - 31) * DT)
    assert loco.wall_contacts(rec) == 16


def test_an_empty_recording_gives_none_not_zero():
    rec = Recording(capacity=0, body_length_m=BL)
    assert loco.forward_speed_bl_s(rec) is None
    assert loco.yaw_rate_deg_s(rec) is None
    assert loco.distance_m(rec) is None
    assert loco.final_position(rec) is None
    assert loco.wall_contacts(rec) == 0


def test_run_summary_has_exactly_the_documented_keys():
    rec = synthetic(3, lambda t: (0.1 * t, 0.0), lambda t: 0.0)
    episode = SimpleNamespace(recording=rec, wall_time_s=0.5, status="ok", message="fine",
                              controller_notes=[])
    summary = loco.run_summary(episode, "swim_open_water")
    assert set(summary) == {
        "scenario", "sim_time_s", "wall_time_s", "realtime_factor", "body_length_m",
        "forward_speed_bl_s", "distance_m", "yaw_rate_deg_s", "final_position",
        "mode_time_s", "wall_contacts", "controller_status", "controller_message",
        "control_steps_ms", "controller_notes",
    }
    assert summary["scenario"] == "swim_open_water"
    assert summary["realtime_factor"] == pytest.approx(rec.duration_s / 0.5, rel=1e-5)
    assert summary["controller_status"] == "ok"
