"""Water: Webots' Fluid + ImmersionProperties model, for all bodies at once.

For every "hydro element" (a spine body, a femur, a tibia) and every physics step:

- drag in the element's own frame, axis by axis, ``F_i = -sign(v_i) rho c_i A_i v_i^2``
  (Webots writes no 1/2), ``A_i`` the area projected on the plane normal to axis i,
  scaled by the immersed fraction;
- viscous torque ``-mu k omega``, scaled by the immersed fraction;
- buoyancy ``rho g V_immersed``, straight up.

The immersed fraction comes from the element's vertical extent in the world (its
half-extents projected on z) against the surface height. Buoyancy acts at the centre
of the immersed part; in this model that centre lies on the vertical through the
element's centre, and a vertical force has the same moment anywhere along its line,
so drag and buoyancy are summed and applied at the element's centre in one call.

Everything is numpy over all elements; the only per-link Python work is the
``applyExternalForce`` / ``applyExternalTorque`` calls PyBullet requires (forces last
one step, as in FARMS), and links that are out of the water get none.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from functools import partial
from itertools import chain, starmap

import numpy as np

from grader.world import robot_model as m
from grader.world.bullet import pb
from grader.world.robot_urdf import foot_position, tibia_direction

_chain = chain.from_iterable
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
    #: Linear damping of vertical motion at the surface, per unit of waterplane area
    #: and of density (m/s). Not in Webots' model: a floating body loses heave energy
    #: by making waves, which neither Webots nor this model simulates, and without it
    #: the robot bobs at its heave resonance (~3 Hz) whenever the legs flick round.
    #: Webots' own solver damps that bobbing numerically; this term does it openly.
    heave_damping: float = 1.2


@dataclass
class HydroElements:
    """Static description of every element, as arrays (E = number of elements)."""

    link: np.ndarray  # (E,) PyBullet link index (-1 = root)
    rotation: np.ndarray  # (E, 3, 3) element frame in link frame
    offset: np.ndarray  # (E, 3) element centre in link frame
    coeff_area: np.ndarray  # (E, 3) c_i * A_i
    volume: np.ndarray  # (E,)
    half_extent: np.ndarray  # (E, 3) half-extents in the element frame
    viscous: np.ndarray  # (E,) k of the viscous torque
    waterplane: np.ndarray  # (E,) area seen from above (spine bodies; 0 for limbs)


def _limb_frame(axis: np.ndarray, hinge: np.ndarray) -> np.ndarray:
    """Columns x (along the limb), y (across it, in the plane with the hinge), z (sweep)."""
    x = axis / np.linalg.norm(axis)
    z = np.cross(hinge, x)
    if np.linalg.norm(z) < 1e-9:  # limb along the hinge axis (the femur)
        z = np.array([0.0, 0.0, 1.0])
    z /= np.linalg.norm(z)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def build_elements(link_index: dict[str, int]) -> HydroElements:
    links, rots, offsets, ca, vols, halves, visc, plane = [], [], [], [], [], [], [], []
    for body in m.SPINE:
        s = body.shape
        v_cyl = math.pi * s.cylinder_radius**2 * s.cylinder_height
        v_box = float(np.prod(s.box_size))
        centre_x = v_box * s.box_offset_x / (v_cyl + v_box)
        length = s.box_size[0] + s.cylinder_radius
        links.append(link_index[body.name])
        rots.append(np.eye(3))
        offsets.append([centre_x, 0.0, 0.0])
        ca.append(np.array(body.hydro.drag) * np.array(s.projected_areas))
        vols.append(s.volume)
        halves.append([length / 2, s.box_size[1] / 2, s.height / 2])
        visc.append(body.hydro.viscous_torque)
        plane.append(s.projected_areas[2])
    leg = m.LEG
    hinge = np.array([0.0, -1.0, 0.0])
    for mount in m.LEGS:
        link = link_index[f"leg_{mount.motor[-1]}"]
        side = mount.side
        femur_axis = np.array([0.0, side, 0.0])
        knee = femur_axis * leg.femur_length
        tib = np.array(tibia_direction(side))
        foot = np.array(foot_position(side))
        for hydro, axis, centre, length, radius in (
            (m.FEMUR_HYDRO, femur_axis, knee / 2, leg.femur_length, leg.femur_radius),
            (m.TIBIA_HYDRO, tib, (knee + foot) / 2, leg.tibia_length, leg.tibia_radius),
        ):
            links.append(link)
            rots.append(_limb_frame(axis, hinge))
            offsets.append(centre)
            areas = np.array([math.pi * radius**2, 2 * radius * length, 2 * radius * length])
            ca.append(np.array(hydro.drag) * areas)
            vols.append(math.pi * radius**2 * length)
            halves.append([length / 2, radius, radius])
            visc.append(hydro.viscous_torque)
            plane.append(0.0)
    return HydroElements(
        link=np.array(links), rotation=np.array(rots), offset=np.array(offsets),
        coeff_area=np.array(ca), volume=np.array(vols), half_extent=np.array(halves),
        viscous=np.array(visc), waterplane=np.array(plane),
    )


class Water:
    """Applies the water's forces to one robot before each physics step.

    The per-step work is written for speed (it runs 250 times per simulated second):
    velocities are taken into each link's frame once, and everything that depends only
    on the robot's geometry (element offsets from the centre of mass, limb frames,
    the cross-product matrices) is folded into constant arrays at construction.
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
        self._children = [int(i) for i in self.links if i >= 0]
        self._row = np.searchsorted(self.links, el.link)
        self._n_links = len(self.links)
        # centre of mass of each element's link, in that link's frame
        com_local = np.zeros((len(el.link), 3))
        for e, link in enumerate(el.link):
            if link == -1:
                com_local[e] = base_inertial[0]
            else:
                info = pb.getDynamicsInfo(body_id, int(link), physicsClientId=client)
                com_local[e] = info[3]
        #: element centre relative to its link's centre of mass, link frame
        self._d = el.offset - com_local
        rel_t = np.transpose(el.rotation, (0, 2, 1))  # link frame -> element frame
        skew = np.zeros((len(el.link), 3, 3))
        d = self._d
        skew[:, 0, 1], skew[:, 0, 2], skew[:, 1, 2] = -d[:, 2], d[:, 1], -d[:, 0]
        skew[:, 1, 0], skew[:, 2, 0], skew[:, 2, 1] = d[:, 2], -d[:, 1], d[:, 0]
        # element velocity (element frame) = Rel^T (v_link + w_link x d) = M @ [v; w]
        self._m = np.concatenate([rel_t, rel_t @ -skew], axis=2)  # (E, 3, 6)
        self._rel = el.rotation
        self._d_col = self._d[:, :, None]
        self._neg_ca_rho = -(el.coeff_area * fluid.density)
        self._buoy = el.volume * fluid.density * GRAVITY
        self._neg_visc = -(el.viscous * fluid.viscosity)
        self._half = el.half_extent
        self._heave = fluid.heave_damping * fluid.density * el.waterplane
        self._links_e = [int(i) for i in el.link]
        self._base_to_head = pb.invertTransform(*base_inertial)
        self._has_torque_list = (el.viscous > 0.0).tolist()
        self._tick = -1
        #: argument tuples of the applyExternalForce / applyExternalTorque calls to repeat
        self._force_calls: list[tuple] = []
        self._torque_calls: list[tuple] = []

    def apply(self) -> None:
        """Apply the water's forces for the coming physics step.

        They are recomputed every :data:`UPDATE_EVERY` physics steps (every 8 ms) and
        held in between, like a zero-order hold: the fastest water time scale here,
        a segment's lateral drag, is ~20 ms, and the hold halves the cost of water,
        which was two thirds of the whole loop.
        """
        self._tick += 1
        if self._tick % UPDATE_EVERY:
            self._reapply()
            return
        self._compute()
        self._reapply()

    def _reapply(self) -> None:
        # (a C-level loop: ~26 calls a physics step, and a Python for loop's own
        # overhead was a quarter of their cost)
        _exhaust(starmap(pb.applyExternalForce, self._force_calls))
        _exhaust(starmap(pb.applyExternalTorque, self._torque_calls))

    def _compute(self) -> None:
        c, b = self.client, self.body_id
        # (positional arguments: PyBullet parses keywords at a cost, 4 calls per element
        # per step; one flat fromiter: nested lists cost more to convert than the maths)
        pos, quat = pb.getBasePositionAndOrientation(b, c)
        _, quat = pb.multiplyTransforms(pos, quat, *self._base_to_head, c)  # head frame axes
        lin, ang = pb.getBaseVelocity(b, c)
        states = pb.getLinkStates(b, self._children, 1, 0, c)  # with velocities, cached FK
        gm = pb.getMatrixFromQuaternion
        parts = [pos, lin, ang, gm(quat)]
        for s in states:
            parts += (s[0], s[6], s[7], gm(s[5]))
        per_link = np.fromiter(_chain(parts), float, 18 * self._n_links)
        flat = per_link.reshape(self._n_links, 18)[self._row]  # (E, 18): com, v, w, R by rows
        rot = flat[:, 9:18].reshape(-1, 3, 3)
        # (matmul rather than einsum: the same sums, a third of the call overhead)
        local = (flat[:, 3:9].reshape(-1, 2, 3) @ rot).reshape(-1, 6)  # R^T v, R^T w
        vel = (self._m @ local[:, :, None])[:, :, 0]  # element velocity, element frame
        frame = rot @ self._rel  # element axes in the world
        up_el = frame[:, 2, :]  # world z in the element frame
        centre = flat[:, 0:3] + (rot @ self._d_col)[:, :, 0]
        # (bare ufuncs rather than np.clip / .sum / flatnonzero: their Python wrappers
        # cost more than the arithmetic on arrays this small)
        add_rows = np.add.reduce
        hz = add_rows(np.abs(up_el) * self._half, axis=1)
        frac = np.minimum(np.maximum((self.fluid.level - centre[:, 2] + hz) / (2.0 * hz), 0.0),
                          1.0)
        wet = frac.nonzero()[0].tolist()
        if not wet:
            self._force_calls, self._torque_calls = [], []
            return
        f_el = self._neg_ca_rho * vel * np.abs(vel) * frac[:, None]
        force = (frame @ f_el[:, :, None])[:, :, 0]
        vz = add_rows(up_el * vel, axis=1)  # vertical velocity of each centre
        force[:, 2] += frac * (self._buoy - self._heave * vz)
        torque = (self._neg_visc * frac)[:, None] * flat[:, 6:9]
        # PyBullet's LINK_FRAME point for multibody links is not the centre of mass
        # frame one would expect; world-frame forces at world points are unambiguous.
        forces, torques, centres = force.tolist(), torque.tolist(), centre.tolist()
        links, has_torque, world = self._links_e, self._has_torque_list, pb.WORLD_FRAME
        self._force_calls = [(b, links[e], forces[e], centres[e], world, c) for e in wet]
        self._torque_calls = [(b, links[e], torques[e], world, c)
                              for e in wet if has_torque[e]]
