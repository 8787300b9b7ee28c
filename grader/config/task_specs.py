"""What each task accepts in ``assignment.yaml``: its scoring components and tolerances.

This is the one list of task ids, component names and tolerance keys; the schema is
generated from it (so an unknown tolerance key is an error) and the values here are the
defaults used for any key an assignment file leaves out. The numbers are chosen so that
the reference solution and correct alternatives pass with a wide margin and each
typical mistake fails clearly (see tests/tasks/test_mistakes.py).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

_NUMBER = {"type": "number"}
_NONNEG = {"type": "number", "minimum": 0}


@dataclass(frozen=True)
class TaskOption:
    """A task-level key of ``assignment.yaml`` beyond points, weights and tolerances.

    Declared once, here: the schema takes ``schema``, the loader ``default`` and
    ``convert``, and ``check`` (given the value and the task's other options) says what
    is wrong with a value the schema cannot judge alone, or None.
    """

    default: Any
    schema: dict[str, Any]
    meaning: str
    convert: Callable[[Any], Any] = lambda v: v
    check: Callable[[Any, dict[str, Any]], str | None] = lambda v, options: None


def _gaits(raw: dict[str, list[float]]) -> dict[str, tuple[float, ...]]:
    return {name: tuple(float(x) for x in phases) for name, phases in raw.items()}


def _known_gaits(required: tuple[str, ...], options: dict[str, Any]) -> str | None:
    unknown = [g for g in required if g not in options["gaits"]]
    if unknown:
        return (f"required gait {', '.join(map(repr, unknown))} is not among the named gaits "
                f"({', '.join(options['gaits'])}); name it under gaits")
    return None


#: leg phases relative to motor_leg_1, degrees, for legs 1..4 (FL, FR, HL, HR)
NAMED_GAITS: dict[str, list[float]] = {
    "trot": [0, 180, 180, 0],
    "pace": [0, 180, 0, 180],
    "bound": [0, 0, 180, 180],
    "lateral_sequence_walk": [0, 180, 270, 90],
    "diagonal_sequence_walk": [0, 180, 90, 270],
}

WALK_LEGS_OPTIONS: dict[str, TaskOption] = {
    "gaits": TaskOption(
        default=_gaits(NAMED_GAITS),
        schema={"type": "object", "minProperties": 1, "additionalProperties": {
            "type": "array", "minItems": 4, "maxItems": 4, "items": _NUMBER}},
        meaning="gait name -> leg phases relative to motor_leg_1 (degrees), to name a gait",
        convert=_gaits),
    "required_gaits": TaskOption(
        default=(),
        schema={"type": "array", "uniqueItems": True, "items": {"type": "string"}},
        meaning="gaits the walking legs must use (names from gaits); empty: any gait with "
                "a phase difference between the legs, as the handout asks",
        convert=lambda v: tuple(str(x) for x in v),
        check=_known_gaits),
}

AVOIDANCE_OPTIONS: dict[str, TaskOption] = {
    "bang_bang_penalty": TaskOption(
        default=0.0, schema=_NONNEG, convert=float,
        meaning="points taken for an on/off (if-based) response; 0: an advisory note"),
}


@dataclass(frozen=True)
class TaskSpec:
    id: str
    title: str
    points: float
    #: component name -> relative weight of its share of the component points
    weights: dict[str, float]
    #: tolerance key -> (default, one-line meaning)
    tolerances: dict[str, tuple[float, str]]
    prerequisites: tuple[str, ...] = ()
    #: the task's own keys beyond points, weights and tolerances
    options: dict[str, TaskOption] = field(default_factory=dict)


TASK_SPECS: dict[str, TaskSpec] = {
    spec.id: spec
    for spec in (
        TaskSpec(
            id="swim_body_wave",
            title="Swimming: body wave",
            points=25,
            weights={
                "match": 1,
                "frequency": 1,
                "direction": 1,
                "wavelength": 1,
                "amplitude": 1,
                "envelope": 1,
                "swims_forward": 1,
            },
            tolerances={
                "frequency_rel": (0.10, "relative error allowed on the wave frequency"),
                "amplitude_rel": (0.20, "relative error allowed on the mean amplitude"),
                "envelope_abs": (0.12, "max error of amplitude/mean amplitude on any joint"),
                # half the step from 2*pi/L to 2*pi/(L+1) at L = 5 (72 -> 60 deg): midway
                # between the right wavelength and the nearest wrong one
                "lag_deg": (6.0, "error allowed on the mean neighbour phase lag (degrees)"),
                "match_nrmse": (0.25, "RMS error against the reference / reference RMS"),
                "min_swim_speed_bl_s": (0.10, "forward speed in swim_open_water (BL/s)"),
            },
        ),
        TaskSpec(
            id="swim_legs",
            title="Swimming: legs",
            points=10,
            weights={"parked": 3, "angle": 5, "turns": 2},
            tolerances={
                "park_fraction": (0.9, "fraction of the time the leg must hold one angle"),
                "park_angle_rad": (0.35, "distance from the backward angle (0 mod 2*pi)"),
                "turns_per_cycle_tol": (0.25, "error allowed on full turns per wave cycle"),
            },
        ),
        TaskSpec(
            id="walk_body",
            title="Walking: body",
            points=15,
            weights={"match": 1, "frequency": 1, "in_phase": 1, "amplitude": 1},
            tolerances={
                "frequency_rel": (0.10, "relative error allowed on the frequency"),
                "amplitude_rel": (0.20, "relative error allowed on each joint's amplitude"),
                "phase_deg": (20.0, "phase error allowed between joints (degrees)"),
                "match_nrmse": (0.25, "RMS error against the reference / reference RMS"),
            },
        ),
        TaskSpec(
            id="walk_legs",
            title="Walking: legs",
            points=20,
            weights={
                "rotating": 1,
                "direction": 1,
                "frequency": 1,
                "gait": 1,
                "walks_forward": 1,
                "upright": 1,
            },
            tolerances={
                "frequency_rel": (0.10, "relative error allowed on turns per second"),
                "gait_phase_deg": (30.0, "error allowed on each leg's phase in the gait"),
                "min_walk_speed_bl_s": (0.07, "forward speed in walk_flat, body held straight "
                                        "(BL/s; the reference's legs make about 0.14)"),
                "min_up_z": (0.3, "lowest allowed up-axis z of any spine body (1 = upright)"),
            },
            options=WALK_LEGS_OPTIONS,
        ),
        TaskSpec(
            id="obstacle_avoidance",
            title="Obstacle avoidance",
            points=20,
            prerequisites=("swim_body_wave", "walk_body", "walk_legs"),
            weights={
                "zero_when_clear": 1,
                "turns_away": 1,
                "grows_with_nearness": 1,
                "all_joints": 1,
                # swimming worlds (deterministic): no wall contact
                "world_avoids_walls": 1,
                # walking worlds: reported, no points by default (walking with the
                # handout's C-shaped body is chaotic: contact or not is chance)
                "walking_avoids_walls": 0,
            },
            tolerances={
                "clear_offset_rad": (0.05, "largest offset allowed when both eyes see nothing"),
                "min_response_rad": (0.05, "smallest offset that counts as a response"),
                "growth_min_rad": (0.03, "offset increase needed from far to near"),
                "joint_ratio_min": (0.6, "smallest joint offset / largest joint offset"),
                "bang_bang_ratio": (0.85, "far/near offset ratio above which it is bang-bang"),
                "max_wall_contacts": (0.0, "control steps in contact with a wall"),
            },
            options=AVOIDANCE_OPTIONS,
        ),
        TaskSpec(
            id="amphibious_course",
            title="Amphibious course",
            points=10,
            prerequisites=(
                "swim_body_wave",
                "swim_legs",
                "walk_body",
                "walk_legs",
                "obstacle_avoidance",
            ),
            weights={
                # bench_mode_switch: from the commands, scripted GPS elevation
                "switch_elevation": 1,
                "legs_parked_at_switch": 1,
                "phase_handover": 1,
                # webots_world, closed loop
                "reached_water": 1,
                "mode_transition": 1,
                "swims_on": 1,
                "avoids_walls": 1,
            },
            tolerances={
                "switch_rows": (2.0, "control steps a switch may come early or late"),
                "mode_feature_rad": (0.05, "legs/body equal within this to tell the mode"),
                "park_angle_rad": (0.35, "parked legs' distance from backward (0 mod 2*pi)"),
                "handover_jump_rad": (0.2, "leg 1 jump at SWIM->WALK beyond a phase step"),
                "reach_water_within_s": (15.0, "time allowed to reach the water (s)"),
                "min_swim_s": (4.0, "time to spend swimming after the switch (s)"),
                "min_swim_distance_m": (0.5, "distance to swim after the switch (m)"),
                "max_wall_contacts": (0.0, "control steps in contact with a wall or island"),
            },
        ),
    )
}

TASK_IDS: tuple[str, ...] = tuple(TASK_SPECS)
