"""The robot's state as PyBullet reports it after a physics step, read once and shared.

After a control step the loop needs the head's pose for the eyes and the GPS, the
bodies' poses for the recording, and the water's next computation (right after the
motors are commanded, which moves nothing) needs the same poses and the velocities.
One :func:`read_body_state` answers all three: the same numbers they would each have
asked PyBullet for, asked once.
"""

from __future__ import annotations

from typing import NamedTuple

from grader.world.bullet import pb


class BodyState(NamedTuple):
    """(A named tuple: it is made 125 times a simulated second, and a tuple is cheap.)"""

    #: the root's centre of mass and orientation (PyBullet's base frame)
    base_pos: tuple[float, ...]
    base_quat: tuple[float, ...]
    #: the head's own frame (the root's link frame)
    head_pos: tuple[float, ...]
    head_quat: tuple[float, ...]
    base_lin: tuple[float, ...]
    base_ang: tuple[float, ...]
    #: the child links asked for, and ``getLinkStates`` of them with velocities
    links: list[int]
    states: tuple[tuple, ...]

    def of_links(self, links: list[int]) -> tuple[tuple, ...] | list[tuple]:
        """The ``getLinkStates`` rows of ``links`` (each one of :attr:`links`)."""
        if links is self.links or links == self.links:
            return self.states
        where = {link: row for row, link in enumerate(self.links)}
        return [self.states[where[link]] for link in links]


def read_body_state(client: int, body: int, to_head: tuple, links: list[int]) -> BodyState:
    """Read ``body``'s state; ``to_head``: the head frame in the base frame."""
    # (positional arguments: PyBullet parses keywords at a cost; cached forward
    # kinematics: right after a step PyBullet's link frames are current, checked equal
    # to the recomputed ones)
    pos, quat = pb.getBasePositionAndOrientation(body, client)
    head_pos, head_quat = pb.multiplyTransforms(pos, quat, *to_head, client)
    lin, ang = pb.getBaseVelocity(body, client)
    states = pb.getLinkStates(body, links, 1, 0, client)
    return BodyState(pos, quat, head_pos, head_quat, lin, ang, links, states)
