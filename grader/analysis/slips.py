"""The typical slips, declared once, each with the values it predicts for a measured quantity.

A slip is one realistic mistake in writing the handout's formulas (an integer division,
degrees for radians, a missing pair of parentheses, a second ``robot.step`` per loop, the
2*pi missing, L = 6 or L - 1, a sign flipped on some joints, one eye only, the swimming
staircase on the walking legs). Each entry of :data:`CATALOGUE` names the quantity it
changes and predicts that quantity's values from the assignment's constants; the slip is
named only when every predicted value matches the measured one within the entry's
stated tolerance, and only when no other slip matches too.
Otherwise nothing is guessed: the finding keeps its numbers and the term.

Quantities (and their units, as the tasks measure them):

* ``frequency``: the body wave's frequency as sampled every control step (Hz);
* ``lags``: the phase lag of each body joint behind the one before it (deg, 5 values);
* ``amplitudes``: the swimming wave's amplitude per body joint (rad, 6 values);
* ``walk_amplitudes``: the walking body's amplitude per joint (rad, 6 values);
* ``walk_phases``: each walking body joint's phase relative to motor_1 (deg, 6 values);
* ``leg_rates``: each walking leg's turning rate (turns/s, 4 values, negative forward);
* ``hold_angles``: each swimming leg's held angle (rad modulo 2*pi, 4 values);
* ``leg_jumps``: each walking leg's whole-turn jumps per cycle (signed, 4 values);
* ``avoidance``: the body offset for each scripted (eyeL_val, eyeR_val) pair (rad);
* ``switch_times``: when the commands first switch to SWIM, then back to WALK, on the
  scripted elevation (s): each switch slip's thresholds are run on the same trace.

Pure analysis: no task, no PyBullet.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: the motor names by column, for naming the joints a slip touches
BODY_NAMES = tuple(f"motor_{i + 1}" for i in range(6))
LEG_NAMES = tuple(f"motor_leg_{j + 1}" for j in range(4))
#: the handout's mode switch: SWIM below WATER_LEVEL - 0.015, WALK above WATER_LEVEL - 0.003
TO_SWIM_BELOW = 0.015
TO_WALK_BELOW = 0.003


@dataclass(frozen=True)
class Setting:
    """What a prediction needs: the assignment's constants, the control step and, for
    the eyes, the scripted readings."""

    FREQUENCY: float
    SWIM_AMPL: float
    WALK_AMPL: float
    L: float
    b: float
    WATER_LEVEL: float = 0.0
    #: seconds between two samples of the commands
    dt: float = 0.032
    #: the eyes' open-space reading
    open_reading: float = 0.7
    #: (eyeL_val, eyeR_val) of each avoidance segment, in the measured order
    eyes: tuple[tuple[float, float], ...] = ()
    #: facts read from the recording that some slips need (e.g. "every_other_step")
    facts: dict[str, bool] = field(default_factory=dict)
    #: the (times, GPS elevations) of the mode-switch run, for the switch slips
    elevation: tuple[np.ndarray, np.ndarray] | None = None

    @classmethod
    def of(cls, constants: Any, **kw: Any) -> Setting:
        return cls(FREQUENCY=constants.FREQUENCY, SWIM_AMPL=constants.SWIM_AMPL,
                   WALK_AMPL=constants.WALK_AMPL, L=constants.L, b=constants.b,
                   WATER_LEVEL=constants.WATER_LEVEL, **kw)


#: how a quantity is compared: "abs" (|p - m|), "angle_deg" (circular, degrees),
#: "angle_rad" (circular, radians)
COMPARE: dict[str, str] = {
    "frequency": "abs", "lags": "angle_deg", "amplitudes": "abs",
    "walk_amplitudes": "abs", "walk_phases": "angle_deg", "leg_rates": "abs",
    "hold_angles": "angle_rad", "avoidance": "abs", "switch_times": "abs",
    "leg_jumps": "abs",
}


@dataclass(frozen=True)
class Slip:
    """One typical slip as it shows in one measured quantity."""

    #: a stable identifier (in the JSON report's cause)
    name: str
    quantity: str
    #: what the student wrote, in the handout's terms, and what it does
    summary: str
    #: the values the slip predicts for the quantity; several candidate forms of the
    #: same slip may be given (e.g. C's int arithmetic with and without a double operand)
    predict: Callable[[Setting], Sequence[np.ndarray]]
    #: the tolerance, in the quantity's unit, that every predicted value must meet
    tolerance: Callable[[Setting], float]
    #: recording facts that must hold (or not) for the slip to be named
    requires: tuple[tuple[str, bool], ...] = ()


@dataclass(frozen=True)
class SlipMatch:
    slip: Slip
    predicted: np.ndarray
    measured: np.ndarray
    #: the largest difference between predicted and measured values
    error: float

    @property
    def summary(self) -> str:
        return self.slip.summary

    def evidence(self) -> dict[str, Any]:
        return {"slip": self.slip.name, "quantity": self.slip.quantity,
                "predicted": np.round(self.predicted, 4).tolist(),
                "measured": np.round(self.measured, 4).tolist(),
                "largest_difference": round(self.error, 4),
                "tolerance": round(self._tolerance, 4)}

    _tolerance: float = 0.0


# -- predictions -------------------------------------------------------------------------

def sampled_hz(step_rad: float, dt: float) -> tuple[float, bool]:
    """The frequency (Hz) a phase moving ``step_rad`` per sample of ``dt`` shows at, and
    whether it seems to move the other way (sampling aliases a step beyond pi)."""
    wrapped = (step_rad + math.pi) % (2 * math.pi) - math.pi
    return abs(wrapped) / (2 * math.pi * dt), (wrapped * step_rad) < 0


def _phase_factor(factor: float) -> Callable[[Setting], Sequence[np.ndarray]]:
    def predict(s: Setting) -> Sequence[np.ndarray]:
        step = 2 * math.pi * s.FREQUENCY * s.dt
        return [np.array([sampled_hz(factor * step, s.dt)[0]])]
    return predict


def _envelope(s: Setting, i: np.ndarray, L: float | None = None) -> np.ndarray:
    L = s.L if L is None else L
    return (i / L + s.b) / (1 + s.b)


_I = np.arange(6, dtype=float)


def _amps(fn: Callable[[Setting], np.ndarray | list[np.ndarray]]
          ) -> Callable[[Setting], Sequence[np.ndarray]]:
    def predict(s: Setting) -> Sequence[np.ndarray]:
        out = fn(s)
        return [np.abs(x) for x in (out if isinstance(out, list) else [out])]
    return predict


def _lags_of(lag_rad: float) -> np.ndarray:
    return np.degrees(np.full(5, lag_rad))


def _signed_lags(s: Setting, flipped: tuple[int, ...]) -> np.ndarray:
    lag = 2 * math.pi / s.L
    flip = np.zeros(6)
    flip[list(flipped)] = math.pi
    return np.degrees(lag + flip[1:] - flip[:-1])


def _leg_rates(factor: float, signs: Sequence[float] = (1, 1, 1, 1)
               ) -> Callable[[Setting], Sequence[np.ndarray]]:
    return lambda s: [np.array([-factor * s.FREQUENCY * g for g in signs])]


def _offsets(law: Callable[[float, float, float], float]
             ) -> Callable[[Setting], Sequence[np.ndarray]]:
    return lambda s: [np.array([law(left, right, s.open_reading) for left, right in s.eyes])]


def switch_times(t: np.ndarray, z: np.ndarray, to_swim: float, to_walk: float
                 ) -> np.ndarray:
    """When the handout's mode switch, with its thresholds at ``WATER_LEVEL + to_swim``
    and ``+ to_walk``, first switches to SWIM and then back to WALK on the elevation
    trace ``z(t)`` (nan for a switch that never comes)."""
    swim, out = False, [math.nan, math.nan]
    for ti, zi in zip(t, z, strict=True):
        if swim and zi > to_walk:
            swim = False
            if math.isnan(out[1]) and not math.isnan(out[0]):
                out[1] = float(ti)
        elif not swim and zi < to_swim:
            swim = True
            if math.isnan(out[0]):
                out[0] = float(ti)
    return np.array(out)


def _switches(to_swim: float, to_walk: float) -> Callable[[Setting], Sequence[np.ndarray]]:
    """The times (s) of the first switch to SWIM and of the switch back to WALK that
    these thresholds give on the run's own elevation trace."""
    def predict(s: Setting) -> Sequence[np.ndarray]:
        if s.elevation is None:
            return []
        t, z = s.elevation
        return [switch_times(t, z - s.WATER_LEVEL, to_swim, to_walk)]
    return predict


def _rel(x: float) -> Callable[[Setting], float]:
    return lambda s: x


FREQUENCY_TOL = 0.05   # of the handout's FREQUENCY
LAG_TOL_DEG = 6.0      # the lag_deg tolerance of swim_body_wave
AMPL_TOL = 0.06        # of the handout's amplitude
RATE_TOL = 0.10        # of the handout's FREQUENCY
HOLD_TOL_RAD = 0.35    # the park_angle_rad tolerance of swim_legs
OFFSET_TOL_RAD = 0.04  # on each scripted pair of readings
#: two control steps and a half: when a switch is seen depends on the step it falls in
SWITCH_TOL_S = 0.08


def _f_tol(s: Setting) -> float:
    return FREQUENCY_TOL * s.FREQUENCY


def _frequency_slips() -> list[Slip]:
    factor_slips = (
        ("degrees_for_radians", 180 / math.pi,
         "the phase advances in degrees, not radians (FREQUENCY*360 in place of "
         "FREQUENCY*2*pi): the step is 57.3 times too big", ()),
        ("milliseconds", 1000.0,
         "CONTROL_STEP is not divided by 1000 (milliseconds, not seconds): the step is "
         "1000 times too big", ()),
        ("two_pi_missing", 1 / (2 * math.pi),
         "the 2*pi is missing from the phase update: the step is 2*pi times too small", ()),
        ("two_pi_twice", 2 * math.pi,
         "2*pi is counted twice (sin(2*pi*phase), or 2*pi in the update and again in sin()): "
         "the phase moves 2*pi times too fast", ()),
        ("missing_parentheses_pi_over_2", math.pi / 2,
         "missing parentheses: x / 2 * pi is (x / 2) * pi, not x / (2 * pi), so the phase "
         "moves pi/2 times as fast", ()),
        ("double_phase", 2.0,
         "the phase moves twice as fast as FREQUENCY*2*pi*CONTROL_STEP/1000 (2*phase inside "
         "sin(), or the update done twice per step)", ()),
        ("second_robot_step", 0.5,
         "robot.step() is called twice per pass of the loop: the commands change every "
         "other control step, so the wave runs at half FREQUENCY", (("every_other_step", True),)),
        ("half_phase", 0.5,
         "the phase moves half as fast as FREQUENCY*2*pi*CONTROL_STEP/1000 (phase/2 inside "
         "sin(), or FREQUENCY*pi in the update)", (("every_other_step", False),)),
    )
    return [Slip(name, "frequency", text, _phase_factor(f), _f_tol, requires)
            for name, f, text, requires in factor_slips]


def _lag_slips() -> list[Slip]:
    out = [
        Slip("L_is_6", "lags", "L = 6 in (2*pi/L)*i (the six joints counted, but the "
             "handout's L is 5: the wave spans i = 0..L)",
             lambda s: [_lags_of(2 * math.pi / (s.L + 1))], _rel(LAG_TOL_DEG)),
        Slip("L_minus_1", "lags", "L - 1 in (2*pi/L)*i (or a #define L 4+1 without "
             "parentheses, which makes 2*pi*i/L read 2*pi*i/4 + 1)",
             lambda s: [_lags_of(2 * math.pi / (s.L - 1))], _rel(LAG_TOL_DEG)),
        Slip("lag_two_pi_missing", "lags", "the 2*pi is missing from the (2*pi/L)*i term "
             "(i/L inside sin(), 1/L rad between joints)",
             lambda s: [_lags_of(1 / s.L)], _rel(LAG_TOL_DEG)),
        Slip("lag_degrees_for_radians", "lags", "degrees for radians in the (2*pi/L)*i "
             "term (360/L inside sin(), which takes radians)",
             lambda s: [_lags_of(float((360 / s.L + math.pi) % (2 * math.pi) - math.pi))],
             _rel(LAG_TOL_DEG)),
        Slip("two_waves", "lags", "4*pi/L in place of 2*pi/L: two wavelengths on the body",
             lambda s: [_lags_of(4 * math.pi / s.L)], _rel(LAG_TOL_DEG)),
    ]
    for k in (1, 2):
        for flipped in itertools.combinations(range(6), k):
            names = " and ".join(BODY_NAMES[j] for j in flipped)
            out.append(Slip(
                f"sign_flipped_{'_'.join(str(j + 1) for j in flipped)}", "lags",
                f"the sign is flipped on {names} (its command is the negative of the "
                "wave's): the lags next to it are off by 180 deg",
                lambda s, f=flipped: [_signed_lags(s, f)], _rel(LAG_TOL_DEG)))
    return out


def _amplitude_slips() -> list[Slip]:
    def ampl(s: Setting) -> float:
        return AMPL_TOL * s.SWIM_AMPL
    return [
        Slip("integer_division_i_over_L", "amplitudes",
             "integer division in the envelope: i / L with an int i (in C), or i // L, is 0 "
             "until i reaches L (write (double)i / L in C, i / L in Python)",
             _amps(lambda s: [s.SWIM_AMPL * ((_I // s.L + s.b) // (1 + s.b)),
                              s.SWIM_AMPL * (_I // s.L + s.b) / (1 + s.b)]), ampl),
        Slip("L_is_6_envelope", "amplitudes", "L = 6 in the envelope (i/L + b)/(1 + b)",
             _amps(lambda s: s.SWIM_AMPL * _envelope(s, _I, s.L + 1)), ampl),
        Slip("L_minus_1_envelope", "amplitudes", "L - 1 in the envelope (i/L + b)/(1 + b)",
             _amps(lambda s: s.SWIM_AMPL * _envelope(s, _I, s.L - 1)), ampl),
        Slip("define_without_parentheses_envelope", "amplitudes",
             "a #define L 4+1 without parentheses: i / L reads i / 4 + 1",
             _amps(lambda s: s.SWIM_AMPL * (_I / (s.L - 1) + 1 + s.b) / (1 + s.b)), ampl),
        Slip("missing_parentheses_envelope", "amplitudes",
             "missing parentheses in the envelope: i/L + b/(1 + b) in place of "
             "(i/L + b)/(1 + b)",
             _amps(lambda s: s.SWIM_AMPL * (_I / s.L + s.b / (1 + s.b))), ampl),
        Slip("envelope_reversed", "amplitudes",
             "the envelope runs the wrong way: ((L - i)/L + b)/(1 + b), largest at the head",
             _amps(lambda s: s.SWIM_AMPL * _envelope(s, s.L - _I)), ampl),
    ]


def _walk_slips() -> list[Slip]:
    def ampl(s: Setting) -> float:
        return AMPL_TOL * s.WALK_AMPL
    out = [
        Slip("swim_amplitude_in_walk", "walk_amplitudes",
             "SWIM_AMPL in the walking body in place of WALK_AMPL",
             _amps(lambda s: np.full(6, s.SWIM_AMPL)), ampl),
        Slip("envelope_in_walk", "walk_amplitudes",
             "the swimming envelope (i/L + b)/(1 + b) kept in the walking body",
             _amps(lambda s: s.WALK_AMPL * _envelope(s, _I)), ampl),
        Slip("integer_division_walk_gain", "walk_amplitudes",
             "an integer division in the walking amplitude (a gain such as 3/5 or 2/3 "
             "written with ints is 0)", _amps(lambda s: np.zeros(6)), ampl),
    ]
    for k in (1, 2, 3):
        for flipped in itertools.combinations(range(1, 6), k):
            names = " and ".join(BODY_NAMES[j] for j in flipped)
            phases = np.zeros(6)
            phases[list(flipped)] = 180.0
            out.append(Slip(
                f"walk_sign_flipped_{'_'.join(str(j + 1) for j in flipped)}", "walk_phases",
                f"the sign is flipped on {names}: it bends against the others",
                lambda s, p=phases: [p], _rel(20.0)))
    return out


def _leg_slips() -> list[Slip]:
    def tol(s: Setting) -> float:
        return RATE_TOL * s.FREQUENCY
    out = [
        Slip("legs_double_phase", "leg_rates", "the legs turn with 2*phase: twice per cycle",
             _leg_rates(2.0), tol),
        Slip("legs_second_robot_step", "leg_rates",
             "robot.step() is called twice per pass of the loop: the legs' targets change "
             "every other control step, half a turn per cycle", _leg_rates(0.5), tol,
             (("every_other_step", True),)),
        Slip("legs_degrees_for_radians", "leg_rates",
             "the phase advances in degrees, not radians (FREQUENCY*360 in place of "
             "FREQUENCY*2*pi): the legs turn 57.3 times too fast", _leg_rates(180 / math.pi),
             tol),
        Slip("legs_milliseconds", "leg_rates",
             "CONTROL_STEP is not divided by 1000 (milliseconds, not seconds): the legs "
             "turn 1000 times too fast", _leg_rates(1000.0), tol),
        Slip("legs_two_pi_missing", "leg_rates",
             "the 2*pi is missing from the phase update: the legs turn 2*pi times too slowly",
             _leg_rates(1 / (2 * math.pi)), tol),
    ]
    out += [
        Slip("swim_staircase_in_walk", "leg_jumps",
             "the swimming legs' phase - fmod(phase, 2*pi) is used for the walking legs: "
             "they hold, then jump a whole turn once per cycle (a staircase), where a "
             "walking leg turns with phase itself",
             lambda s: [np.full(4, -1.0)], _rel(0.25), (("legs_staircase", True),)),
        Slip("wrapped_phase_in_walk", "leg_jumps",
             "phase is wrapped (phase %= 2*pi, or fmod(phase, 2*pi) as the leg target): the "
             "targets turn with phase and jump back a whole turn once per cycle, and the "
             "motors follow the raw target, winding the legs back each time",
             lambda s: [np.full(4, 1.0)], _rel(0.25), (("legs_sawtooth", True),)),
    ]
    for k in (1, 2):
        for flipped in itertools.combinations(range(4), k):
            signs = [(-1.0 if j in flipped else 1.0) for j in range(4)]
            names = " and ".join(LEG_NAMES[j] for j in flipped)
            out.append(Slip(
                f"legs_sign_flipped_{'_'.join(str(j + 1) for j in flipped)}", "leg_rates",
                f"-phase on {names} (its target increases while the others' decrease): it "
                "turns backward", _leg_rates(1.0, signs), tol))
    return out


def _hold_slips() -> list[Slip]:
    return [
        Slip("trot_offsets_kept_in_swim", "hold_angles",
             "the walking trot's + pi kept on motor_leg_2 and motor_leg_3 when parking the "
             "legs: they point forward",
             lambda s: [np.array([0.0, math.pi, math.pi, 0.0])], _rel(HOLD_TOL_RAD)),
        Slip("parked_forward", "hold_angles",
             "+ pi added to the parked angle: phase - fmod(phase, 2*pi) + pi points the legs "
             "forward", lambda s: [np.full(4, math.pi)], _rel(HOLD_TOL_RAD)),
    ]


def _avoidance_slips() -> list[Slip]:
    return [
        Slip("avoidance_sign_flipped", "avoidance",
             "spine_offset = eyeL_val - eyeR_val: the sign is flipped, the robot turns toward "
             "the obstacle", _offsets(lambda left, right, o: left - right), _rel(OFFSET_TOL_RAD)),
        Slip("left_eye_only", "avoidance",
             "one eye only: spine_offset reads eyeL_val alone, so an obstacle on the right "
             "gives no bend", _offsets(lambda left, right, o: o - left), _rel(OFFSET_TOL_RAD)),
        Slip("right_eye_only", "avoidance",
             "one eye only: spine_offset reads eyeR_val alone, so an obstacle on the left "
             "gives no bend", _offsets(lambda left, right, o: right - o), _rel(OFFSET_TOL_RAD)),
        Slip("abs_of_difference", "avoidance",
             "abs() of the eyes' difference: the offset is always positive, the robot turns "
             "right whatever side the obstacle is on",
             _offsets(lambda left, right, o: abs(right - left)), _rel(OFFSET_TOL_RAD)),
        Slip("half_gain", "avoidance",
             "spine_offset is half of eyeR_val - eyeL_val (a gain 1/2 where the handout has "
             "none)", _offsets(lambda left, right, o: 0.5 * (right - left)), _rel(OFFSET_TOL_RAD)),
    ]


def _switch_slips() -> list[Slip]:
    def tol(s: Setting) -> float:
        return SWITCH_TOL_S
    return [
        Slip("switch_thresholds_sign_flipped", "switch_times",
             "the thresholds' sign is flipped: WATER_LEVEL + 0.015 and WATER_LEVEL + 0.003 "
             "in place of WATER_LEVEL - 0.015 and WATER_LEVEL - 0.003",
             _switches(TO_SWIM_BELOW, TO_WALK_BELOW), tol),
        Slip("switch_thresholds_swapped", "switch_times",
             "the two thresholds are swapped: SWIM below WATER_LEVEL - 0.003 and WALK above "
             "WATER_LEVEL - 0.015", _switches(-TO_WALK_BELOW, -TO_SWIM_BELOW), tol),
        Slip("walk_threshold_at_water_level", "switch_times",
             "the switch back to WALK is at WATER_LEVEL (the - 0.003 left out): one "
             "threshold both ways, so a robot at the surface walks too late",
             _switches(-TO_SWIM_BELOW, 0.0), tol),
        Slip("swim_threshold_at_water_level", "switch_times",
             "the switch to SWIM is at WATER_LEVEL (the - 0.015 left out): it swims too early",
             _switches(0.0, -TO_WALK_BELOW), tol),
        Slip("switch_at_water_level", "switch_times",
             "both switches at WATER_LEVEL itself (the - 0.015 and - 0.003 left out)",
             _switches(0.0, 0.0), tol),
    ]


#: every slip, by the quantity it shows in; declared once, applied to every measurement
CATALOGUE: tuple[Slip, ...] = tuple(
    _frequency_slips() + _lag_slips() + _amplitude_slips() + _walk_slips() + _leg_slips()
    + _hold_slips() + _avoidance_slips() + _switch_slips())


def _difference(kind: str, predicted: np.ndarray, measured: np.ndarray) -> np.ndarray:
    d = predicted - measured
    if kind == "angle_deg":
        return np.abs((d + 180.0) % 360.0 - 180.0)
    if kind == "angle_rad":
        return np.abs((d + math.pi) % (2 * math.pi) - math.pi)
    return np.abs(d)


def matches(quantity: str, measured: Sequence[float] | np.ndarray, setting: Setting,
            mask: Sequence[bool] | np.ndarray | None = None) -> list[SlipMatch]:
    """Every slip of ``quantity`` whose prediction matches ``measured`` within its
    tolerance (on the values ``mask`` selects; all when None), best first."""
    got = np.asarray(measured, float).ravel()
    keep = np.ones(len(got), bool) if mask is None else np.asarray(mask, bool).ravel()
    if not keep.any() or not np.all(np.isfinite(got[keep])):
        return []
    kind = COMPARE[quantity]
    found: list[SlipMatch] = []
    for slip in CATALOGUE:
        if slip.quantity != quantity:
            continue
        if any(setting.facts.get(fact, False) != want for fact, want in slip.requires):
            continue
        tol = float(slip.tolerance(setting))
        best: SlipMatch | None = None
        for predicted in slip.predict(setting):
            predicted = np.asarray(predicted, float).ravel()
            if predicted.shape != got.shape:
                continue
            err = float(np.max(_difference(kind, predicted[keep], got[keep])))
            if err <= tol and (best is None or err < best.error):
                best = SlipMatch(slip, predicted, got, err, tol)
        if best is not None:
            found.append(best)
    return sorted(found, key=lambda m: m.error / max(m._tolerance, 1e-12))


def named(quantity: str, measured: Sequence[float] | np.ndarray, setting: Setting,
          mask: Sequence[bool] | np.ndarray | None = None) -> SlipMatch | None:
    """The one slip the measurement names, or None when none matches or when several
    slips match (then the numbers cannot tell which it was, and nothing is guessed)."""
    found = matches(quantity, measured, setting, mask)
    return found[0] if len(found) == 1 else None


def every_other_step(commanded: np.ndarray, *, min_rows: int = 16) -> bool:
    """Whether the commands change only every other control step while they move (what a
    second ``robot.step`` per pass of the loop does): of the rows where the moving
    commands change, nearly all are followed by a row where they do not, and back."""
    cmd = np.asarray(commanded, float)
    if len(cmd) < min_rows:
        return False
    changed = np.any(np.abs(np.diff(cmd, axis=0)) > 1e-12, axis=1)
    if changed.sum() < min_rows // 4:
        return False
    alternating = changed[1:] != changed[:-1]
    return bool(np.mean(alternating) >= 0.9 and 0.4 <= np.mean(changed) <= 0.6)


@dataclass(frozen=True)
class PhaseSlip:
    """A frequency slip named by the catalogue, with what sampling makes of it."""

    name: str
    #: the factor on the handout's phase step
    factor: float
    #: what in the phase update gives it, in the handout's terms
    cause: str
    #: the frequency this slip shows at, sampled every control step (Hz)
    seen_hz: float
    #: True when sampling makes the wave seem to run the other way
    reverses: bool
    match: SlipMatch


#: each frequency slip's factor on the handout's phase step
PHASE_FACTORS: dict[str, float] = {
    "degrees_for_radians": 180 / math.pi, "milliseconds": 1000.0,
    "two_pi_missing": 1 / (2 * math.pi), "two_pi_twice": 2 * math.pi,
    "missing_parentheses_pi_over_2": math.pi / 2, "double_phase": 2.0,
    "second_robot_step": 0.5, "half_phase": 0.5,
}


def explain_frequency(measured_hz: float, setting: Setting) -> PhaseSlip | None:
    """The frequency slip the measured (sampled) frequency names, or None."""
    if setting.FREQUENCY <= 0 or setting.dt <= 0:
        return None
    found = named("frequency", [measured_hz], setting)
    if found is None:
        return None
    factor = PHASE_FACTORS[found.slip.name]
    seen, reverses = sampled_hz(factor * 2 * math.pi * setting.FREQUENCY * setting.dt,
                                setting.dt)
    return PhaseSlip(found.slip.name, factor, found.summary, seen, reverses, found)
