"""Task swim_legs: legs held in swim mode, with one quick full turn per cycle.

The handout's ``phase - fmod(phase, 2*pi)`` holds each leg at a whole number of turns
(0 mod 2*pi, which in Webots' leg frame points the leg down) and steps it by one full
turn each time ``phase`` crosses a multiple of 2*pi, i.e. once per wave cycle. The
Webots sample's ``phase - fmod(phase, 2*pi) - pi/2`` (-pi/2 mod 2*pi: pointing backward,
streamlined) is accepted too, with a note. Judged as leg motion: positions modulo 2*pi,
turns from the raw targets (see grader.analysis.legs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from grader.analysis.legs import LegMotion, circular_distance, leg_motion
from grader.analysis.median import median
from grader.analysis.reference import align, reference_for
from grader.analysis.slips import Setting, every_other_step, explain_frequency
from grader.analysis.waveform import fit_body
from grader.tasks.context import ALL_MOTORS, BODY, LEGS, SAMPLE_PARK_RAD, TaskContext
from grader.tasks.definition import TaskDefinition
from grader.tasks.figures import joints_figure
from grader.tasks.reference_source import trace_for
from grader.tasks.result import Diagnostic, TaskResult
from grader.tasks.scoring import Scorecard
from grader.tasks.spec import TaskSpec
from grader.world.recording import MOTOR_NAMES, SWIM

if TYPE_CHECKING:  # the configuration layer reads the tasks' specs: types only here
    from grader.config.model import Constants

DESCRIPTION = (
    "In swim mode (on the stand) the four leg targets target_angle[6..9] must hold the legs "
    "at angle 0 modulo 2*pi (pointing down in Webots) and turn them one full revolution per "
    "wave cycle, as phase - fmod(phase, 2*pi) does; the Webots sample's -pi/2 (pointing "
    "backward) is accepted too. Angles a whole turn apart are the same leg position: "
    "Python's % in place of math.fmod is accepted."
)

#: what each part checks, in the handout's terms (the rubric's words)
PART_MEANINGS: dict[str, str] = {
    "parked": "each leg holds one angle while swimming (park_fraction)",
    "angle": "the legs are held at 0 modulo 2*pi (down in Webots), or at the Webots "
        "sample's -pi/2 (backward) (park_angle_rad)",
    "turns": "the legs step one full turn per wave cycle, as phase - fmod(phase, 2*pi) does "
        "(turns_per_cycle_tol)",
}
SPEC = TaskSpec(
    id="swim_legs",
    title="Swimming: legs",
    points=10,
    weights={"parked": 3, "angle": 5, "turns": 2},
    tolerances={
        "park_fraction": (0.9, "fraction of the time the leg must hold one angle"),
        "park_angle_rad": (0.35, "distance from the held angle (0 mod 2*pi, or the "
                           "sample's -pi/2)"),
        "turns_per_cycle_tol": (0.25, "error allowed on full turns per wave cycle"),
    },
    part_meanings=PART_MEANINGS,
)


@dataclass(frozen=True)
class _Legs:
    """What every component reads: each leg's motion and the reference's."""

    motions: list[LegMotion]
    reference: LegMotion
    #: the reference's quick turns per wave cycle
    exp_turns: float
    #: the controller's own wave frequency (Hz; its body wave's, a phase slip undone),
    #: None when its body does not move: a cycle is judged against it as well as against
    #: FREQUENCY, so a wrong phase update costs in the frequency parts only
    own_hz: float | None
    names: list[str]
    tol: dict[str, float]
    c: Constants


def _parked(card: Scorecard, w: _Legs) -> bool:
    """Each leg holds one angle between quick turns."""
    motions, names, tol = w.motions, w.names, w.tol
    unparked = [names[j] for j, m in enumerate(motions) if m.hold_fraction < tol["park_fraction"]]
    return card.check("parked", not unparked, Diagnostic(
        "legs_not_parked",
        f"{', '.join(unparked)} do not stay in one position between quick turns (held "
        f"{min(m.hold_fraction for m in motions):.0%} of the time at most): the legs turn "
        "continuously. Use phase - fmod(phase, 2*pi), which holds a whole number of turns, "
        "rather than phase or fmod(phase, 2*pi) alone.",
        measured={"hold_fraction": [round(m.hold_fraction, 3) for m in motions]},
        expected={"min_hold_fraction": tol["park_fraction"]}))


def _angle(card: Scorecard, w: _Legs, parked_ok: bool) -> None:
    """The held angle is the handout's, or the sample's quarter turn back (judged only
    once the legs are parked)."""
    motions, names, tol = w.motions, w.names, w.tol
    target = w.reference.hold_angle
    off = [float(circular_distance(m.hold_angle, target)) for m in motions]
    back = [float(circular_distance(m.hold_angle, target + SAMPLE_PARK_RAD))
            for m in motions]
    wrong = [names[j] for j in range(4) if min(off[j], back[j]) > tol["park_angle_rad"]]
    card.check("angle", parked_ok and not wrong, None if not parked_ok else Diagnostic(
        "legs_wrong_angle",
        f"{', '.join(wrong)} are held at "
        f"{[round(math.degrees(m.hold_angle)) for m in motions]} deg (mod 360); they must "
        f"be held at {round(math.degrees(target))} deg, phase - fmod(phase, 2*pi) with "
        "nothing added (pointing down in Webots), or at the Webots sample's "
        f"{round(math.degrees(target + SAMPLE_PARK_RAD))} deg, phase - fmod(phase, "
        "2*pi) - pi/2 (pointing backward).",
        measured={"hold_angle_deg": [round(math.degrees(m.hold_angle), 1) for m in motions]},
        expected={"hold_angle_deg": round(math.degrees(target), 1),
                  "or_hold_angle_deg": round(math.degrees(target + SAMPLE_PARK_RAD), 1),
                  "tolerance_deg": round(math.degrees(tol["park_angle_rad"]), 1)}))
    sample = [names[j] for j in range(4) if back[j] <= tol["park_angle_rad"] < off[j]]
    if parked_ok and not wrong and sample:
        card.add(Diagnostic(
            "legs_parked_backward",
            f"{', '.join(sample)} are held at the Webots sample's angle, phase - fmod(phase, "
            "2*pi) - pi/2: in Webots that points the legs backward along the body "
            "(streamlined), where the handout's phase - fmod(phase, 2*pi) points them "
            "down. Accepted.", severity="info",
            measured={"hold_angle_deg": [round(math.degrees(m.hold_angle), 1)
                                         for m in motions]}))


def _turns(card: Scorecard, w: _Legs, parked_ok: bool) -> None:
    """One quick full turn per wave cycle, or none at all (a turn ends where it began)."""
    motions, names, tol, c, exp_turns = w.motions, w.names, w.tol, w.c, w.exp_turns
    turns = [abs(m.rate_rev_s) / c.FREQUENCY for m in motions]
    # per cycle of the controller's own wave too: legs that keep time with a phase
    # that runs at the wrong rate are right (the rate is charged where it is measured)
    own = [abs(m.rate_rev_s) / w.own_hz for m in motions] if w.own_hz else turns
    card.metrics["turns_per_own_cycle"] = [round(x, 3) for x in own]
    # a leg that holds still where the handout's makes a quick full turn is in the same
    # place (a turn ends where it began), e.g. with phase kept in [0, 2*pi) by %=
    still = all(m.quick_turns == 0 and abs(t_) <= tol["turns_per_cycle_tol"]
                for m, t_ in zip(motions, turns, strict=True))
    bad = [names[j] for j in range(4) if abs(turns[j] - exp_turns) > tol["turns_per_cycle_tol"]
           and abs(own[j] - exp_turns) > tol["turns_per_cycle_tol"]]
    card.metrics["turns_per_cycle"] = [round(x, 3) for x in turns]
    card.check("turns", parked_ok and (not bad or still), None if not parked_ok else Diagnostic(
        "legs_not_rotating",
        f"{', '.join(bad)} make {[round(x, 2) for x in turns]} full turns per cycle; the "
        f"handout's legs make {exp_turns:.0f} quick turn per cycle (the step of phase - "
        "fmod(phase, 2*pi) each time phase passes a multiple of 2*pi), or none (held still).",
        measured={"turns_per_cycle": [round(x, 3) for x in turns]},
        expected={"turns_per_cycle": round(exp_turns, 3)}))
    if parked_ok and bad and still:
        card.add(Diagnostic(
            "legs_held_still",
            "The legs hold still instead of making the handout's quick full "
            "turn once per cycle (as phase - fmod(phase, 2*pi) does when phase is kept in "
            "[0, 2*pi), e.g. by phase %= 2*pi): a full turn ends where it began, so the legs "
            "are in the same place. Accepted.", severity="info",
            measured={"turns_per_cycle": [round(x, 3) for x in turns]}))


def _own_frequency(body: np.ndarray, t: np.ndarray, expected_hz: float,
                   ctx: TaskContext) -> float | None:
    """The frequency of the controller's own phase, read from its body wave: the true one
    when a typical phase-update slip explains what sampling shows (see
    grader.analysis.slips); None when the body does not move."""
    if len(t) < 10 or float(np.max(np.std(body, axis=0))) < (
            ctx.assignment.grading.no_motion_rad):
        return None
    seen = fit_body(t, body).frequency
    if seen <= 0:
        return None
    wave = ctx.assignment.tasks.get("swim_body_wave")
    tol = wave.tolerances.get("frequency_rel", 0.1) if wave is not None else 0.1
    if abs(seen - expected_hz) <= tol * expected_hz:
        return seen
    setting = Setting.of(ctx.assignment.constants, dt=median(np.diff(t)),
                         facts={"every_other_step": every_other_step(body)})
    slip = explain_frequency(seen, setting)
    return setting.FREQUENCY * slip.factor if slip else seen


def grade(ctx: TaskContext) -> TaskResult:
    card = Scorecard(ctx, DESCRIPTION)
    c = ctx.assignment.constants
    # the legs may rightly stand still (held); nothing moving at all is no motion
    bench = card.opening(SWIM, ALL_MOTORS, "Nothing moves in swim mode: the leg targets "
                         "target_angle[6..9] must be phase - fmod(phase, 2*pi), and phase must "
                         "change at every step (phase -= FREQUENCY*2*pi*CONTROL_STEP/1000).",
                         commanded=LEGS)
    if bench is None:
        return card.result()
    run, t, cmd = bench
    legs = cmd[:, LEGS]
    motions = [leg_motion(t, legs[:, j]) for j in range(4)]
    ref = reference_for(c, SWIM, trace_for(run))
    # the reference's own rate, not its count of quick turns in this window of a few
    # cycles: that count depends on where the phase starts, which is not graded
    exp_turns = abs(ref.turns_per_cycle(6)) * ref.frequency / c.FREQUENCY if c.FREQUENCY else 1.0
    card.metrics.update({
        "hold_angle_rad": [round(m.hold_angle, 4) for m in motions],
        "hold_fraction": [round(m.hold_fraction, 3) for m in motions],
        "turns_per_s": [round(m.rate_rev_s, 4) for m in motions],
        "quick_turns": [m.quick_turns for m in motions],
    })
    w = _Legs(motions, leg_motion(t, ref.at(t)[:, 6]), exp_turns,
              _own_frequency(cmd[:, BODY], t, c.FREQUENCY, ctx),
              [MOTOR_NAMES[6 + j] for j in range(4)], ctx.config.tolerances, c)
    parked_ok = _parked(card, w)
    _angle(card, w, parked_ok)
    _turns(card, w, parked_ok)
    card.figures.append(joints_figure(
        "Swim mode: leg targets", t, cmd, align(ref, t, cmd, slice(0, 6)).reference,
        [6, 7, 8, 9], caption="Raw targets (rad); a step of 2*pi is one full turn."))
    return card.result()


DEFINITION = TaskDefinition(SPEC, DESCRIPTION, grade, codes=(
    "legs_not_parked",
    "legs_wrong_angle",
    "legs_parked_backward",
    "legs_not_rotating",
    "legs_held_still",
))
