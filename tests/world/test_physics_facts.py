"""The world's physics facts, driven by the handout's formulas (issue 2).

Each test states one fact a correct controller depends on; if one of these fails,
every score built on the world is suspect.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.analysis.locomotion import forward_speed_bl_s, yaw_rate_deg_s
from grader.tasks.amphibious_course import SHORE_ELEVATION
from grader.world import robot_model as m
from grader.world.recording import SWIM
from grader.world.worlds import get_world
from tests.world.handout_driver import Gait, drive
from tests.world.webots_sample import drive_sample

SWIM_S = 8.0


def test_the_handouts_wave_swims_at_least_0_2_body_lengths_per_second(swim) -> None:
    """In this world, whose water follows Webots' fluid code line by line, with
    Webots' servo (the 0.3 issue 2 asked for was the wrong expectation: see below)."""
    assert forward_speed_bl_s(swim) >= 0.2


def test_the_webots_samples_controller_swims_at_least_0_3_body_lengths_per_second() -> None:
    """The sample's own controller (salamander.c: 2*pi/6 wave, (i+5)/10 envelope, legs
    parked) swims faster than the handout's wave, as in the sample's world."""
    rec = drive_sample("swim_open_water", SWIM_S)
    assert np.all(rec.mode[1:] == SWIM)
    assert forward_speed_bl_s(rec) >= 0.3


@pytest.fixture(scope="module")
def swim() -> object:
    return drive("swim_open_water", SWIM_S)


def test_swims_forward_afloat_and_in_swim_mode(swim) -> None:
    assert forward_speed_bl_s(swim) >= 0.18
    # afloat: the head never sinks more than a few centimetres, never leaves the water
    assert swim.gps[:, 2].min() > -0.06
    assert np.all(swim.mode == SWIM), "the GPS rule left swim mode in open water"


def test_reversed_wave_swims_backward() -> None:
    rec = drive("swim_open_water", SWIM_S, Gait(direction=+1))
    assert forward_speed_bl_s(rec) < -0.1


def test_swimming_speed_rises_with_frequency(swim) -> None:
    slow = forward_speed_bl_s(drive("swim_open_water", SWIM_S, Gait(frequency=1.0)))
    fast = forward_speed_bl_s(drive("swim_open_water", SWIM_S, Gait(frequency=1.8)))
    assert slow < forward_speed_bl_s(swim) < fast


@pytest.mark.parametrize(("offset", "sign"), [(0.1, -1), (-0.1, +1)])
def test_spine_offset_turns_the_robot(offset: float, sign: int) -> None:
    """Positive offset turns clockwise seen from above (negative yaw rate), as in Webots."""
    rate = yaw_rate_deg_s(drive("swim_open_water", SWIM_S, Gait(spine_offset=offset)))
    assert sign * rate > 8.0


def test_no_offset_keeps_it_straight(swim) -> None:
    assert abs(yaw_rate_deg_s(swim)) < 5.0


def test_eyes_turn_it_away_from_the_wall_in_water() -> None:
    avoiding = drive("swim_wall", 12.0, Gait(spine_offset=None))
    assert avoiding.wall_contacts.sum() == 0
    assert yaw_rate_deg_s(avoiding) > 0  # the wall is ahead-right: it turns left
    blind = drive("swim_wall", 12.0, Gait(spine_offset=0.0))
    assert blind.wall_contacts.sum() > 0


def test_the_webots_samples_eyes_turn_it_away_from_the_wall_on_land() -> None:
    """The sample's controller (S-shaped walking body) avoids the wall with its eyes,
    which on land also see the floor (0.552 m each in open space); blind, it walks into
    it. (The handout's C-shaped walking body crabs to the left, parallel to this wall,
    so it misses it blind too: the sample's walk is the one that shows the eyes.)"""
    avoiding = drive_sample("walk_wall", 25.0)
    assert avoiding.wall_contacts.sum() == 0
    blind = drive_sample("walk_wall", 25.0, eyes=False)
    assert blind.wall_contacts.sum() > 0


def test_legs_walk_no_faster_than_they_roll() -> None:
    """Walking on the legs alone (body straight), the robot moves at most as fast as a
    wheel of the stance's radius (the hinges 0.044 m above the floor) turning at the
    phase's rate, 2*pi*1.4 rad/s * 0.044 m = 0.47 BL/s, and at least half that
    (0.24 BL/s, the legs following Webots' servo exactly)."""
    walk = drive("walk_flat", 10.0, Gait(mode="walk"), hold_body="always")
    rolling = 2 * math.pi * 1.4 * m.REST_HEIGHT / m.body_length()
    assert 0.5 * rolling < forward_speed_bl_s(walk) <= rolling


def test_legs_turning_backward_walk_forward() -> None:
    """Leg targets decreasing in time (the phase decreases) move the robot forward."""
    forward = drive("walk_flat", 6.0, Gait(mode="walk", walk_body=False))
    backward = drive("walk_flat", 6.0, Gait(mode="walk", walk_body=False, direction=+1))
    assert forward_speed_bl_s(forward) > 0.05
    assert forward_speed_bl_s(backward) < -0.05


def test_walks_forward_upright_with_the_handout_gait() -> None:
    """The handout's C-shaped walking body on flat land: 0.74 BL/s (0.70-0.76 under
    nudges of 1e-12 to 1e-6 rad). Graded world runs hold the body straight on land
    (Simulation's ``hold_body``)."""
    rec = drive("walk_flat", 10.0, Gait(mode="walk"))
    assert forward_speed_bl_s(rec) >= 0.1
    assert rec.spine_up_z.min() > 0.7


def test_same_input_gives_identical_recordings() -> None:
    a = drive("swim_wall", 3.0, Gait(spine_offset=None))
    b = drive("swim_wall", 3.0, Gait(spine_offset=None))
    for name in ("commanded", "measured", "base_pos", "base_quat", "com_pos", "eyes", "gps"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_a_client_used_before_gives_the_recording_of_a_fresh_one() -> None:
    """Runs reuse a process's PyBullet client (connecting costs 20-25 ms): after other
    worlds on it (land, contacts, water), the same run gives the same recording."""
    from grader.world import simulation

    simulation._FREE_CLIENTS.clear()
    first = drive("swim_wall", 3.0, Gait(spine_offset=None))
    (_, client, _), = simulation._FREE_CLIENTS
    drive_sample("webots_world", 2.0)
    drive("walk_flat", 1.0, Gait(mode="walk"))
    again = drive("swim_wall", 3.0, Gait(spine_offset=None))
    assert [c for _, c, _ in simulation._FREE_CLIENTS] == [client]  # the same client
    for name in ("commanded", "measured", "base_pos", "base_quat", "com_pos", "eyes", "gps",
                 "wall_contacts"):
        assert np.array_equal(getattr(first, name), getattr(again, name)), name


def test_a_client_without_the_renderer_gives_the_recording_of_one_with_it(monkeypatch) -> None:
    """A run that takes no pictures has a client without PyBullet's software renderer
    (which meshes every shape, for camera images): the physics is the same, bit for bit.
    A replay's run gets a client with it; both kinds are kept for later runs."""
    from grader.world import simulation

    simulation._FREE_CLIENTS.clear()
    without = drive("swim_wall", 3.0, Gait(spine_offset=None))
    assert [renders for _, _, renders in simulation._FREE_CLIENTS] == [False]
    real = simulation._direct_client
    monkeypatch.setattr(simulation, "_direct_client", lambda render: real(True))
    with_it = drive("swim_wall", 3.0, Gait(spine_offset=None))
    assert sorted(renders for _, _, renders in simulation._FREE_CLIENTS) == [False, False]
    for name in ("commanded", "measured", "base_pos", "base_quat", "com_pos", "eyes", "gps",
                 "wall_contacts"):
        assert np.array_equal(getattr(without, name), getattr(with_it, name)), name


def test_a_replay_runs_on_a_client_with_the_renderer(tmp_path) -> None:
    from grader.world import simulation
    from grader.world.replay import ReplayOptions

    simulation._FREE_CLIENTS.clear()
    drive("swim_wall", 0.5, Gait(spine_offset=None))  # leaves a client without it
    with simulation.Simulation("swim_wall", duration_s=0.2,
                               replay=ReplayOptions(path=tmp_path / "r.gif")) as sim:
        sim.reset()
        while not sim.done:
            sim.step(np.zeros(10))
    assert (tmp_path / "r.gif").stat().st_size > 0
    assert sorted(renders for _, _, renders in simulation._FREE_CLIENTS) == [False, True]


def _on_the_slope(x: float, y: float) -> object:
    """webots_world with the robot standing on the beach slope at (x, y), facing the pool,
    along the slope (pitched 5 deg nose down: level, its tail would start in the ground)."""
    ground = -0.25 * y / 2.86
    return get_world("webots_world").with_start(x=x, y=y, z=ground + 0.049,
                                                pitch=math.atan(0.25 / 2.86))


def test_the_courses_start_stands_along_the_slope_not_in_it() -> None:
    """The graded webots_world starts the robot on the 5 deg slope pitched along it: level,
    its tail would start 5 cm inside the slope, and the exact solver (as ODE's) pushes
    it out at once, spinning it (2.7 rad/s)."""
    from grader.config import load_config
    from grader.grading import scenario_world
    from grader.world.bullet import pb
    from grader.world.simulation import Simulation

    spec = scenario_world(load_config().scenarios["webots_world"])
    with Simulation(spec, duration_s=1.0) as sim:
        sim.reset()
        deepest = min((c[8] for c in pb.getContactPoints(bodyA=sim.robot.id,
                                                         physicsClientId=sim.client)),
                      default=0.0)
        assert deepest > -1e-3
        for _ in range(30):  # it settles on its legs, 0.12 s
            sim.step(np.zeros(10), 1)
        _, spin = pb.getBaseVelocity(sim.robot.id, physicsClientId=sim.client)
        assert max(abs(w) for w in spin) < 0.5


def test_from_the_slope_the_handouts_legs_catch_it_at_the_shore() -> None:
    """Webots' leg frame: the handout's swimming legs, phase - fmod(phase, 2*pi), point
    down. With the body held straight on land (see Simulation's ``hold_body``) the legs
    walk it down the slope into the water; there, in the shallows, it stands on its
    parked legs, its head rises above WATER_LEVEL - 0.003 and the GPS rule sends it
    back to walking, again and again: it stays at the water's edge (within about 1 m of
    the shore, where the pool is shallower than the legs are long, 0.043 m below the
    0.015 switch), its head about 1 cm above the surface (at most 0.011 m under nudges
    of 0 and 1e-12..1e-3 rad: within amphibious_course's SHORE_ELEVATION, 0.03). How
    often it goes back is chance: 7 to 12 times in these 15 s under those nudges
    (``benchmarks/measure_physics_facts.py`` and the docs' facts table)."""
    rec = drive(_on_the_slope(-3.0, -1.5), 15.0, Gait(mode="auto", spine_offset=None),
                hold_body="walking")
    assert rec.mode.any(), "never switched to swimming"
    first_swim = int(np.argmax(rec.mode == SWIM))
    assert -0.5 < rec.gps[first_swim, 1] < 0.7  # at the shore (y = 0)
    returns = int(np.sum((rec.mode[first_swim:-1] == SWIM) & (rec.mode[first_swim + 1:] != SWIM)))
    assert returns >= 5
    assert rec.gps[first_swim:, 1].max() < 1.2
    assert rec.gps[first_swim:, 2].max() < SHORE_ELEVATION


def test_from_the_slope_the_samples_backward_legs_swim_off_the_shore() -> None:
    """The sample's controller parks its legs backward (- pi/2): it walks into the pool
    and swims on, touching nothing (at the water's edge it may switch back a few times
    while its belly still touches the slope: from here it does not)."""
    rec = drive_sample(_on_the_slope(-3.0, -1.5), 15.0)
    first_swim = int(np.argmax(rec.mode == SWIM))
    assert rec.mode.any() and rec.t[first_swim] < 8.0
    assert np.all(rec.mode[rec.t >= rec.t[first_swim] + 4.0] == SWIM)
    assert rec.gps[-1, 1] > rec.gps[first_swim, 1] + 1.5
    assert rec.wall_contacts.sum() == 0


@pytest.mark.parametrize("nudge", [1e-9, 1e-3])
def test_from_the_samples_own_start_its_controller_swims_within_12_s(nudge: float) -> None:
    """The sample's behaviour in Webots (salamander.wbt, salamander.c): from its start
    on the plateau it walks down the slope, reaches the pool and swims on with no
    contact; here within 12 s (10.9-11.3 s), for a nudge of target_position[0] of 1e-9
    or 1e-3 rad (benchmarks/measure_physics_facts.py runs 0 and 1e-12 .. 1e-3). At the
    water's edge, where its parked legs and belly still touch the slope's end, its head
    may bob above the GPS rule's walk threshold and back within the next second (0 to 5
    returns to walking) before it swims on."""
    rec = drive_sample("webots_world", 16.0, nudge=nudge)
    assert rec.mode.any(), "never reached the water"
    first_swim = int(np.argmax(rec.mode == SWIM))
    assert rec.t[first_swim] <= 12.0
    assert np.all(rec.mode[rec.t >= rec.t[first_swim] + 1.0] == SWIM)
    assert rec.gps[-1, 1] > rec.gps[first_swim, 1] + 0.5
    assert rec.wall_contacts.sum() == 0


def test_holding_the_body_makes_the_land_to_water_walk_robust() -> None:
    """A 1e-9 rad difference in the commands must not change the outcome (fairness)."""
    world = _on_the_slope(-3.0, -1.5)
    times = []
    for nudge in (0.0, 1e-9):
        rec = drive(world, 20.0, Gait(mode="auto", spine_offset=None, nudge=nudge),
                    hold_body="walking")
        assert rec.mode.any(), f"never reached the water (nudge {nudge})"
        times.append(rec.t[int(np.argmax(rec.mode == SWIM))])
    assert abs(times[0] - times[1]) < 2.0
