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
``applyExternalTorque``. The three matrix products (velocities into the body frames,
the geometries' centres and their forces into the world) are numpy's, the rest plain
floats element by element (see :meth:`Water._compute`).

Simplified against Webots: a box's projected areas, and a cylinder's immersed area, are
those of a level geometry (Webots cuts a tilted one exactly; the robot floats level
within a few degrees).
Not in Webots at all: :attr:`Fluid.heave_damping` (see there), and the forces are
recomputed every :data:`UPDATE_EVERY` physics steps rather than every one (0.220 against
0.223 BL/s).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from functools import partial
from itertools import chain, repeat, starmap

import numpy as np

from grader.world import robot_model as m
from grader.world.body_state import BodyState, read_body_state
from grader.world.bullet import pb
from grader.world.robot_urdf import foot_position, tibia_direction

#: Webots counts a partly immersed cylinder's projected areas only within 0.001 rad of
#: upright (``sin theta < 0.001`` in ``immersion_revolution_data.cpp``)
_UPRIGHT_COS = math.sqrt(1.0 - 0.001**2)
_exhaust = partial(deque, maxlen=0)
_chain = chain.from_iterable  # runs an iterator to its end, keeps nothing
GRAVITY = 9.81
#: Physics steps between two computations of the water's forces (held in between).
UPDATE_EVERY = 2


@dataclass(frozen=True)
class Fluid:
    """Webots Fluid node of ``salamander.wbt``: still water, surface at ``level``."""

    level: float = 0.0
    density: float = 1000.0
    viscosity: float = 0.001
    #: Linear damping of vertical motion at the surface, per unit of waterplane area
    #: and of density (m/s). Not in Webots' model: a floating body loses heave energy
    #: by making waves, which neither Webots nor this model simulates, and without it
    #: the robot bobs at its heave resonance (~3 Hz) whenever the legs flick round.
    #: Webots' own solver damps that bobbing numerically; this term does it openly.
    heave_damping: float = 1.2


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
    waterplane: np.ndarray  # (E,) area seen from above (spine bodies; 0 for limbs)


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
                     hydro.viscous_torque, (by * bz + bx * bz) / box_area, bx * by / box_area,
                     bx * by))
        # a cylinder wet to depth d: its bottom disc and side, 2 pi r (r + d), over the whole
        rows.append((link, (0.0, 0.0, 0.0), (r, r, h / 2), math.pi * r * r * h,
                     c * np.array([r * h, r * h, math.pi * r * r]), 1.0, 0.0,
                     hydro.viscous_torque, h / (r + h), r / (r + h), 0.5 * math.pi * r * r))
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
                     0.0, sum(g[0].drag[0] * g[4] for g in geoms), 0.0, 0.0, 0.0, 0.0))
    cols = list(zip(*rows, strict=True))
    return HydroElements(
        link=np.array(cols[0]), offset=np.array(cols[1], dtype=float),
        half_extent=np.array(cols[2], dtype=float), volume=np.array(cols[3]),
        coeff_area=np.array(cols[4]), upright_rule=np.array(cols[5]),
        coeff_wet=np.array(cols[6]), viscous=np.array(cols[7]), area_depth=np.array(cols[8]),
        area_base=np.array(cols[9]), waterplane=np.array(cols[10]),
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
        rows = self._row.tolist()
        #: per link (each once, in the order of its geometries): its row, and per
        #: geometry its half-extents, -rho c_i A_i, whether its projected areas always
        #: count (not a cylinder), buoyancy when immersed, heave damping, -rho c_x A_wet
        geometry = list(zip(*el.half_extent.T.tolist(), *(-(el.coeff_area * rho)).T.tolist(),
                            (el.upright_rule == 0).tolist(), (el.volume * rho * GRAVITY).tolist(),
                            (fluid.heave_damping * rho * el.waterplane).tolist(),
                            (-(el.coeff_wet * rho)).tolist(), strict=True))
        self._by_link: list[tuple[int, list[tuple]]] = []
        for e, row in enumerate(rows):
            if not self._by_link or self._by_link[-1][0] != row:
                self._by_link.append((row, []))
            self._by_link[-1][1].append(geometry[e])
        assert len({row for row, _ in self._by_link}) == len(self._by_link)
        #: per spine body: -mu k, its box's and cylinder's area ratios, its link's row
        spine = self._n_spine
        self._viscous = list(zip((-(el.viscous[0:spine:2] * fluid.viscosity)).tolist(),
                                 el.area_depth[0:spine:2].tolist(),
                                 el.area_base[0:spine:2].tolist(),
                                 el.area_depth[1:spine:2].tolist(),
                                 el.area_base[1:spine:2].tolist(), rows[0:spine:2],
                                 strict=True))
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
        """The forces, torques and points of every wet geometry, as call arguments.

        Numpy does the three matrix products only (BLAS computes them with fused
        multiply-adds, which plain Python cannot reproduce bit for bit); the rest is
        plain floats, element by element, the same operations in the same order as
        the vectorised formulas in the module docstring, because on 22 elements a
        numpy call costs more than the arithmetic it does.
        """
        c, b = self.client, self.body_id
        if state is None:
            state = read_body_state(c, b, self._base_to_head, self._children)
        links_states = state.of_links(self._children)
        gm = pb.getMatrixFromQuaternion
        parts = [state.base_lin, gm(state.head_quat)]  # per link: v, then R by rows
        for s in links_states:
            parts += (s[6], gm(s[5]))
        per_link = np.fromiter(_chain(parts), float, 12 * self._n_links)
        per_link = per_link.reshape(self._n_links, 12)
        rot_link = per_link[:, 3:12].reshape(-1, 3, 3)
        v_body = (per_link[:, None, 0:3] @ rot_link)[:, 0, :].tolist()  # R^T v, body frame
        up = rot_link[:, 2, :].tolist()  # world z in each body's frame
        rot = rot_link[self._row]  # each geometry's
        offset = (rot @ self._d_col)[:, :, 0].tolist()  # R d: from the centre of mass
        coms = [state.base_pos, *[s[0] for s in links_states]]
        vels = [state.base_lin, *[s[6] for s in links_states]]
        level = self._level
        fracs, points, f_body, lift, drag = [], [], [], [], []
        offsets = iter(offset)
        for row, geometries in self._by_link:  # each link once, its geometries in order
            ux, uy, uz = up[row]
            aux, auy, auz = abs(ux), abs(uy), abs(uz)
            upright = auz > _UPRIGHT_COS
            cx, cy, cz = coms[row]
            vx, vy, vz = v_body[row]
            avx, avy, avz = abs(vx), abs(vy), abs(vz)
            wx, wy, wz = vels[row]
            for hx, hy, hhz, ax, ay, az, always, buoy, heave, neg_cw_rho in geometries:
                hz = aux * hx + auy * hy + auz * hhz  # vertical half-extent
                ox, oy, oz = next(offsets)
                pz = cz + oz
                frac = (level - pz + hz) / (hz + hz)  # immersed fraction, as numpy's
                frac = frac if frac >= 0.0 else 0.0  # np.maximum(x, 0)
                frac = frac if frac <= 1.0 else 1.0  # np.minimum(x, 1)
                wet = 1.0 if frac > 0.0 else frac  # np.ceil on [0, 1]
                # projected areas: x and y scale with the depth, z is whole once wet; a
                # cylinder's count only fully immersed or within 0.001 rad of upright
                counted = 1.0 if (always or frac >= 1.0 or upright) else 0.0
                cf, cw = counted * frac, counted * wet
                f_body += (ax * vx * avx * cf, ay * vy * avy * cf, az * vz * avz * cw)
                fracs.append(frac)
                # at the centre of the immersed part: the slab below the surface
                points.append([cx + ox, cy + oy, pz - (1.0 - frac) * hz])
                lift.append(frac * (buoy - heave * wz))
                if neg_cw_rho:  # "immersed area" (the legs): -c A |v| v, isotropic
                    k = neg_cw_rho * frac * math.sqrt(wx * wx + wy * wy + wz * wz)
                    drag.append((k * wx, k * wy, k * wz))
        f_world = np.fromiter(f_body, float, len(f_body)).reshape(-1, 3, 1)
        forces = (rot @ f_world)[:, :, 0].tolist()
        for force, fz in zip(forces, lift, strict=True):
            force[2] += fz
        for force, (dx, dy, dz) in zip(forces[self._first_limb:], drag, strict=True):
            force[0] += dx  # (the projected drag of a leg is zero: its coefficients are)
            force[1] += dy
            force[2] += dz
        # viscous torque, per body: its two geometries share k and omega; the ratio of
        # the immersed area to the whole, ``area_depth * frac + area_base * wet``
        torques, wet_body = [], []
        for i, (nv, depth_box, base_box, depth_cyl, base_cyl, row) in enumerate(self._viscous):
            f_box, f_cyl = fracs[2 * i], fracs[2 * i + 1]
            ratio = ((depth_box * f_box + base_box * (1.0 if f_box > 0.0 else f_box))
                     + (depth_cyl * f_cyl + base_cyl * (1.0 if f_cyl > 0.0 else f_cyl)))
            wx, wy, wz = (state.base_ang if row == 0 else links_states[row - 1][7])
            k = nv * ratio
            torques.append([k * wx, k * wy, k * wz])
            wet_body.append(ratio)
        links, world = self._links_e, pb.WORLD_FRAME
        if min(fracs) > 0.0:  # swimming: everything is wet
            self._force_calls = list(zip(repeat(b), links, forces, points, repeat(world),
                                         repeat(c)))
            self._torque_calls = list(zip(repeat(b), self._spine_links, torques,
                                          repeat(world), repeat(c)))
        else:
            self._force_calls = [(b, links[e], forces[e], points[e], world, c)
                                 for e, f in enumerate(fracs) if f > 0.0]
            self._torque_calls = [(b, link, torques[i], world, c)
                                  for i, link in enumerate(self._spine_links) if wet_body[i] > 0.0]
