"""Contacts as Webots makes them: its ContactProperties, ported onto PyBullet's rules.

Webots (``resources/nodes/ContactProperties.wrl``) gives every contact joint the
properties of the pair's ContactProperties node, and those of a default node for any
pair the world's ``contactProperties`` do not name: ``coulombFriction`` 1, ``bounce``
0.5, ``bounceVelocity`` 0.01 m/s, ``softERP`` 0.2, ``softCFM`` 0.001. ``salamander.wbt``
names two pairs and sets only their friction: leg-floor 5, body-floor 0.2. So the
robot against walls and islands has friction 1, and every contact is soft and bouncy.

PyBullet has no pairs, only per-object values that it combines:

- stiffness and damping (``contactStiffness``/``contactDamping``): in series and added.
  ODE turns ERP/CFM into a spring ``k = ERP / (CFM h)`` and damper
  ``c = (1 - ERP) / CFM`` (h the step); Bullet turns k and c back into exactly ODE's
  ERP and CFM. Each side of a contact carries ``2k`` and ``c / 2``, so that the pair has
  ``k`` and ``c``: 50,000 N/m and 800 N s/m at the 4 ms step.
- restitution: multiplied. The robot carries the bounce (0.5), the environment 1; the
  bounce velocity is PyBullet's global ``restitutionVelocityThreshold``.
- friction: multiplied. The robot carries the world file's values (legs 5, body 0.2)
  and the ground 1, which gives the two named pairs exactly. Obstacles (walls,
  islands) carry 5, which gives Webots' default 1 for the body's segments, the parts
  of the robot that meet walls; a leg against a wall gets 10 (Bullet's cap on a
  combined friction) instead of 1 (a product cannot give 1 for both).
"""

from __future__ import annotations

from grader.world import robot_model as m
from grader.world.bullet import pb

#: Webots' ContactProperties defaults (``ContactProperties.wrl``).
SOFT_ERP = 0.2
SOFT_CFM = 0.001
BOUNCE = 0.5
BOUNCE_VELOCITY = 0.01
DEFAULT_FRICTION = 1.0
#: PyBullet's ``contactBreakingThreshold``. ODE's colliders, and so Webots
#: (``WbSimulationCluster::odeNearCallback`` -> ``dCollide``, its contact joints emptied
#: every step), make contact joints only where geometries overlap. Bullet keeps a contact
#: point, a row of the solver's problem, while the shapes part, until they are this
#: factor times a shape's bounding radius apart (and widens every bounding box by it): at
#: its default 0.02, a lifted leg keeps its rows for 1-2 mm. At 0.001 points go within
#: 0.1 mm of parting, as in ODE, and a step on land costs less than half as much.
CONTACT_BREAKING = 0.001


def spring_damper(step_s: float) -> tuple[float, float]:
    """ODE's contact spring (N/m) and damper (N s/m) for softERP/softCFM at ``step_s``."""
    return SOFT_ERP / (SOFT_CFM * step_s), (1.0 - SOFT_ERP) / SOFT_CFM


def _soft(client: int, body: int, link: int, step_s: float, **extra: float) -> None:
    k, c = spring_damper(step_s)
    pb.changeDynamics(body, link, contactStiffness=2.0 * k, contactDamping=c / 2.0,
                      physicsClientId=client, **extra)


def set_world_parameters(client: int) -> None:
    """The global part: the bounce velocity, and contact points only while shapes
    (nearly) overlap (:data:`CONTACT_BREAKING`). Call before the bodies are made."""
    pb.setPhysicsEngineParameter(restitutionVelocityThreshold=BOUNCE_VELOCITY,
                                 contactBreakingThreshold=CONTACT_BREAKING,
                                 physicsClientId=client)


def robot_link(client: int, body: int, link: int, *, leg: bool, step_s: float) -> None:
    """A link of the salamander: the world file's friction, the bounce, soft contact."""
    friction = m.LEG_FRICTION if leg else m.BODY_FRICTION
    _soft(client, body, link, step_s, lateralFriction=friction, restitution=BOUNCE)


def ground(client: int, body: int, *, step_s: float) -> None:
    """The floor (``contactMaterial "floor"``): the robot's own values give the pair's."""
    _soft(client, body, -1, step_s, lateralFriction=1.0, restitution=1.0)


def obstacle(client: int, body: int, *, step_s: float) -> None:
    """Walls and islands (no contactMaterial): Webots' default friction with the body."""
    _soft(client, body, -1, step_s, lateralFriction=DEFAULT_FRICTION / m.BODY_FRICTION,
          restitution=1.0)
