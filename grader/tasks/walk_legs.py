"""Task walk_legs: all four legs turning at FREQUENCY in the walking direction, in a gait.

The handout leaves the walking legs open, so behaviour is judged, not a formula: every
leg turns through full revolutions (targets decreasing, as ``phase`` does, which walks
the robot forward), one turn per cycle, with some phase difference between the legs (any
gait but all legs in phase; one other than the sample's trot is named in a note, and an
assignment may require gaits); and on flat land the robot walks forward without tipping
over.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from grader.analysis.legs import (
    SHAPES,
    LegMotion,
    LegShape,
    circular_distance,
    leg_motion,
    leg_shape,
    relative_phases,
)
from grader.analysis.median import median
from grader.tasks.context import LEGS, ScenarioRun, TaskContext
from grader.tasks.definition import TaskDefinition
from grader.tasks.figures import joints_figure, leg_reference, path_figure
from grader.tasks.result import Diagnostic, TaskResult
from grader.tasks.scoring import Scorecard
from grader.tasks.spec import NUMBER, TaskOption, TaskSpec
from grader.world.recording import MOTOR_NAMES, WALK

if TYPE_CHECKING:  # the configuration layer reads the tasks' specs: types only here
    from grader.config.model import Constants

DESCRIPTION = (
    "In walk mode (on the stand) each leg target target_angle[6..9] must turn continuously "
    "through full revolutions at FREQUENCY, decreasing like phase (the walking direction), "
    "with some phase difference between the legs, as the handout asks: any gait whose legs "
    "are not all in phase (a note names one other than the sample's trot [phase, phase+pi, "
    "phase+pi, phase]; an assignment may require a gait). On flat land (walk_flat) the "
    "robot must walk forward, upright, at half the reference's speed or more. There the "
    "six body joints are held straight by the stand-in fixture, so the legs are judged "
    "alone: walking with the handout's C-shaped body is chaotic (equal controllers would "
    "get different speeds), and the walking body is judged on the stand (walk_body)."
)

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
            "type": "array", "minItems": 4, "maxItems": 4, "items": NUMBER}},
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

#: what each part checks, in the handout's terms (the rubric's words)
PART_MEANINGS: dict[str, str] = {
    "rotating": "all four legs turn continuously",
    "direction": "the legs turn in the walking direction: their targets decrease like phase",
    "frequency": "the legs turn FREQUENCY times a second (frequency_rel)",
    "gait": "the legs are not all in phase, and use a required gait if required_gaits names any "
        "(gait_phase_deg)",
    "walks_forward": "on flat land, body held straight, the robot walks forward "
        "(min_walk_speed_bl_s)",
    "upright": "the robot stays upright while walking (min_up_z)",
}
SPEC = TaskSpec(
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
        "min_walk_speed_bl_s": (0.12, "forward speed in walk_flat, body held straight "
                                "(BL/s; half the reference's 0.24)"),
        "min_up_z": (0.3, "lowest allowed up-axis z of any spine body (1 = upright)"),
    },
    options=WALK_LEGS_OPTIONS,
    world_parts=("walks_forward", "upright"),
    part_meanings=PART_MEANINGS,
)


@dataclass(frozen=True)
class _Legs:
    """What the bench components read: each leg's motion and its rate of turning."""

    names: list[str]
    motions: list[LegMotion]
    #: each leg's trajectory shape
    shapes: list[LegShape]
    #: turns per second of each leg's target (negative: decreasing, as phase does), the
    #: whole-turn jumps left out
    rates: np.ndarray
    tol: dict[str, float]
    c: Constants


def _rotating(card: Scorecard, w: _Legs) -> bool:
    """Every leg turns continuously, judged on the shape of its whole trajectory."""
    names, shapes, rates, c = w.names, w.shapes, w.rates, w.c
    # a continuous leg too slow to count as turning (a tenth of a turn per cycle, say)
    # shows as the wrong frequency, not as a leg that does not turn
    bad = [j for j in range(4) if shapes[j].kind != "continuous"]
    by_kind: dict[str, list[int]] = {}
    for j in bad:
        by_kind.setdefault(shapes[j].kind, []).append(j)

    def numbers(legs: list[int]) -> str:
        kind = shapes[legs[0]].kind
        if kind in ("staircase", "sawtooth"):
            per = max(abs(shapes[j].jumps_per_s) for j in legs) / c.FREQUENCY
            return (f" ({per:.2f} whole-turn jumps per cycle, held "
                    f"{max(shapes[j].held_fraction for j in legs):.0%} of the steps)")
        return ""
    described = "; ".join(f"{', '.join(names[j] for j in legs)}: "
                          + ("each " if len(legs) > 1 else "") + SHAPES[kind]
                          + numbers(legs) for kind, legs in by_kind.items())
    kinds = {shapes[j].kind for j in bad}
    if kinds <= {"staircase"}:
        why = ("a walking leg turns with phase at every step, its target phase itself (plus a "
               "constant), not phase - fmod(phase, 2*pi), which is the swimming legs' parking")
    elif kinds <= {"sawtooth"}:
        why = ("phase is wrapped (phase %= 2*pi or fmod), and the motors follow the raw target, "
               "winding the legs back a turn each cycle. Let phase decrease without wrapping it")
    elif kinds <= {"back_and_forth"}:
        why = ("a walking leg turns through full revolutions, so its target is phase itself "
               "(plus a constant), not sin(phase)")
    else:
        why = ("a walking leg turns through full revolutions, so its target is phase itself (plus "
               "a constant), not sin(phase) or fmod(phase, 2*pi)")
    return card.check("rotating", not bad, Diagnostic(
        "legs_not_rotating",
        f"The walking legs do not turn continuously: {described}. {why[0].upper()}{why[1:]}.",
        measured={"turns_per_s": np.round(rates, 3).tolist(),
                  "shapes": [s.kind for s in shapes]},
        expected={"turns_per_s": -c.FREQUENCY, "shape": "continuous"}))


def _direction(card: Scorecard, w: _Legs, rotating: bool) -> None:
    """The legs turn the walking way: their targets decrease as phase does."""
    names, rates, c = w.names, w.rates, w.c
    backward = [names[j] for j in range(4) if rates[j] > 0.5 * c.FREQUENCY]
    card.check("direction", rotating and not backward, None if not rotating else Diagnostic(
        "walks_backward",
        f"{', '.join(backward)} turn backward (their targets increase by "
        f"{np.round(rates, 2).tolist()} turns/s); walking forward needs the targets to "
        "decrease as phase does: use +phase, not -phase.",
        measured={"turns_per_s": np.round(rates, 3).tolist()},
        expected={"turns_per_s": -c.FREQUENCY}))



def _frequency(card: Scorecard, w: _Legs, rotating: bool) -> None:
    """One turn per cycle, at FREQUENCY."""
    rates, c, tol = w.rates, w.c, w.tol
    f_err = np.abs(np.abs(rates) - c.FREQUENCY) / c.FREQUENCY
    card.check("frequency", rotating and bool(np.all(f_err <= tol["frequency_rel"])),
               None if not rotating else Diagnostic(
        "wrong_frequency",
        f"The legs make {np.round(np.abs(rates), 2).tolist()} turns per second; expected one "
        f"turn per cycle, FREQUENCY = {c.FREQUENCY:g} Hz: the leg targets turn "
        f"{median(np.abs(rates)) / c.FREQUENCY:.2f} times as fast as phase should.",
        measured={"turns_per_s": np.round(np.abs(rates), 3).tolist()},
        expected={"turns_per_s": c.FREQUENCY, "tolerance_rel": tol["frequency_rel"]}))


#: the parts measured on the stand, whose mistakes decide how the robot walks
BENCH_PARTS = ("rotating", "direction", "frequency", "gait")


def _walks_forward(card: Scorecard, world: ScenarioRun, speed: float,
                   tol: dict[str, float]) -> None:
    """On flat land the robot walks forward at half the reference's speed or more."""
    need = tol["min_walk_speed_bl_s"]
    card.metrics[f"{world.name}_forward_speed_bl_s"] = round(float(speed), 4)
    backward = speed <= -need / 2
    body = (" (the body held straight: the legs alone walk it)"
            if world.scenario.hold_body == "always" else "")
    card.judge("walks_forward", speed >= need, Diagnostic(
        "walks_backward" if backward else "slow_walk",
        f"In {world.name}{body} the robot walks at {speed:+.3f} body lengths/s along its "
        f"heading; at least {need:g} is expected"
        + (": it goes backward." if backward else "."),
        measured={"forward_speed_bl_s": round(float(speed), 4)},
        expected={"min_forward_speed_bl_s": need}), parts=BENCH_PARTS)


def _upright(card: Scorecard, world: ScenarioRun, tol: dict[str, float]) -> None:
    """No spine body tips over."""
    wrec = world.recording
    if wrec is None or wrec.n == 0:
        return
    up = float(np.min(wrec.spine_up_z))
    card.metrics[f"{world.name}_min_up_z"] = round(up, 4)
    card.judge("upright", up >= tol["min_up_z"], Diagnostic(
        "tipped_over",
        f"In {world.name} the robot tipped over (a body segment's up axis reached "
        f"z = {up:.2f}; 1 is upright) at t = "
        f"{float(wrec.t[int(np.argmin(wrec.spine_up_z.min(axis=1)))]):.1f} s.",
        measured={"min_up_z": round(up, 3)}, expected={"min_up_z": tol["min_up_z"]}),
        parts=BENCH_PARTS)


def grade(ctx: TaskContext) -> TaskResult:
    card = Scorecard(ctx, DESCRIPTION)
    tol = ctx.config.tolerances
    bench = card.opening(WALK, LEGS, "The leg targets target_angle[6..9] never change in "
                         "walk mode: make them turn with phase, e.g. the trot [phase, phase+pi, "
                         "phase+pi, phase].")
    if bench is None:
        return card.result()
    _run, t, cmd = bench
    legs = cmd[:, LEGS]
    motions = [leg_motion(t, legs[:, j]) for j in range(4)]
    shapes = [leg_shape(t, legs[:, j]) for j in range(4)]
    w = _Legs([MOTOR_NAMES[6 + j] for j in range(4)], motions, shapes,
              np.array([s.steady_rate_rev_s for s in shapes]), tol, ctx.assignment.constants)
    card.metrics["turns_per_s"] = np.round(w.rates, 4).tolist()
    card.metrics["leg_shapes"] = [s.kind for s in shapes]
    freq = ctx.assignment.constants.FREQUENCY
    card.metrics["leg_jumps_per_cycle"] = [round(s.jumps_per_s / freq, 3) if freq else 0.0
                                           for s in shapes]
    rotating = _rotating(card, w)
    _direction(card, w, rotating)
    _frequency(card, w, rotating)
    _gait(ctx, card, legs, rotating)
    card.figures.append(joints_figure(
        "Walk mode: leg targets", t, cmd, leg_reference(ctx.assignment.constants, t, cmd),
        [6, 7, 8, 9], caption="Raw targets (rad); one turn is 2*pi. Dashed: the handout's "
        "trot [phase, phase+pi, phase+pi, phase], started where your motor_leg_1 starts."))

    for world in ctx.world_runs():
        speed = world.summary.get("forward_speed_bl_s")
        if speed is None or world.recording is None or world.recording.n == 0:
            continue
        _walks_forward(card, world, float(speed), tol)
        _upright(card, world, tol)
        fig = path_figure(world)
        if fig is not None:
            card.figures.append(fig)
    return card.result()


def name_gait(rel: np.ndarray, gaits: dict[str, tuple[float, ...]], tol_deg: float) -> str | None:
    """The named gait whose leg phases (degrees, relative to motor_leg_1) ``rel`` (rad)
    matches within ``tol_deg`` on every leg, or None."""
    best, best_d = None, math.inf
    for name, pattern in gaits.items():
        d = float(np.max(circular_distance(rel, np.radians(np.asarray(pattern)))))
        if d <= math.radians(tol_deg) and d < best_d:
            best, best_d = name, d
    return best


def _gait(ctx: TaskContext, card: Scorecard, legs: np.ndarray, rotating: bool) -> None:
    """Some phase difference between the legs (the handout), named; or a required gait.

    Any gait whose legs are not all in phase passes (whether it walks is judged in the
    world: ``walks_forward``); one other than the sample's trot gets a note naming it. An
    instructor may require gaits by name (``required_gaits`` in assignment.yaml).
    """
    tol = ctx.config.tolerances
    gaits = ctx.config.option("gaits")
    required = tuple(ctx.config.option("required_gaits"))
    rel = relative_phases(legs)
    rel_deg = np.round(np.degrees(rel), 1)
    card.metrics["leg_phase_deg"] = rel_deg.tolist()
    name = name_gait(rel, gaits, tol["gait_phase_deg"])
    in_phase = float(np.max(circular_distance(rel, 0.0))) <= math.radians(tol["gait_phase_deg"])
    card.metrics["gait"] = name
    what = (f"a {name.replace('_', ' ')}" if name else "a gait of its own") + (
        f" (leg phases relative to motor_leg_1: {rel_deg.tolist()} deg)")
    if not rotating:
        card.check("gait", False)
        return
    if in_phase:
        card.check("gait", False, Diagnostic(
            "wrong_gait_phase",
            f"All four legs turn in phase ({rel_deg.tolist()} deg relative to motor_leg_1): "
            "the handout asks for some phase difference between them, as in the sample's "
            "trot, target_angle[6..9] = [phase, phase+pi, phase+pi, phase].",
            measured={"leg_phase_deg": rel_deg.tolist()},
            expected={"not_all_within_deg_of_0": tol["gait_phase_deg"]}))
        return
    if required:
        names = ", ".join(required)
        card.check("gait", name in required, Diagnostic(
            "wrong_gait_phase",
            f"The legs walk in {what}; this assignment requires {names} "
            f"({'; '.join(f'{g} {list(map(int, gaits[g]))}' for g in required)} deg).",
            measured={"leg_phase_deg": rel_deg.tolist(), "gait": name},
            expected={"gaits": list(required), "tolerance_deg": tol["gait_phase_deg"]}))
        return
    card.check("gait", True)
    if name != "trot":
        card.add(Diagnostic(
            "other_gait",
            f"The legs walk in {what}, not the sample's trot. The handout asks only for some "
            "phase difference between the legs, so this is accepted; whether it walks is "
            "judged in walk_flat.",
            severity="info", measured={"leg_phase_deg": rel_deg.tolist(), "gait": name}))


DEFINITION = TaskDefinition(SPEC, DESCRIPTION, grade, codes=(
    "legs_not_rotating",
    "walks_backward",
    "wrong_frequency",
    "wrong_gait_phase",
    "other_gait",
    "slow_walk",
    "tipped_over",
))
