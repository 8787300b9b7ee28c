"""Conventions of the robot and its sensors that the handout and the grader rely on."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.world import robot_model as m
from grader.world.arena import ArenaSpec, Box
from grader.world.bullet import pb
from grader.world.simulation import Simulation
from grader.world.worlds import get_world


def _bench(**kw) -> Simulation:
    sim = Simulation("bench", duration_s=4.0, **kw)
    sim.reset()
    return sim


def test_model_matches_the_proto() -> None:
    assert m.total_mass() == pytest.approx(1.85, abs=0.01)
    assert m.body_length() == pytest.approx(0.82, abs=0.01)
    assert len(m.BODY_MOTORS) == 6 and len(m.LEG_MOTORS) == 4


def _leg_boxes(angle: float) -> tuple[Simulation, list[tuple[np.ndarray, tuple, tuple]]]:
    """On the bench, every leg held at ``angle``: (sim, [(hinge, aabb_min, aabb_max)])."""
    sim = _bench()
    for _ in range(40):  # two full turns at 20 rad/s take 0.63 s
        sim.step(np.array([0.0] * 6 + [angle] * 4))
    body = sim.robot
    boxes = []
    for leg in body.leg_links:
        hinge = np.array(pb.getLinkState(body.id, leg, computeForwardKinematics=1,
                                         physicsClientId=sim.client)[4])
        boxes.append((hinge, *pb.getAABB(body.id, leg, physicsClientId=sim.client)))
    return sim, boxes


@pytest.mark.parametrize("angle", [0.0, 2 * math.pi, -4 * math.pi])
def test_leg_at_zero_mod_two_pi_points_down_as_in_webots(angle: float) -> None:
    """Salamander.proto: a leg at angle 0 points its tibia down, the foot disc 0.043 m
    below the hinge (the robot stands on its legs at t = 0, its root 0.044 m up)."""
    sim, boxes = _leg_boxes(angle)
    for hinge, low, high in boxes:
        # (PyBullet's boxes are a few mm loose: its collision margins)
        assert hinge[2] - 0.055 < low[2] < hinge[2] - 0.040, "leg not down"
        assert low[0] > hinge[0] - 0.025 and high[0] < hinge[0] + 0.025
    sim.close()


def test_at_t0_the_robot_stands_on_its_legs_as_in_webots() -> None:
    """Legs held at 0 on flat land: the root stays near the proto's 0.044 m (the feet's
    lowest point is 0.0427 below the hinges; here 0.040, PyBullet's contact margins
    taking 3 mm). On its belly, the boxes' bottom 0.028 below the root, it would sit at
    0.028."""
    sim = Simulation("walk_flat", duration_s=1.0)
    sim.reset()
    for _ in range(30):
        sim.step(np.zeros(10))
    z = sim.recording.base_pos[: sim.recording.n, 2]
    sim.close()
    assert z.min() > 0.038
    assert z[-1] == pytest.approx(m.REST_HEIGHT, abs=0.005)


@pytest.mark.parametrize("angle", [-math.pi / 2, 1.5 * math.pi, -2.5 * math.pi])
def test_leg_at_minus_half_pi_points_backwards(angle: float) -> None:
    """salamander.c parks the legs at phase - fmod(phase, 2*pi) - pi/2: backward."""
    sim, boxes = _leg_boxes(angle)
    head = np.array(sim.recording.base_pos[sim.recording.n - 1])
    for hinge, low, _high in boxes:
        assert low[0] < hinge[0] - 0.03, "leg does not reach backwards"
        assert low[2] > hinge[2] - 0.02, "leg points down, not backwards"
        assert hinge[0] < head[0]
    sim.close()


def test_positive_body_angle_swings_the_tail_to_the_right() -> None:
    """Positive joint angles bend the tail toward -y (and the robot turns clockwise)."""
    sim = _bench()
    for _ in range(30):
        sim.step(np.array([0.3] * 6 + [0.0] * 4))
    tail = sim.recording.spine[sim.recording.n - 1, -1]
    assert tail[1] < -0.1
    sim.close()


def test_eyes_read_range_in_open_space_and_never_see_the_robot() -> None:
    sim = _bench()
    for targets in ([1.13] * 6, [-1.13] * 6):
        for _ in range(20):
            r = sim.step(np.array(targets + [0.0] * 4))
        assert (r.ds_left, r.ds_right) == (pytest.approx(0.7), pytest.approx(0.7))
    sim.close()


@pytest.mark.parametrize(("side", "eye"), [(+1, "ds_left"), (-1, "ds_right")])
def test_an_eye_reads_the_distance_to_a_wall_on_its_side(side: int, eye: str) -> None:
    # a wall perpendicular to the left (or right) eye's axis, 0.3 m from the eye
    yaw = side * math.pi / 4
    eye_pos = np.array([0.0, side * 0.02, 1.03])
    centre = eye_pos + 0.3 * np.array([math.cos(yaw), math.sin(yaw), 0.0])
    centre += 0.025 * np.array([math.cos(yaw), math.sin(yaw), 0.0])
    wall = Box(centre=tuple(centre), size=(0.05, 2.0, 1.0), yaw=yaw)
    spec = get_world("bench")
    world = type(spec)(spec.name, spec.description, ArenaSpec(parts=(*spec.arena.parts, wall)),
                       spec.start, spec.fluid, spec.fixed_base)
    sim = Simulation(world, duration_s=1.0)
    first = sim.reset()
    seen = getattr(first, eye)
    other = first.ds_right if eye == "ds_left" else first.ds_left
    # WbDistanceSensor.cpp's layout: the central ray meets the wall at 0.3, the five on
    # the 0.4 rad cone at 0.3 / cos(0.4); Gaussian weights (0.204 centre, 0.159 each)
    w0 = 1 / (1 + 5 * math.exp(-0.25))
    assert seen == pytest.approx(0.3 * (w0 + (1 - w0) / math.cos(0.4)), abs=1e-4)
    assert other == pytest.approx(0.7)
    sim.close()


def test_gps_gives_the_head_position() -> None:
    sim = Simulation("walk_flat", duration_s=0.1)
    r = sim.reset()
    assert r.gps == pytest.approx((0.0, 0.0, 0.044), abs=1e-6)
    sim.close()


def test_the_robot_floats() -> None:
    sim = Simulation("swim_open_water", duration_s=3.0)
    sim.reset()
    while not sim.done:
        r = sim.step(np.zeros(10))
    assert -0.03 < r.gps[2] < 0.0
    sim.close()


@pytest.mark.parametrize(("hold", "held_in_walk"), [("never", False), ("always", True),
                                                    ("walking", True)])
def test_hold_body_drives_the_body_straight_and_keeps_the_commands(hold: str,
                                                                   held_in_walk: bool) -> None:
    sim = Simulation("walk_flat", duration_s=1.0, hold_body=hold)
    sim.reset()
    while not sim.done:
        sim.step(np.array([0.5] * 6 + [0.0] * 4))
    rec = sim.recording
    assert np.all(rec.commanded[:, :6] == 0.5)
    if held_in_walk:
        assert np.all(rec.applied[:, :6] == 0.0)
        assert np.abs(rec.measured[:, :6]).max() < 0.01
    else:
        assert rec.measured[-1, :6] == pytest.approx([0.5] * 6, abs=0.05)
    sim.close()


def test_hold_body_while_walking_lets_the_body_swim() -> None:
    sim = Simulation("swim_open_water", duration_s=1.0, hold_body="walking")
    sim.reset()
    while not sim.done:
        sim.step(np.array([0.5] * 6 + [0.0] * 4))
    assert np.all(sim.recording.applied[:, :6] == 0.5)  # in swim mode from the start
    sim.close()


def test_hold_body_rejects_unknown_choices() -> None:
    with pytest.raises(ValueError, match="hold_body"):
        Simulation("walk_flat", duration_s=1.0, hold_body="sometimes")
