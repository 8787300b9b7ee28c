"""The world against Webots' own numbers and formulas (issue 13).

Each test works a value out by hand from Webots' sources or the sample's files
(cyberbotics/webots): ``src/webots/nodes/WbDistanceSensor.cpp`` (eyes),
``src/webots/nodes/WbMotor.cpp`` and ``WbHingeJoint.cpp`` (servo),
``projects/robots/epfl/biorob/protos/Salamander.proto`` (legs, eyes, motors),
``resources/nodes/ContactProperties.wrl`` and ``worlds/salamander.wbt`` (contacts).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.world import arena, contacts
from grader.world import robot_model as m
from grader.world.arena import ArenaSpec, Plane
from grader.world.bullet import pb
from grader.world.robot import MAX_VELOCITY
from grader.world.sensors import ENVIRONMENT_GROUP, EYE_RANGE, Eyes, ray_directions, ray_weights
from grader.world.simulation import PHYSICS_STEP, SUBSTEPS, Simulation
from grader.world.worlds import get_world
from tests.world.handout_driver import Gait, drive
from tests.world.webots_sample import drive_sample

# -- eyes: WbDistanceSensor.cpp, 6 rays, aperture 0.8, gaussianWidth 1 ------------------


def test_eye_rays_are_todays_webots_layout_for_six_rays() -> None:
    """WbDistanceSensor.cpp (cyberbotics/webots 39f30af, the Z-up version that
    salamander.wbt uses), ``polarTo3d``: POLAR[5] = (0,0), (0,1), (2pi/5,1) .. (8pi/5,1);
    alpha += pi/2, theta *= aperture / 2 = 0.4; x = cos(theta), y = -sin(theta),
    then z = -y sin(alpha), y *= cos(alpha)."""
    s, c = math.sin(0.4), math.cos(0.4)
    expected = [(1.0, 0.0, 0.0)]
    for k in range(5):
        alpha = k * 2 * math.pi / 5 + math.pi / 2
        y = -s
        expected.append((c, y * math.cos(alpha), -y * math.sin(alpha)))
    rays = ray_directions()
    assert rays == pytest.approx(np.array(expected), abs=1e-12)
    # the first cone ray straight up; the pattern left/right symmetric: for every ray
    # its mirror image (y negated) is a ray too
    assert rays[1] == pytest.approx([c, 0.0, s], abs=1e-12)
    mirrored = rays * [1.0, -1.0, 1.0]
    for ray in mirrored:
        assert np.min(np.linalg.norm(rays - ray, axis=1)) < 1e-12
    # two rays 0.32 rad below the horizontal, two 0.12 above it
    elevation = sorted(np.arcsin(rays[:, 2]))
    assert elevation[:2] == pytest.approx([-math.asin(s * math.cos(math.pi / 5))] * 2,
                                          abs=1e-12)
    assert elevation[:2] == pytest.approx([-0.3205] * 2, abs=1e-4)


def test_eye_ray_weights_are_webots_gaussian() -> None:
    """w = exp(-(theta / (aperture * gaussianWidth))^2), normalised: the central ray
    exp(0) = 1, the cone rays exp(-(0.4/0.8)^2) = exp(-1/4), over 1 + 5 exp(-1/4)."""
    total = 1 + 5 * math.exp(-0.25)
    expected = [1 / total] + [math.exp(-0.25) / total] * 5
    assert ray_weights(ray_directions()) == pytest.approx(expected, abs=1e-12)
    assert expected[0] == pytest.approx(0.2043, abs=1e-4)


def _held_over_floor(height: float) -> Simulation:
    """The robot held level with its head ``height`` above a solid floor, facing +x."""
    spec = get_world("bench")
    world = type(spec)("held_over_floor", "test", ArenaSpec(parts=(Plane(z=0.0),)),
                       (0.0, 0.0, height, 0.0), None, True)
    sim = Simulation(world, duration_s=0.1)
    sim.reset()
    return sim


def _floor_distance(h: float) -> list[float]:
    """Each ray's distance to a floor ``h`` below a level eye (0.7 for none in range)."""
    return [min(h / -z, EYE_RANGE) if z < 0 else EYE_RANGE for z in ray_directions()[:, 2]]


def test_an_eye_in_open_space_on_flat_land_sees_the_floor() -> None:
    """At the proto's stance (head 0.044 m up, eyes 0.03 higher: h = 0.074) the two
    down rays (z = -sin(0.4) cos(pi/5) = -0.315) hit the floor at h / 0.315 = 0.235 m;
    the other four see nothing and count the full 0.7: 0.204 * 0.7 + 0.159 * (3 * 0.7 +
    2 * 0.235) = 0.552."""
    h = 0.044 + 0.03
    w0, wc = ray_weights(ray_directions())[:2]
    down = h / (math.sin(0.4) * math.cos(math.pi / 5))
    expected = w0 * EYE_RANGE + wc * (3 * EYE_RANGE + 2 * down)
    assert expected == pytest.approx(0.5520, abs=1e-4)
    assert float(np.dot(ray_weights(ray_directions()), _floor_distance(h))) == \
        pytest.approx(expected, abs=1e-12)
    sim = _held_over_floor(0.044)
    readings = sim.step(np.zeros(10))
    sim.close()
    assert readings.ds_left == pytest.approx(expected, abs=1e-4)
    assert readings.ds_right == pytest.approx(expected, abs=1e-4)


@pytest.mark.parametrize("pitch_deg", [-4.0, 0.0, 4.0, 10.0])
def test_a_level_or_pitched_head_over_flat_land_reads_the_same_in_both_eyes(
        pitch_deg: float) -> None:
    """Webots' layout is left/right symmetric and the eyes are mirror images (+-45 deg,
    y = +-0.02): over a flat floor, whatever the head's pitch, eyeR - eyeL is 0 (the
    proto's yaws, 0.785205 and -0.785795, differ by 6e-4 rad: a few 1e-5 at most)."""
    c = pb.connect(pb.DIRECT)
    try:
        floor = pb.createMultiBody(0.0, pb.createCollisionShape(pb.GEOM_PLANE,
                                                                physicsClientId=c),
                                   physicsClientId=c)
        pb.setCollisionFilterGroupMask(floor, -1, ENVIRONMENT_GROUP, 0xFFFF, physicsClientId=c)
        eyes = Eyes(c)
        pitch = math.radians(pitch_deg)  # positive: nose down
        rot = np.array(pb.getMatrixFromQuaternion(
            pb.getQuaternionFromEuler((0.0, pitch, 0.0)))).reshape(3, 3)
        left, right = eyes.read(np.array([0.0, 0.0, 0.044]), rot)
    finally:
        pb.disconnect(c)
    assert abs(right - left) < 1e-4
    if pitch_deg == 0.0:
        assert left == pytest.approx(0.552, abs=1e-3)


def test_a_wall_straight_ahead_reads_the_same_in_both_eyes() -> None:
    """A wall square across the robot's path, 0.3 m ahead, head level, afloat (no floor
    in range): each eye's rays are the mirror images of the other's, so the wall is at
    the same distances: eyeR - eyeL = 0, the sample's straight-ahead (the layout of the
    2019 Y-up formula gave 0.015 here). The proto's yaws differ by 6e-4 rad, which
    leaves 2e-4 in Webots too."""
    c = pb.connect(pb.DIRECT)
    try:
        wall = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(0.05, 2.0, 1.0),
                                       physicsClientId=c)
        body = pb.createMultiBody(0.0, wall, -1, (0.35, 0.0, 0.0), physicsClientId=c)
        pb.setCollisionFilterGroupMask(body, -1, ENVIRONMENT_GROUP, 0xFFFF, physicsClientId=c)
        left, right = Eyes(c).read(np.zeros(3), np.eye(3))
    finally:
        pb.disconnect(c)
    assert left < 0.6
    assert abs(right - left) < 1e-3


def test_afloat_in_open_water_the_eyes_read_the_range() -> None:
    sim = Simulation("swim_open_water", duration_s=0.1)
    first = sim.reset()
    sim.close()
    assert (first.ds_left, first.ds_right) == (pytest.approx(0.7), pytest.approx(0.7))


# -- motors: WbMotor::computeCurrentDynamicVelocity, per physics step -------------------


def _ideal_servo(targets: np.ndarray, q0: np.ndarray, caps: np.ndarray = MAX_VELOCITY,
                 p_gain: float = 10.0) -> np.ndarray:
    """Webots' servo solved exactly: every 4 ms, v = clamp(P (target - q), +-cap),
    q += v dt; one row of joint angles per control step."""
    q, out = q0.astype(float), []
    for target in targets:
        for _ in range(SUBSTEPS):
            q = q + PHYSICS_STEP * np.clip(p_gain * (target - q), -caps, caps)
        out.append(q)
    return np.array(out)


def _step_response(caps: np.ndarray | None = None, steps: int = 3) -> tuple[np.ndarray,
                                                                           np.ndarray]:
    """On the bench, a step of +1.13 rad on the tail joint (motor_6) and +4 on the legs,
    the other joints held at 0: (measured, ideal) joint angles per control step. (A
    joint near the head carries the whole tail: stepping it would saturate the 100 N m,
    in Webots too, and the ideal servo assumes it does not.)"""
    sim = _bench_sim()
    if caps is not None:
        sim.robot.set_velocity_caps(caps)
    targets = np.array([[0.0] * 5 + [1.13] + [4.0] * 4] * steps)
    for t in targets:
        sim.step(t)
    rec = sim.recording.trimmed()
    sim.close()
    return rec.measured, _ideal_servo(targets, np.zeros(10),
                                      MAX_VELOCITY if caps is None else caps)


def test_each_motor_keeps_its_own_velocity_cap() -> None:
    """The body motors move at their 10 rad/s (Webots' default maxVelocity), the legs at
    their 20 (the proto's), not at one cap for the whole body: P * error is 11.3 and
    40 rad/s at first. The tail's first four 4 ms steps are at 10 rad/s (0.16 rad),
    the legs' first eight at 20 (0.64 rad)."""
    measured, ideal = _step_response()
    assert measured[:, 5:] == pytest.approx(ideal[:, 5:], abs=5e-3)
    assert measured[:, :5] == pytest.approx(ideal[:, :5], abs=1e-2)  # held, reacting
    q, err = 0.0, 1.13
    for _ in range(4):
        assert 10.0 * err > 10.0
        q, err = q + 0.004 * 10.0, err - 0.004 * 10.0
    assert q == pytest.approx(0.16)
    assert measured[0, 6:] == pytest.approx([8 * 0.004 * 20.0] * 4, abs=3e-3)


def test_a_lower_cap_per_motor_is_honoured() -> None:
    """set_velocity_caps is the per-motor cap (a controller's setVelocity)."""
    caps = MAX_VELOCITY.copy()
    caps[5], caps[7] = 1.0, 5.0
    measured, ideal = _step_response(caps, steps=4)
    assert measured[:, 5:] == pytest.approx(ideal[:, 5:], abs=5e-3)
    assert measured[-1, 5] == pytest.approx(4 * 0.032 * 1.0, abs=3e-3)
    assert measured[-1, 7] == pytest.approx(4 * 0.032 * 5.0, abs=3e-3)
    sim = _bench_sim()
    with pytest.raises(ValueError, match="positive"):
        sim.robot.set_velocity_caps(np.zeros(10))
    sim.close()


def test_swimming_joints_follow_the_ideal_servo() -> None:
    """Webots solves the motor exactly; here within 0.003 rad rms (one solver sweep
    over the motors per iteration left them 0.02 rad rms off)."""
    rec = drive("swim_open_water", 4.0)
    ideal = _ideal_servo(rec.applied, np.zeros(10))
    err = rec.measured - ideal
    assert np.sqrt(np.mean(err**2)) < 0.003


@pytest.mark.parametrize("walker", ["legs only", "handout", "webots sample"])
def test_on_land_the_legs_follow_the_ideal_servo(walker: str) -> None:
    """WbMotor.cpp / WbHingeJoint.cpp: Webots solves the servo exactly, on land as in
    water. Legs pressing on the ground, the body still, the handout's C-shaped walk or
    the sample's S-shaped one: within 0.05 rad rms of the ideal servo (with 50 solver
    iterations 0.24, 0.49 and 0.30)."""
    if walker == "webots sample":
        rec = drive_sample("walk_flat", 4.0)
    else:
        rec = drive("walk_flat", 4.0, Gait(mode="walk", walk_body=walker == "handout"))
    ideal = _ideal_servo(rec.applied, np.zeros(10))
    err = rec.measured[:, 6:] - ideal[:, 6:]
    assert np.sqrt(np.mean(err**2)) < 0.05
    assert np.abs(err).max() < 0.5


def _bench_sim() -> Simulation:
    sim = Simulation("bench", duration_s=1.0)
    sim.reset()
    return sim


# -- legs: the proto's centerOfMass and inertiaMatrix -----------------------------------


def test_leg_mass_centre_and_inertia_are_the_protos() -> None:
    """By hand from Salamander.proto: in Webots' leg frame at angle 0 (leg down), the
    femur's centre of mass (0, 0.012, 0 in its frame) lies 0.012 m above the hinge and
    the tibia's (0, 0.03, 0 in the tibia frame, turned 60 deg, 0.024 out) at (0, 0.050,
    0.015); the leg's inertia about the hinge axis is the two solids' own (femur Ixx; tibia
    about (-0.5, 0.866, 0) in its frame) plus m r^2 about the axis."""
    leg = m.LEG
    mf, mt = leg.femur_mass, leg.tibia_mass
    com = (mf * np.array([0.0, 0.0, 0.012]) + mt * np.array([0.0, 0.05, 0.015])) / (mf + mt)
    ixx, iyy, _izz, ixy, _ixz, _iyz = leg.tibia_inertia
    tibia_own = 0.25 * ixx + 0.75 * iyy - 2 * 0.5 * math.sqrt(3) / 2 * ixy
    about_hinge = leg.femur_inertia[0] + mf * 0.012**2 + tibia_own + mt * 0.015**2
    sim = _bench_sim()
    body = sim.robot
    for joint, side in zip(body.leg_links, (1, -1, 1, -1), strict=True):
        info = pb.getDynamicsInfo(body.id, joint, physicsClientId=sim.client)
        assert info[0] == pytest.approx(mf + mt, rel=1e-9)
        assert info[3] == pytest.approx(com * [1, side, 1], abs=2e-5)
    q = [0.0] * len(body.motor_joints)
    mass = np.array(pb.calculateMassMatrix(body.id, q, physicsClientId=sim.client))
    sim.close()
    for i in range(6, 10):
        assert mass[i, i] == pytest.approx(about_hinge, rel=1e-3)


# -- contacts: ContactProperties.wrl defaults, salamander.wbt's named pairs -------------


def _pair(sim: Simulation, robot_link: int, other: dict[str, float]) -> dict[str, float]:
    """What Bullet's combination rules make of a robot link against a static part, whose
    values (``other``) are those the arena gave it (PyBullet's getDynamicsInfo does not
    report a static collision object's restitution, stiffness or damping: the drop test
    below shows it applies them)."""
    a = pb.getDynamicsInfo(sim.robot.id, robot_link, physicsClientId=sim.client)
    stiffness = 1.0 / (1.0 / a[9] + 1.0 / other["contactStiffness"])
    damping = a[8] + other["contactDamping"]
    denom = PHYSICS_STEP * stiffness + damping
    return {"friction": min(a[1] * other["lateralFriction"], 10.0),
            "bounce": a[5] * other["restitution"],
            "erp": PHYSICS_STEP * stiffness / denom, "cfm": 1.0 / denom}


def test_contacts_are_webots_defaults_with_the_world_files_friction(monkeypatch) -> None:
    """softERP 0.2, softCFM 0.001, bounce 0.5 on every pair; friction leg-floor 5,
    body-floor 0.2, and the default 1 for the body against walls."""
    given: dict[int, dict[str, float]] = {}
    change = pb.changeDynamics

    def spy(body: int, link: int, **values: float) -> None:
        given.setdefault(body, {}).update(values)
        change(body, link, **values)

    monkeypatch.setattr(pb, "changeDynamics", spy)
    sim = Simulation("walk_wall", duration_s=0.1)
    sim.reset()
    monkeypatch.undo()
    ground = next(b for b in range(pb.getNumBodies(physicsClientId=sim.client))
                  if b not in sim.obstacles and b != sim.robot.id)
    wall = next(iter(sim.obstacles))
    leg, segment = sim.robot.leg_links[0], sim.robot.spine_links[3]
    for link, other, friction in ((leg, ground, 5.0), (segment, ground, 0.2),
                                  (-1, ground, 0.2), (segment, wall, 1.0), (-1, wall, 1.0)):
        pair = _pair(sim, link, given[other])
        assert pair["erp"] == pytest.approx(0.2, rel=1e-6)
        assert pair["cfm"] == pytest.approx(0.001, rel=1e-6)
        assert pair["bounce"] == pytest.approx(0.5)
        assert pair["friction"] == pytest.approx(friction)
    sim.close()


def _drop_ball(speed: float) -> tuple[float, float]:
    """A 0.1 kg ball with the robot's contact values thrown down onto a floor made as the
    arena makes its parts (a static collision object) at ``speed`` from just above it,
    without gravity: (speed in, speed out)."""
    c = pb.connect(pb.DIRECT)
    try:
        pb.setPhysicsEngineParameter(fixedTimeStep=PHYSICS_STEP, physicsClientId=c)
        contacts.set_world_parameters(c)
        floor = pb.createMultiBody(0.0, pb.createCollisionShape(pb.GEOM_PLANE,
                                                                physicsClientId=c),
                                   physicsClientId=c, **arena.STATIC)
        contacts.ground(c, floor, step_s=PHYSICS_STEP)
        ball = pb.createMultiBody(0.1, pb.createCollisionShape(pb.GEOM_SPHERE, radius=0.02,
                                                               physicsClientId=c),
                                  -1, (0.0, 0.0, 0.02 + speed * PHYSICS_STEP * 3),
                                  physicsClientId=c)
        contacts.robot_link(c, ball, -1, leg=False, step_s=PHYSICS_STEP)
        pb.resetBaseVelocity(ball, (0.0, 0.0, -speed), physicsClientId=c)
        for _ in range(20):
            pb.stepSimulation(physicsClientId=c)
        return speed, pb.getBaseVelocity(ball, physicsClientId=c)[0][2]
    finally:
        pb.disconnect(c)


def test_contacts_bounce_by_half_above_the_bounce_velocity() -> None:
    """bounce 0.5 asks for half the speed in, back out; softCFM gives way a little, as
    in ODE's LCP ``(J M^-1 J^T + CFM / h) lambda = rhs``: for 0.1 kg at 1 m/s the speed
    out is 1.5 * 10 / (10 + 0.001 / 0.004) - 1 = 0.463 m/s. Below bounceVelocity
    (0.01 m/s) the ball does not bounce."""
    speed_in, speed_out = _drop_ball(1.0)
    inv_mass, cfm = 1 / 0.1, contacts.SOFT_CFM / PHYSICS_STEP
    expected = (1 + contacts.BOUNCE) * speed_in * inv_mass / (inv_mass + cfm) - speed_in
    assert speed_out == pytest.approx(expected, abs=0.01)
    slow_in, slow_out = _drop_ball(0.005)
    assert abs(slow_out) < 0.1 * slow_in


def test_the_protos_cylinders_collide_as_cylinders() -> None:
    """Salamander.proto's bounding Cylinders are ODE cylinders (``dCreateCylinder``):
    each spine body collides as a cylinder and a box, not as PyBullet's default convex
    hull of a URDF cylinder."""
    sim = Simulation("walk_flat", duration_s=0.1)
    sim.reset()
    for link in sim.robot.spine_links:
        kinds = sorted(s[2] for s in pb.getCollisionShapeData(sim.robot.id, link,
                                                              physicsClientId=sim.client))
        assert kinds == sorted([pb.GEOM_CYLINDER, pb.GEOM_BOX]), (link, kinds)
    sim.close()


@pytest.mark.parametrize(("gap", "touching"), [(-0.0005, True), (0.0005, False)])
def test_contact_points_go_when_shapes_part(gap: float, touching: bool) -> None:
    """ODE's colliders (and so Webots, ``dCollide`` in ``odeNearCallback``) make a contact
    joint only where two geometries overlap, anew every step; Bullet keeps a point while
    the shapes part, up to its breaking threshold (at its default, a 2 cm ball lifted
    0.5 mm off the floor keeps its point). Here a ball resting 0.5 mm into the floor has
    a point, and lifted to 0.5 mm above it, none."""
    c = pb.connect(pb.DIRECT)
    try:
        contacts.set_world_parameters(c)
        floor = pb.createMultiBody(0.0, pb.createCollisionShape(pb.GEOM_PLANE,
                                                                physicsClientId=c),
                                   physicsClientId=c)
        ball = pb.createMultiBody(0.1, pb.createCollisionShape(pb.GEOM_SPHERE, radius=0.02,
                                                               physicsClientId=c),
                                  -1, (0.0, 0.0, 0.0195), physicsClientId=c)
        pb.performCollisionDetection(physicsClientId=c)
        assert pb.getContactPoints(ball, floor, physicsClientId=c)
        pb.resetBasePositionAndOrientation(ball, (0.0, 0.0, 0.02 + gap), (0, 0, 0, 1),
                                           physicsClientId=c)
        pb.performCollisionDetection(physicsClientId=c)
        points = pb.getContactPoints(ball, floor, physicsClientId=c)
        assert bool(points) is touching, points
    finally:
        pb.disconnect(c)
