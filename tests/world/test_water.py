"""The water model follows Webots' fluid code (src/ode/ode/src/fluid_dynamics)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.world import robot_model as m
from grader.world.bullet import pb
from grader.world.simulation import Simulation
from grader.world.water import build_elements


@pytest.fixture(scope="module")
def elements():
    names = [b.name for b in m.SPINE] + [f"leg_{mount.motor[-1]}" for mount in m.LEGS]
    return build_elements({name: i - 1 for i, name in enumerate(names)})


def test_each_spine_body_is_its_box_and_its_cylinder_with_webots_areas(elements) -> None:
    for i, body in enumerate(m.SPINE):
        s, c = body.shape, np.array(body.hydro.drag)
        bx, by, bz = s.box_size
        r, h = s.cylinder_radius, s.cylinder_height
        box, cyl = 2 * i, 2 * i + 1
        assert np.allclose(elements.coeff_area[box], c * [by * bz, bx * bz, bx * by])
        assert np.allclose(elements.coeff_area[cyl], c * [r * h, r * h, math.pi * r * r])
        assert elements.upright_rule[cyl] == 1 and elements.upright_rule[box] == 0
        assert elements.volume[box] + elements.volume[cyl] == pytest.approx(s.volume)


def test_viscous_torque_scales_with_webots_immersed_area_ratio(elements) -> None:
    """Webots: -(immersed area / whole area) mu k omega; a box's immersed area is the sum
    of its projected areas, so a box under water counts half, a cylinder all of it."""
    for i, body in enumerate(m.SPINE):
        bx, by, bz = body.shape.box_size
        r, h = body.shape.cylinder_radius, body.shape.cylinder_height
        box, cyl = 2 * i, 2 * i + 1
        whole = elements.area_depth + elements.area_base  # ratio when wholly under water
        assert whole[box] == pytest.approx(0.5)
        assert whole[cyl] == pytest.approx(1.0)
        half = 0.5 * elements.area_depth + elements.area_base  # wet to half its height
        assert half[box] == pytest.approx((by * bz / 2 + bx * bz / 2 + bx * by)
                                          / (2 * (by * bz + bx * bz + bx * by)))
        assert half[cyl] == pytest.approx((r + h / 2) / (r + h))


def test_legs_drag_on_their_whole_wetted_surface_with_the_x_coefficient(elements) -> None:
    leg = m.LEG
    r = leg.femur_radius

    def capsule(h):
        return 2 * math.pi * r * (h + 2 * r)

    def cylinder(radius, h):
        return 2 * math.pi * radius * (radius + h)

    wetted = (cylinder(leg.hip_radius, leg.hip_length) + capsule(leg.femur_capsule_length)
              + capsule(leg.tibia_capsule_length)
              + cylinder(leg.foot_radius, leg.foot_thickness))
    limbs = elements.coeff_wet > 0
    assert limbs.sum() == 4
    assert np.allclose(elements.coeff_wet[limbs], 0.15 * wetted)  # c_x of femur and tibia
    assert np.all(elements.coeff_area[limbs] == 0)  # no projected areas: "immersed area"


def _water_after(roll: float, velocity: tuple[float, float, float]):
    sim = Simulation("swim_open_water", duration_s=1.0)
    sim.reset()
    c, b = sim.client, sim.robot.id
    head, _ = sim.robot.head_frame()
    # PyBullet places the root by its centre of mass frame: turn the head frame itself
    com, orn = pb.multiplyTransforms(head, pb.getQuaternionFromEuler((roll, 0.0, 0.0)),
                                     *sim.robot.base_inertial)
    pb.resetBasePositionAndOrientation(b, com, orn, physicsClientId=c)
    pb.resetBaseVelocity(b, velocity, (0.0, 0.0, 0.0), physicsClientId=c)
    sim.water.compute_now()
    forces = sim.water.held_forces()
    links = sim.water.elements.link.tolist()
    sim.close()
    assert len(forces) == len(links), "the robot at rest should be wet all over"
    return forces, links


def test_a_partly_immersed_cylinder_drags_only_within_0_001_rad_of_upright() -> None:
    upright, _ = _water_after(0.0, (0.0, 0.3, 0.0))
    tilted, _ = _water_after(0.002, (0.0, 0.3, 0.0))
    head_box, head_cyl = 0, 1
    assert upright[head_cyl][1][1] < -1e-3  # sideways motion, sideways drag
    assert abs(tilted[head_cyl][1][1]) < 1e-9  # Webots has no areas for it: no drag
    assert tilted[head_box][1][1] == pytest.approx(upright[head_box][1][1], rel=0.05)


def test_a_leg_drags_straight_against_its_own_motion() -> None:
    forces, links = _water_after(0.0, (0.2, 0.1, 0.0))
    limb_rows = [e for e, f in enumerate(forces) if e >= 2 * len(m.SPINE)]
    assert len(limb_rows) == 4
    for e in limb_rows:
        fx, fy = forces[e][1][0], forces[e][1][1]
        assert fx < 0 and fy < 0
        assert fy / fx == pytest.approx(0.1 / 0.2, rel=1e-6)  # isotropic: -c A |v| v
    assert links[limb_rows[0]] != links[0]


def _lift(vz: float) -> float:
    """The water's total vertical force (N) on the robot afloat, level, moving at vz."""
    forces, _ = _water_after(0.0, (0.0, 0.0, vz))
    return sum(f[1][2] for f in forces)


def test_heave_is_buoyancy_and_quadratic_drag_only_as_in_webots() -> None:
    """dFluidDynamicsStep (src/ode/ode/src/fluid_dynamics) applies buoyancy, drag
    -rho c A |v| v and viscous torque, nothing else: the vertical force of a body moving
    up or down is buoyancy minus a drag even and quadratic in the speed (no linear
    damping of heave), so the drag at 0.1 m/s is four times that at 0.05, and the mean
    of both directions is the force at rest."""
    rest = _lift(0.0)
    drag = {v: _lift(-v) - _lift(v) for v in (0.05, 0.1)}
    assert drag[0.05] > 0.1  # the drag is there: 2 rho c_z A_z v^2 of every wet body
    assert drag[0.1] == pytest.approx(4 * drag[0.05], rel=1e-6)
    assert (_lift(0.1) + _lift(-0.1)) / 2 == pytest.approx(rest, rel=1e-6)


def test_a_force_applied_once_acts_over_every_substep_of_the_call() -> None:
    """Bullet clears a body's external forces after stepSimulation, not between its
    substeps: a force applied once before a call of two 4 ms substeps moves a free body
    exactly as the same force applied before each of two 4 ms calls (what lets the water
    hold its forces over two steps in one call)."""
    from grader.world.simulation import PHYSICS_STEP

    def after(substeps: bool) -> tuple[tuple[float, ...], tuple[float, ...]]:
        c = pb.connect(pb.DIRECT)
        try:
            pb.setGravity(0.0, 0.0, 0.0, physicsClientId=c)
            pb.setPhysicsEngineParameter(fixedTimeStep=PHYSICS_STEP * (2 if substeps else 1),
                                         numSubSteps=2 if substeps else 0, physicsClientId=c)
            ball = pb.createMultiBody(
                0.5, pb.createCollisionShape(pb.GEOM_SPHERE, radius=0.05, physicsClientId=c),
                physicsClientId=c)
            for _ in range(1 if substeps else 2):
                pb.applyExternalForce(ball, -1, (0.3, -0.2, 0.1), (0.0, 0.0, 0.0),
                                      pb.WORLD_FRAME, physicsClientId=c)
                pb.stepSimulation(physicsClientId=c)
            pos, _ = pb.getBasePositionAndOrientation(ball, physicsClientId=c)
            vel, _ = pb.getBaseVelocity(ball, physicsClientId=c)
            return pos, vel
        finally:
            pb.disconnect(c)

    pos, vel = after(substeps=True)
    assert (pos, vel) == after(substeps=False)
    assert vel[0] == pytest.approx(0.3 / 0.5 * 2 * PHYSICS_STEP, rel=1e-3)  # not half of it


def test_in_water_a_hold_is_one_call_and_a_split_step_single_calls(monkeypatch) -> None:
    """A control step of 8 physics steps is 4 holds, 4 calls; a step of 7 ends with a
    single 4 ms step, and the next one starts with one (a hold starts every 8 ms of the
    run's clock), the engine's step set back to 4 ms for them and to 8 ms after."""
    calls: list[tuple[float, int]] = []
    real_step, real_params = pb.stepSimulation, pb.setPhysicsEngineParameter
    engine = {"dt": 0.0, "sub": 0}

    def params(*args: object, **kwargs: object) -> None:
        if "fixedTimeStep" in kwargs:
            engine["dt"] = float(kwargs["fixedTimeStep"])  # type: ignore[arg-type]
            engine["sub"] = int(kwargs.get("numSubSteps", 0))  # type: ignore[call-overload]
        real_params(*args, **kwargs)

    def step(*args: object, **kwargs: object) -> None:
        calls.append((engine["dt"], engine["sub"]))
        real_step(*args, **kwargs)

    monkeypatch.setattr(pb, "setPhysicsEngineParameter", params)
    monkeypatch.setattr(pb, "stepSimulation", step)
    with Simulation("swim_open_water", duration_s=1.0) as sim:
        sim.reset()
        sim.step(np.zeros(10), 8)
        assert calls == [(0.008, 2)] * 4
        calls.clear()
        sim.step(np.zeros(10), 7)
        assert calls == [(0.008, 2)] * 3 + [(0.004, 0)]
        calls.clear()
        sim.step(np.zeros(10), 9)
        assert calls == [(0.004, 0)] + [(0.008, 2)] * 4
        assert sim.time == pytest.approx(24 * 0.004)
