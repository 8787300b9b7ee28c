"""Write the salamander's URDF from the named parameters of :mod:`robot_model`.

A URDF (rather than ``createMultiBody``) keeps the frame conventions standard: joint
origins are given in the parent's link frame and inertials at their own origin, so
the proto's numbers go in unchanged. The text is generated once per process and
handed to PyBullet from where no controller can write (see :func:`urdf_path`): a
shared cache folder would let a file planted there change the world of every later run.
"""

from __future__ import annotations

import functools
import math
import os
import tempfile
from pathlib import Path

import numpy as np

from grader.world import robot_model as m

BODY_RGBA = "1 0.8 0.3 1"
LEG_RGBA = "0.2 0.2 0.2 1"


def quoteattr(text: str) -> str:
    """``text`` as a quoted XML attribute value. (Not xml.sax.saxutils.quoteattr: that
    module imports urllib and http.client, 25 ms of every run's start.)"""
    for char, entity in (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ('"', "&quot;")):
        text = text.replace(char, entity)
    return f'"{text}"'

def _fmt(*values: float) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def _geometry(kind: str, size: tuple[float, ...]) -> str:
    if kind == "box":
        return f'<box size="{_fmt(*size)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{size[0]:.9g}" length="{size[1]:.9g}"/>'
    if kind == "capsule":
        return f'<capsule radius="{size[0]:.9g}" length="{size[1]:.9g}"/>'
    if kind == "sphere":
        return f'<sphere radius="{size[0]:.9g}"/>'
    raise ValueError(kind)


def _shapes(parts: list[tuple[str, tuple[float, ...], tuple[float, ...], tuple[float, ...]]],
            rgba: str) -> str:
    out = []
    for kind, size, xyz, rpy in parts:
        origin = f'<origin xyz="{_fmt(*xyz)}" rpy="{_fmt(*rpy)}"/>'
        geom = _geometry(kind, size)
        out.append(f"    <visual>{origin}<geometry>{geom}</geometry>"
                   f'<material name="c{rgba.replace(" ", "_")}"><color rgba="{rgba}"/></material>'
                   "</visual>")
        out.append(f"    <collision>{origin}<geometry>{geom}</geometry></collision>")
    return "\n".join(out)


def _inertial(mass: float, com: tuple[float, float, float],
              inertia: tuple[float, float, float, float, float, float]) -> str:
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    return (f'    <inertial><origin xyz="{_fmt(*com)}" rpy="0 0 0"/><mass value="{mass:.9g}"/>'
            f'<inertia ixx="{ixx:.9g}" iyy="{iyy:.9g}" izz="{izz:.9g}" '
            f'ixy="{ixy:.9g}" ixz="{ixz:.9g}" iyz="{iyz:.9g}"/></inertial>')


def _segment_link(body: m.SpineBody) -> str:
    s = body.shape
    parts = [
        ("cylinder", (s.cylinder_radius, s.cylinder_height), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
        ("box", s.box_size, (s.box_offset_x, 0.0, 0.0), (0.0, 0.0, 0.0)),
    ]
    return (f"  <link name={quoteattr(body.name)}>\n{_inertial(s.mass, s.com, s.inertia)}\n"
            f"{_shapes(parts, BODY_RGBA)}\n  </link>")


def tibia_direction(side: int) -> tuple[float, float, float]:
    """Unit vector of the tibia in the leg frame at joint angle 0: down and outward (the
    proto's frame: Webots' leg angle 0 points the leg down)."""
    bend = m.LEG.tibia_bend
    return (0.0, side * math.cos(bend), -math.sin(bend))


def foot_position(side: int) -> tuple[float, float, float]:
    """Centre of the foot disc in the leg frame at joint angle 0."""
    leg = m.LEG
    d = tibia_direction(side)
    return (leg.tibia_length * d[0], side * leg.femur_length + leg.tibia_length * d[1], 0.0)


def _rotation(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    """Rotation matrix of ``angle`` about ``axis`` (Rodrigues), as a VRML rotation."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def _tensor(i: tuple[float, float, float, float, float, float]) -> np.ndarray:
    ixx, iyy, izz, ixy, ixz, iyz = i
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def leg_inertial(side: int) -> tuple[float, tuple[float, float, float],
                                     tuple[float, float, float, float, float, float]]:
    """Mass, centre of mass and inertia (about it) of a leg link, in its URDF frame.

    The proto's femur and tibia are two solids fixed together: their ``centerOfMass``
    and ``inertiaMatrix`` are taken from each solid's frame into the leg frame here
    and combined (parallel axis theorem). The leg frame is the proto's: at angle 0
    the leg points down.
    """
    leg = m.LEG
    # the proto's right legs: centres of mass with y negated, the femur's iyz negated
    # (its ixy is 0), the tibia's inertia the same as on the left
    mirror = np.diag([1.0, float(side), 1.0])
    rot = leg.femur_rotation_left if side > 0 else leg.femur_rotation_right
    femur = _rotation(rot[:3], rot[3])
    tibia = femur @ _rotation((0.0, 0.0, 1.0), leg.tibia_rotation_z)
    knee = femur @ np.array([-side * leg.tibia_offset, 0.0, 0.0])
    parts = [
        (leg.femur_mass, femur @ (mirror @ leg.femur_com),
         femur @ (mirror @ _tensor(leg.femur_inertia) @ mirror) @ femur.T),
        (leg.tibia_mass, knee + tibia @ (mirror @ leg.tibia_com),
         tibia @ _tensor(leg.tibia_inertia) @ tibia.T),
    ]
    mass = sum(p[0] for p in parts)
    com = sum(p[0] * p[1] for p in parts) / mass
    total = np.zeros((3, 3))
    for part_mass, part_com, part_inertia in parts:
        d = part_com - com
        total += part_inertia + part_mass * (d @ d * np.eye(3) - np.outer(d, d))
    inertia = (total[0, 0], total[1, 1], total[2, 2], total[0, 1], total[0, 2], total[1, 2])
    return mass, (float(com[0]), float(com[1]), float(com[2])), tuple(float(v) for v in inertia)


def _leg_link(name: str, side: int) -> str:
    leg = m.LEG
    d = tibia_direction(side)
    knee = (0.0, side * leg.femur_length, 0.0)
    tibia_mid = tuple(k + 0.5 * leg.tibia_length * di for k, di in zip(knee, d, strict=True))
    # capsules lie along their frame's z: point z along the limb
    femur_rpy = (-side * math.pi / 2, 0.0, 0.0)
    tibia_rpy = (0.0, math.acos(d[2]), math.atan2(d[1], d[0]))
    parts = [
        ("capsule", (leg.femur_radius, leg.femur_length - 2 * leg.femur_radius),
         (0.0, side * leg.femur_length / 2, 0.0), femur_rpy),
        ("capsule", (leg.tibia_radius, leg.tibia_length - 2 * leg.tibia_radius), tibia_mid,
         tibia_rpy),
        # the disc's axis along z in the leg frame: vertical when the leg points down
        ("cylinder", (leg.foot_radius, leg.foot_thickness), foot_position(side),
         (0.0, 0.0, 0.0)),
    ]
    mass, com, inertia = leg_inertial(side)
    return (f"  <link name={quoteattr(name)}>\n{_inertial(mass, com, inertia)}\n"
            f"{_shapes(parts, LEG_RGBA)}\n  </link>")


def _joint(name: str, kind: str, parent: str, child: str, xyz: tuple[float, float, float],
           axis: tuple[float, float, float] = (0.0, 0.0, 1.0), limit: str = "") -> str:
    return (f"  <joint name={quoteattr(name)} type={quoteattr(kind)}>"
            f"<parent link={quoteattr(parent)}/>"
            f"<child link={quoteattr(child)}/><origin xyz=\"{_fmt(*xyz)}\" rpy=\"0 0 0\"/>"
            f"<axis xyz=\"{_fmt(*axis)}\"/>{limit}</joint>")


def urdf_text() -> str:
    """The whole robot as URDF text (deterministic for given parameters)."""
    parts = ['<?xml version="1.0"?>', '<robot name="salamander">']
    parts.append(_segment_link(m.SPINE[0]))
    for prev, body in zip(m.SPINE, m.SPINE[1:], strict=False):
        parts.append(_segment_link(body))
        if body.motor is None:
            parts.append(_joint(f"{prev.name}_{body.name}", "fixed", prev.name, body.name,
                                (body.offset_x, 0.0, 0.0)))
        else:
            lim = m.BODY_JOINT_LIMIT
            limit = (f'<limit lower="{-lim}" upper="{lim}" effort="{m.MAX_TORQUE}" '
                     f'velocity="{m.BODY_MAX_VELOCITY}"/>')
            parts.append(_joint(body.motor, "revolute", prev.name, body.name,
                                (body.offset_x, 0.0, 0.0), (0.0, 0.0, 1.0), limit))
    for mount in m.LEGS:
        link = f"leg_{mount.motor[-1]}"
        parts.append(_leg_link(link, mount.side))
        limit = f'<limit effort="{m.MAX_TORQUE}" velocity="{m.LEG_MAX_VELOCITY}"/>'
        parts.append(_joint(mount.motor, "continuous", mount.body, link,
                            (m.LEG.hinge_x, mount.side * m.LEG.hinge_y, 0.0), (0.0, -1.0, 0.0),
                            limit))
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


@functools.lru_cache(maxsize=1)
def urdf_path() -> Path:
    """A path to the URDF that nothing but this process wrote, and nothing can change.

    On Linux, a sealed in-memory file of this process (``memfd``, sealed against writes,
    growing and shrinking: not even a process that can open ``/proc/<pid>/fd`` can change
    it), named by ``/proc/self/fd/N``; processes forked from this one inherit it. Where
    there is no ``memfd``, a file in a new private folder (mode 0700) of this process;
    its content is checked on every call.
    """
    data = urdf_text().encode()
    if hasattr(os, "memfd_create") and os.path.isdir("/proc/self/fd"):
        import fcntl

        fd = os.memfd_create("salamander.urdf", os.MFD_ALLOW_SEALING)
        os.write(fd, data)
        fcntl.fcntl(fd, fcntl.F_ADD_SEALS, fcntl.F_SEAL_WRITE | fcntl.F_SEAL_GROW
                    | fcntl.F_SEAL_SHRINK | fcntl.F_SEAL_SEAL)
        return Path(f"/proc/self/fd/{fd}")
    return _private_file(data)


def _private_file(data: bytes) -> Path:
    folder = Path(tempfile.mkdtemp(prefix="salamander-urdf-"))
    path = folder / "salamander.urdf"
    path.write_bytes(data)
    return path
