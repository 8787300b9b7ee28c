"""The loop's speed-ups change nothing in the physics beyond rounding.

The water's forces are computed geometry by geometry in plain floats, and the robot's
state read after a control step is shared by the eyes, the recording and the water's
next computation. The water must give what the straightforward formulation gives, the
formulas of ``grader.world.water``'s docstring as numpy arrays over all geometries at
once, up to rounding (1e-12: the same operations in another order); sharing the state
must give exactly what fresh reads of PyBullet give (``benchmarks/recording_digest.py``
compares whole recordings of two checkouts).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from grader.world.bullet import pb
from grader.world.simulation import CONTROL_STEP, Simulation
from grader.world.water import _UPRIGHT_COS, GRAVITY, Water
from grader.world.worlds import get_world


def vectorised_forces(water: Water) -> tuple[list, list]:
    """(force calls, torque calls) by the docstring's formulas, numpy over all elements."""
    c, b, el, fluid = water.client, water.body_id, water.elements, water.fluid
    links = sorted(set(el.link.tolist()))
    row = np.searchsorted(links, el.link)
    info = pb.getDynamicsInfo(b, -1, physicsClientId=c)
    com_local = np.array([info[3] if link == -1 else
                          pb.getDynamicsInfo(b, link, physicsClientId=c)[3] for link in links])
    pos, quat = pb.getBasePositionAndOrientation(b, c)
    _, quat = pb.multiplyTransforms(pos, quat, *pb.invertTransform(info[3], info[4]), c)
    lin, ang = pb.getBaseVelocity(b, c)
    rows = [[*pos, *lin, *ang, *pb.getMatrixFromQuaternion(quat)]]
    for s in pb.getLinkStates(b, links[1:], 1, 0, c):
        rows.append([*s[0], *s[6], *s[7], *pb.getMatrixFromQuaternion(s[5])])
    flat = np.array(rows)[row]
    rot = flat[:, 9:18].reshape(-1, 3, 3)
    v_world = flat[:, 3:6]
    v_body = (v_world[:, None, :] @ rot)[:, 0, :]
    up = rot[:, 2, :]
    point = flat[:, 0:3] + (rot @ (el.offset - com_local[row])[:, :, None])[:, :, 0]
    hz = np.add.reduce(np.abs(up) * el.half_extent, axis=1)
    frac = np.minimum(np.maximum((fluid.level - point[:, 2] + hz) / (hz + hz), 0.0), 1.0)
    counted = (el.upright_rule == 0) | (frac >= 1.0) | (np.abs(up[:, 2]) > _UPRIGHT_COS)
    f_body = -(el.coeff_area * fluid.density) * v_body * np.abs(v_body)
    f_body *= counted[:, None]
    f_body[:, :2] *= frac[:, None]
    wet = np.ceil(frac)
    f_body[:, 2] *= wet
    force = (rot @ f_body[:, :, None])[:, :, 0]
    legs = el.coeff_wet > 0
    v_leg = v_world[legs]
    force[legs] += ((-(el.coeff_wet[legs] * fluid.density) * frac[legs]
                     * np.sqrt(np.add.reduce(v_leg * v_leg, axis=1)))[:, None] * v_leg)
    force[:, 2] += frac * (el.volume * fluid.density * GRAVITY)
    point[:, 2] -= (1.0 - frac) * hz
    spine = int(np.argmax(legs))
    ratio = el.area_depth * frac + el.area_base * wet
    frac_body = ratio[0:spine:2] + ratio[1:spine:2]
    omega = flat[0:spine:2, 6:9]
    torque = (-(el.viscous[0:spine:2] * fluid.viscosity) * frac_body)[:, None] * omega
    forces = [(int(link), f, p) for link, f, p, w in zip(el.link, force.tolist(), point.tolist(),
                                                        frac, strict=True) if w > 0]
    torques = [(int(link), t) for link, t, w in zip(el.link[0:spine:2], torque.tolist(),
                                                   frac_body, strict=True) if w > 0]
    return forces, torques


#: how far the loop's numbers may be from the reference's: rounding, on forces of a few
#: newtons and points a few metres from the origin
ROUNDING = 1e-12


def assert_same_calls(got: list, expected: list) -> None:
    """The same calls, to the same links in the same order, with the same vectors up to
    :data:`ROUNDING` each."""
    assert [call[0] for call in got] == [call[0] for call in expected]
    for call, reference in zip(got, expected, strict=True):
        for vector, reference_vector in zip(call[1:], reference[1:], strict=True):
            assert np.abs(np.subtract(vector, reference_vector)).max() <= ROUNDING, (
                call, reference)


def swim(sim: Simulation, seconds: float) -> None:
    phase = 0.0
    for _ in range(round(seconds / CONTROL_STEP)):
        phase -= 1.4 * 2 * math.pi * CONTROL_STEP
        targets = [((i / 5 + 1) / 2) * math.sin(2 * math.pi * i / 5 + phase) for i in range(6)]
        sim.step(np.array(targets + [phase - math.fmod(phase, 2 * math.pi)] * 4))


@pytest.mark.parametrize("world", ["swim_open_water", "shore"])
def test_the_water_gives_the_vectorised_formulas_up_to_rounding(world) -> None:
    """Afloat (every geometry wet) and on the shore (some wet, some dry, partly wet)."""
    spec = (get_world(world) if world != "shore" else
            get_world("webots_world").with_start(x=-1.0, y=0.5, z=0.006, yaw=math.pi / 2))
    sim = Simulation(spec, duration_s=3.0)
    sim.reset()
    water = sim.water
    assert water is not None
    seen_dry = False
    for _ in range(6):
        swim(sim, 0.3)
        water.compute_now()
        forces, torques = vectorised_forces(water)
        assert_same_calls([(link, f, p) for _, link, f, p, _, _ in water._force_calls], forces)
        assert_same_calls([(link, t) for _, link, t, _, _ in water._torque_calls], torques)
        seen_dry |= len(forces) < len(water.elements.link)
    sim.close()
    assert seen_dry == (world == "shore")


def test_sharing_the_state_read_after_a_step_changes_nothing(monkeypatch) -> None:
    """The water's first computation of a step uses the state read after the step before
    (commanding the motors moves nothing): the same recording as reading it afresh."""

    def run() -> Simulation:
        sim = Simulation("swim_wall", duration_s=2.0)
        sim.reset()
        swim(sim, 2.0)
        sim.close()
        return sim

    shared = run()
    original = Water.apply
    monkeypatch.setattr(Water, "apply", lambda self, state=None: original(self))
    fresh = run()
    for name in ("measured", "base_pos", "base_quat", "com_pos", "spine", "spine_up_z",
                 "eyes", "gps"):
        assert np.array_equal(getattr(shared.recording, name), getattr(fresh.recording, name))


def test_skipping_the_rays_when_nothing_is_near_reads_what_the_rays_read(monkeypatch) -> None:
    """The eyes cast no rays when the broadphase has nothing but the robot near them:
    from heads all over the pool of ``webots_world``, by its walls and in open water,
    turned and tilted, they read exactly what casting every ray reads (and both ways are
    taken, the walls seen from some)."""
    sim = Simulation("webots_world", duration_s=1.0)
    sim.reset()
    eyes = sim.eyes
    assert eyes.robot == sim.robot.id
    cast = []
    ray_test = pb.rayTestBatch
    monkeypatch.setattr(pb, "rayTestBatch", lambda *a, **k: cast.append(1) or ray_test(*a, **k))
    skipped, seen, heads = 0, 0, 0
    for x in np.linspace(-3.9, 3.9, 9):
        for y in np.linspace(3.0, 5.95, 7):  # the pool, its far wall at y = 6
            for yaw in np.linspace(-math.pi, math.pi, 6, endpoint=False):
                for pitch in (-0.3, 0.0, 0.3):
                    quat = pb.getQuaternionFromEuler((0.0, pitch, yaw))
                    rot = np.array(pb.getMatrixFromQuaternion(quat)).reshape(3, 3)
                    head = (float(x), float(y), 0.03)
                    before = len(cast)
                    reading = eyes.read_pose(head, quat)
                    skipped += len(cast) == before
                    assert reading == eyes.read(np.array(head), rot), (head, yaw, pitch)
                    seen += min(reading) < 0.7
                    heads += 1
    sim.close()
    assert 0 < skipped < heads
    assert seen > 0
