"""Water: Webots' fluid dynamics (its ODE extension) for the salamander, all at once.

As Webots does it (``src/ode/ode/src/fluid_dynamics`` in Webots' sources), for every
*geometry* of a body's bounding object (a spine body: its cylinder and its box; a leg:
hip cylinder, femur capsule, tibia capsule, foot disc) and every step:

- buoyancy ``rho g V_immersed``, up;
- drag from the velocity of the *body's* centre of mass (not the geometry's), with
  no 1/2 factor:
  - spine ("xyz-projection"): axis by axis in the body frame,
    ``F_i = -sign(v_i) rho c_i A_i v_i^2``, ``A_i`` the immersed area projected on the
    plane normal to axis i. For a box Webots computes those areas exactly; here the box
    is taken level (``[by d, bx d, bx by]`` at depth ``d``). For a cylinder Webots has
    them only fully immersed (``[r h, r h, pi r^2]``) or partly immersed within 0.001 rad
    of upright (``[r d, r d, pi r^2]``); otherwise they are 0, and so is its drag. The
    salamander floats with its cylinders partly out, so that rule is kept as it is;
  - legs ("immersed area", the default: their ImmersionProperties name none):
    ``F = -rho c_x A_wet |v| v``, the whole immersed surface, in every direction;
- viscous torque ``-mu k omega``, scaled by the geometry's immersed area over its whole
  area (for a box Webots' "immersed area" is the sum of its three projected areas, so
  the ratio never passes 1/2);
- all of it applied at the centre of the immersed volume.

The immersed fraction of a geometry comes from its vertical extent in the world (its
half-extents projected on z) against the surface. A leg's four geometries are one
element here: they share the leg's velocity and, in the isotropic mode, their drags
simply add; they are merged at their centre of volume. Each element's force is one
``applyExternalForce`` at its point, each spine body's viscous torque one
``applyExternalTorque``. All of it is computed element by element in plain floats,
matrix products included (see :meth:`Water._compute`).

Simplified against Webots: a box's projected areas, and a cylinder's immersed area, are
those of a level geometry (Webots cuts a tilted one exactly; the robot floats level
within a few degrees).
Nothing is added that Webots lacks: like ``dFluidDynamicsStep``, only buoyancy, drag
and viscous torque, as explicit forces (no damping of heave: a robot bobs at the
surface as it does in Webots). Not as in Webots: the forces are recomputed every
:data:`UPDATE_EVERY` physics steps rather than every one (0.220 against 0.223 BL/s),
and applied once for those steps, taken as one ``stepSimulation`` of as many substeps
(:meth:`Water.apply_hold`): a force's moment about its link's centre of mass is the
one at the start of the hold.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from functools import partial
from itertools import starmap

import numpy as np

from grader.world import robot_model as m
from grader.world.body_state import BodyState, read_body_state
from grader.world.bullet import pb
from grader.world.robot_urdf import foot_position, tibia_direction

#: Webots counts a partly immersed cylinder's projected areas only within 0.001 rad of
#: upright (``sin theta < 0.001`` in ``immersion_revolution_data.cpp``)
_UPRIGHT_COS = math.sqrt(1.0 - 0.001**2)
_exhaust = partial(deque, maxlen=0)  # runs an iterator to its end, keeps nothing
GRAVITY = 9.81
#: Physics steps between two computations of the water's forces (held in between).
UPDATE_EVERY = 2


@dataclass(frozen=True)
class Fluid:
    """Webots Fluid node of ``salamander.wbt``: still water, surface at ``level``."""

    level: float = 0.0
    density: float = 1000.0
    viscosity: float = 0.001


@dataclass
class HydroElements:
    """Static description of every geometry, as arrays (E = number of geometries)."""

    link: np.ndarray  # (E,) PyBullet link index (-1 = root)
    offset: np.ndarray  # (E, 3) geometry centre in the link frame
    half_extent: np.ndarray  # (E, 3) half-extents along the link frame's axes
    volume: np.ndarray  # (E,)
    #: (E, 3) c_i * A_i with A_i the full projected areas ("xyz-projection"; 0 for legs)
    coeff_area: np.ndarray
    #: (E,) 1 for a cylinder whose projected areas follow Webots' upright rule
    upright_rule: np.ndarray
    #: (E,) c_x * wetted surface ("immersed area" geometries; 0 for the spine)
    coeff_wet: np.ndarray
    viscous: np.ndarray  # (E,) k of the viscous torque
    #: (E,) immersed area / whole area = area_depth * fraction + area_base * (wet or not)
    area_depth: np.ndarray
    area_base: np.ndarray


def _along(axis: np.ndarray, length: float, radius: float) -> np.ndarray:
    """Half-extents, along the frame's axes, of a cylinder/capsule lying along ``axis``."""
    a = np.abs(axis / np.linalg.norm(axis))
    return a * (length / 2) + radius * np.sqrt(np.maximum(1.0 - a * a, 0.0))


def build_elements(link_index: dict[str, int]) -> HydroElements:
    rows: list[tuple] = []  # the fields of HydroElements, in order, per element
    for body in m.SPINE:
        s, hydro = body.shape, body.hydro
        assert hydro.projected, "spine bodies use Webots' xyz-projection"
        link = link_index[body.name]
        c = np.array(hydro.drag)
        r, h = s.cylinder_radius, s.cylinder_height
        bx, by, bz = s.box_size
        box_area = 2 * (by * bz + bx * bz + bx * by)
        rows.append((link, (s.box_offset_x, 0.0, 0.0), (bx / 2, by / 2, bz / 2), bx * by * bz,
                     c * np.array([by * bz, bx * bz, bx * by]), 0.0, 0.0,
                     hydro.viscous_torque, (by * bz + bx * bz) / box_area, bx * by / box_area))
        # a cylinder wet to depth d: its bottom disc and side, 2 pi r (r + d), over the whole
        rows.append((link, (0.0, 0.0, 0.0), (r, r, h / 2), math.pi * r * r * h,
                     c * np.array([r * h, r * h, math.pi * r * r]), 1.0, 0.0,
                     hydro.viscous_torque, h / (r + h), r / (r + h)))
    leg = m.LEG
    r = leg.femur_radius
    for mount in m.LEGS:
        link = link_index[f"leg_{mount.motor[-1]}"]
        side = mount.side
        femur = np.array([0.0, side, 0.0])
        knee = femur * leg.femur_length
        tibia = np.array(tibia_direction(side))
        geoms = (  # (hydro, centre, half-extents, volume, wetted surface)
            (m.FEMUR_HYDRO, femur * leg.hip_at, _along(femur, leg.hip_length, leg.hip_radius),
             math.pi * leg.hip_radius**2 * leg.hip_length,
             2 * math.pi * leg.hip_radius * (leg.hip_radius + leg.hip_length)),
            (m.FEMUR_HYDRO, femur * leg.femur_capsule_at,
             _along(femur, leg.femur_capsule_length + 2 * r, r),
             math.pi * r * r * (leg.femur_capsule_length + 4 * r / 3),
             2 * math.pi * r * (leg.femur_capsule_length + 2 * r)),
            (m.TIBIA_HYDRO, knee + tibia * leg.tibia_capsule_at,
             _along(tibia, leg.tibia_capsule_length + 2 * r, r),
             math.pi * r * r * (leg.tibia_capsule_length + 4 * r / 3),
             2 * math.pi * r * (leg.tibia_capsule_length + 2 * r)),
            (m.TIBIA_HYDRO, np.array(foot_position(side)), np.full(3, leg.foot_radius),
             math.pi * leg.foot_radius**2 * leg.foot_thickness,
             2 * math.pi * leg.foot_radius * (leg.foot_radius + leg.foot_thickness)),
        )
        # One element per leg: its geometries share the leg's velocity and, in the
        # isotropic "immersed area" mode, their drags just add up; they are merged at
        # their centre of volume, with the leg's whole vertical extent (the legs hang
        # below the body, almost always wholly under water or wholly out).
        assert not any(g[0].projected for g in geoms), "legs use Webots' immersed area"
        volumes = np.array([g[3] for g in geoms])
        centres = np.array([g[1] for g in geoms])
        centre = volumes @ centres / volumes.sum()
        half = np.max([np.abs(g[1] - centre) + g[2] for g in geoms], axis=0)
        rows.append((link, tuple(centre), tuple(half), float(volumes.sum()), np.zeros(3),
                     0.0, sum(g[0].drag[0] * g[4] for g in geoms), 0.0, 0.0, 0.0))
    cols = list(zip(*rows, strict=True))
    return HydroElements(
        link=np.array(cols[0]), offset=np.array(cols[1], dtype=float),
        half_extent=np.array(cols[2], dtype=float), volume=np.array(cols[3]),
        coeff_area=np.array(cols[4]), upright_rule=np.array(cols[5]),
        coeff_wet=np.array(cols[6]), viscous=np.array(cols[7]), area_depth=np.array(cols[8]),
        area_base=np.array(cols[9]),
    )


class Water:
    """Applies the water's forces to one robot before each physics step.

    The per-step work is written for speed (it runs 125 times per simulated second):
    velocities are taken into each link's frame once, and everything that depends only
    on the robot's geometry is folded into constant arrays at construction.
    """

    def __init__(self, client: int, body_id: int, link_index: dict[str, int],
                 base_inertial: tuple[tuple[float, ...], tuple[float, ...]],
                 fluid: Fluid) -> None:
        """``base_inertial``: the root's centre of mass frame in the head frame."""
        self.client = client
        self.body_id = body_id
        self.fluid = fluid
        el = build_elements(link_index)
        self.elements = el
        # (sorted(set()) rather than np.unique, whose first call imports numpy.ma)
        self.links = np.array(sorted(set(el.link.tolist())))  # root (-1) first
        self._links_list = [int(i) for i in self.links]
        self._children = [i for i in self._links_list if i >= 0]
        self._row = np.searchsorted(self.links, el.link)
        self._n_links = len(self.links)
        self._links_e = [int(i) for i in el.link]
        #: the spine's geometries come first, two per body (box, cylinder), in order
        self._n_spine = 2 * len(m.SPINE)
        self._spine_links = self._links_e[0:self._n_spine:2]
        assert self._spine_links == self._links_e[1:self._n_spine:2]
        com_local = np.zeros((self._n_links, 3))
        for row, link in enumerate(self._links_list):
            com_local[row] = (base_inertial[0] if link == -1 else
                              pb.getDynamicsInfo(body_id, link, physicsClientId=client)[3])
        #: geometry centre relative to its link's centre of mass, link frame
        self._d_col = (el.offset - com_local[self._row])[:, :, None]
        #: the limbs' geometries come after the spine's
        self._first_limb = int(np.argmax(el.coeff_wet > 0))
        assert self._first_limb == self._n_spine
        assert np.all(el.coeff_wet[self._first_limb:] > 0)
        assert np.all(el.coeff_wet[:self._first_limb] == 0)
        assert np.all(el.viscous[self._n_spine:] == 0)  # the limbs have none
        rho = fluid.density
        spine = self._n_spine
        assert np.all(el.coeff_area[spine:] == 0)  # the limbs have no projected areas
        assert np.array_equal(self._row[0:spine:2], np.arange(len(m.SPINE)))
        assert np.array_equal(self._row[1:spine:2], np.arange(len(m.SPINE)))
        # per geometry: its centre from its link's centre of mass and its half-extents
        # (link frame), -rho c_i A_i, whether its projected areas always count (not a
        # cylinder), buoyancy when immersed, its immersed-area ratio's
        # terms; per limb: -rho c_x A_wet
        geometry = list(zip(*self._d_col[:, :, 0].T.tolist(), *el.half_extent.T.tolist(),
                            *(-(el.coeff_area * rho)).T.tolist(), (el.upright_rule == 0).tolist(),
                            (el.volume * rho * GRAVITY).tolist(),
                            el.area_depth.tolist(), el.area_base.tolist(), strict=True))
        neg_viscous = (-(el.viscous[0:spine:2] * fluid.viscosity)).tolist()
        #: per spine body: its row in :attr:`links`, its link, its two geometries (box,
        #: cylinder), -mu k of its viscous torque
        self._spine: list[tuple] = [
            (i, self._spine_links[i], (geometry[2 * i], geometry[2 * i + 1]), neg_viscous[i])
            for i in range(len(m.SPINE))]
        #: per limb (one geometry): its row, its link, then as a geometry, and -rho c_x A_wet
        self._limbs: list[tuple] = [
            (int(self._row[e]), self._links_e[e], *geometry[e][0:6], geometry[e][10],
             -float(el.coeff_wet[e] * rho)) for e in range(spine, len(self._links_e))]
        self._base_to_head = pb.invertTransform(*base_inertial)
        self._level = fluid.level
        self._tick = -1
        #: argument tuples of the applyExternalForce / applyExternalTorque calls to repeat
        self._force_calls: list[tuple] = []
        self._torque_calls: list[tuple] = []

    def apply(self, state: BodyState | None = None) -> None:
        """Apply the water's forces for the coming physics step.

        They are recomputed every :data:`UPDATE_EVERY` physics steps (every 8 ms) and
        held in between, like a zero-order hold: the fastest water time scale here,
        a segment's lateral drag, is ~20 ms, and the hold halves the cost of water,
        which was two thirds of the whole loop. ``state``: the robot's state as read
        since the last physics step (a :class:`BodyState`), if the caller has it.
        """
        self._tick += 1
        if self._tick % UPDATE_EVERY:
            self._reapply()
            return
        self._compute(state)
        self._reapply()

    def steps_to_hold(self) -> int:
        """Physics steps until the next hold starts (0: the next step starts one)."""
        return -(self._tick + 1) % UPDATE_EVERY

    def apply_hold(self, state: BodyState | None = None) -> None:
        """At the start of a hold (every :data:`UPDATE_EVERY` physics steps): compute the
        forces and apply them once for the whole hold, which the caller then takes as
        one ``stepSimulation`` of :data:`UPDATE_EVERY` substeps (Bullet clears external
        forces after the call, not between its substeps)."""
        if self.steps_to_hold():
            raise RuntimeError("a hold of the water's forces starts every "
                               f"{UPDATE_EVERY} physics steps, not within one")
        self._tick += UPDATE_EVERY
        self._compute(state)
        self._reapply()

    def held_forces(self) -> list[tuple[int, list[float], list[float]]]:
        """(link, force, world point) of each wet geometry, as last computed."""
        return [(call[1], call[2], call[3]) for call in self._force_calls]

    def compute_now(self) -> None:
        """Recompute the forces from the current state (the next :meth:`apply` holds
        them or replaces them, as its cadence says)."""
        self._compute()

    def _reapply(self) -> None:
        # (a C-level loop: ~26 calls a physics step, and a Python for loop's own
        # overhead was a quarter of their cost)
        _exhaust(starmap(pb.applyExternalForce, self._force_calls))
        _exhaust(starmap(pb.applyExternalTorque, self._torque_calls))

    def _compute(self, state: BodyState | None = None) -> None:
        """The force, point and torque of every wet geometry, as call arguments.

        The formulas of the module docstring, geometry by geometry in plain floats: on
        22 geometries a numpy call costs about what its arithmetic costs in Python, and
        converting PyBullet's tuples into arrays and the results back into lists costs
        more than the arithmetic (measured: the same formulas as numpy arrays over all
        geometries at once take 1.5 times as long). A dry geometry is skipped: it has no
        force, and adds nothing to its body's immersed area.
        """
        c, b = self.client, self.body_id
        if state is None:
            state = read_body_state(c, b, self._base_to_head, self._children)
        gm = pb.getMatrixFromQuaternion
        # per link: its centre of mass, velocity, angular velocity and rotation matrix
        frames = [(state.base_pos, state.base_lin, state.base_ang, gm(state.head_quat))]
        frames += [(s[0], s[6], s[7], gm(s[5])) for s in state.of_links(self._children)]
        level, world = self._level, pb.WORLD_FRAME
        force_calls: list[tuple] = []
        torque_calls: list[tuple] = []
        add_force = force_calls.append
        for row, link, geometries, neg_viscous in self._spine:
            (cx, cy, cz), (vx, vy, vz), omega, r = frames[row]
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
            # the body's velocity in its own frame (R^T v), squared with its sign
            ux = r00 * vx + r10 * vy + r20 * vz
            uy = r01 * vx + r11 * vy + r21 * vz
            uz = r02 * vx + r12 * vy + r22 * vz
            qx, qy, qz = ux * abs(ux), uy * abs(uy), uz * abs(uz)
            a0, a1, a2 = abs(r20), abs(r21), abs(r22)  # world z in the body frame
            upright = a2 > _UPRIGHT_COS
            ratio = 0.0  # immersed area over the whole, both geometries
            for (dx, dy, dz, hx, hy, hhz, ax, ay, az, always, buoy, depth,
                 base) in geometries:
                hz = a0 * hx + a1 * hy + a2 * hhz  # vertical half-extent
                pz = cz + (r20 * dx + r21 * dy + r22 * dz)
                frac = (level - pz + hz) / (hz + hz)  # immersed fraction
                if frac <= 0.0:
                    continue
                if frac >= 1.0:
                    frac, counted = 1.0, True
                else:  # a cylinder's areas count only within 0.001 rad of upright
                    counted = always or upright
                ratio += depth * frac + base
                lift = frac * buoy
                if counted:  # x and y scale with the depth, z is whole once wet
                    bx, by, bz = ax * qx * frac, ay * qy * frac, az * qz
                    force = [r00 * bx + r01 * by + r02 * bz, r10 * bx + r11 * by + r12 * bz,
                             r20 * bx + r21 * by + r22 * bz + lift]
                else:
                    force = [0.0, 0.0, lift]
                # at the centre of the immersed part: the slab below the surface
                add_force((b, link, force, [cx + (r00 * dx + r01 * dy + r02 * dz),
                                            cy + (r10 * dx + r11 * dy + r12 * dz),
                                            pz - (1.0 - frac) * hz], world, c))
            if ratio > 0.0:
                k = neg_viscous * ratio
                wx, wy, wz = omega
                torque_calls.append((b, link, [k * wx, k * wy, k * wz], world, c))
        for row, link, dx, dy, dz, hx, hy, hhz, buoy, neg_wet in self._limbs:
            (cx, cy, cz), (vx, vy, vz), _, r = frames[row]
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
            hz = abs(r20) * hx + abs(r21) * hy + abs(r22) * hhz
            pz = cz + (r20 * dx + r21 * dy + r22 * dz)
            frac = (level - pz + hz) / (hz + hz)
            if frac <= 0.0:
                continue
            if frac > 1.0:
                frac = 1.0
            # "immersed area": -rho c A_wet |v| v, isotropic
            k = neg_wet * frac * math.sqrt(vx * vx + vy * vy + vz * vz)
            add_force((b, link, [k * vx, k * vy, k * vz + frac * buoy],
                       [cx + (r00 * dx + r01 * dy + r02 * dz),
                        cy + (r10 * dx + r11 * dy + r12 * dz), pz - (1.0 - frac) * hz],
                       world, c))
        self._force_calls = force_calls
        self._torque_calls = torque_calls
