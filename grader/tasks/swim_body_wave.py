"""Task swim_body_wave: the six body commands in swim mode against the handout's wave.

Reads a bench run in swim mode with nothing in sight (and, if the scenario set has
one, a world run in open water for the forward speed). Every term of
``SWIM_AMPL * ((i/L + b)/(1 + b)) * sin((2*pi/L)*i + phase)`` is measured by fitting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from grader.analysis.median import median
from grader.analysis.slips import PhaseSlip, Setting, every_other_step, explain_frequency
from grader.analysis.waveform import BodyWave, wrap
from grader.tasks.body_fit import BodyFit, fit_bench
from grader.tasks.context import BODY, BODY_LIMIT_RAD, ScenarioRun, TaskContext
from grader.tasks.definition import TaskDefinition
from grader.tasks.figures import joints_figure, path_figure
from grader.tasks.result import Diagnostic, TaskResult
from grader.tasks.scoring import Scorecard
from grader.tasks.spec import TaskSpec
from grader.world.recording import SWIM

DESCRIPTION = (
    "In swim mode (robot on a stand, GPS elevation below WATER_LEVEL, nothing in sight) the "
    "six body commands target_angle[0..5] are fitted with sinusoids and compared with "
    "SWIM_AMPL*((i/L+b)/(1+b))*sin((2*pi/L)*i + phase): frequency (the phase update), "
    "direction of travel (phase must decrease, so the wave runs head to tail), wavelength "
    "(the (2*pi/L)*i term), amplitude (SWIM_AMPL), envelope ((i/L+b)/(1+b)), and the whole "
    "waveform. In open water the wave must push the robot forward."
)

#: what each part checks, in the handout's terms (the rubric's words)
PART_MEANINGS: dict[str, str] = {
    "match": "the six body commands follow the reference wave point by point (match_nrmse)",
    "frequency": "the wave's frequency is FREQUENCY (frequency_rel)",
    "direction": "the wave travels from head to tail: phase decreases",
    "wavelength": "neighbouring joints lag by 2*pi/L (lag_deg)",
    "amplitude": "the mean amplitude is SWIM_AMPL (amplitude_rel)",
    "envelope": "the amplitude grows along the body as (i/L + b)/(1 + b) (envelope_abs)",
    "swims_forward": "the wave pushes the robot forward in open water (min_swim_speed_bl_s)",
}
SPEC = TaskSpec(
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
    world_parts=("swims_forward",),
    part_meanings=PART_MEANINGS,
)


def _deg(x: float) -> float:
    return round(math.degrees(x), 1)


def _closest_term(got: BodyWave, expected: BodyWave, tol: dict[str, float],
                  clipped: bool) -> str:
    """Which term of the formula is nearest its tolerance, said with its numbers."""
    mean_a, exp_a = float(got.amplitudes.mean()), float(expected.amplitudes.mean())
    terms = {
        "the frequency": (abs(got.frequency - expected.frequency) / expected.frequency
                          / tol["frequency_rel"],
                          f"{got.frequency:.2f} Hz against {expected.frequency:.2f}"),
        "the wavelength, the (2*pi/L)*i term": (
            abs(abs(got.mean_lag) - abs(expected.mean_lag)) / math.radians(tol["lag_deg"]),
            f"{_deg(abs(got.mean_lag))} deg between joints against "
            f"{_deg(abs(expected.mean_lag))}"),
        "the amplitude SWIM_AMPL": (abs(mean_a - exp_a) / max(exp_a, 1e-9) / tol["amplitude_rel"],
                                    f"{mean_a:.3f} rad against {exp_a:.3f}"),
        "the envelope (i/L+b)/(1+b)": (
            float(np.max(np.abs(got.envelope - expected.envelope))) / tol["envelope_abs"],
            f"{np.round(got.amplitudes, 2).tolist()} against "
            f"{np.round(expected.amplitudes, 2).tolist()} rad"),
    }
    name, (ratio, numbers) = max(terms.items(), key=lambda kv: kv[1][0])
    offsets = float(np.max(np.abs(got.offsets)))
    if offsets > 0.1:
        return (f"the body is bent by a constant offset of up to {offsets:.2f} rad with nothing "
                "in sight (spine_offset must be 0 then)")
    # a single joint's lag is not seen in the mean lag (a sign flipped on one joint)
    lag_off = np.degrees(np.abs(np.asarray(wrap(got.lags - expected.lags))))
    clip = "; the commands also reach the joint limits, which clips the wave" if clipped else ""
    if float(np.max(lag_off)) > tol["lag_deg"]:
        return (f"the lags between neighbouring joints differ from one another "
                f"({[_deg(x) for x in got.lags]} deg against {_deg(expected.mean_lag)} each)"
                + clip)
    if ratio < 0.5:  # no term is near its tolerance: none is pointed at
        return "every term is well within its tolerance" + clip + ": look at the plot"
    return f"the term nearest its tolerance is {name} ({numbers}){clip}: look at the plot"


@dataclass(frozen=True)
class _Wave(BodyFit):
    """The fit, and why the frequency is off when a phase step explains it (else None)."""

    slip: PhaseSlip | None = None


def _measure(ctx: TaskContext, run: ScenarioRun, t: np.ndarray, cmd: np.ndarray,
             card: Scorecard) -> _Wave:
    fit = fit_bench(ctx, SWIM, run, t, cmd)
    got, expected, tol, c = fit.got, fit.expected, fit.tol, fit.c
    card.metrics.update({
        "frequency_hz": round(got.frequency, 4),
        "expected_frequency_hz": round(expected.frequency, 4),
        "amplitudes_rad": np.round(got.amplitudes, 4).tolist(),
        "expected_amplitudes_rad": np.round(expected.amplitudes, 4).tolist(),
        "neighbour_lags_deg": [_deg(x) for x in got.lags],
        "mean_lag_deg": _deg(got.mean_lag),
        "expected_mean_lag_deg": _deg(expected.mean_lag),
        "wavelength_joints": round(got.wavelength_joints, 3) if math.isfinite(
            got.wavelength_joints) else None,
        "offsets_rad": np.round(got.offsets, 4).tolist(),
        "nrmse": round(fit.aligned.nrmse, 4),
        "reference": fit.source,
    })
    f_err = abs(got.frequency - expected.frequency) / expected.frequency
    dt = median(np.diff(t)) if len(t) > 1 else c.CONTROL_STEP / 1000.0
    setting = Setting.of(c, dt=dt, facts={"every_other_step": every_other_step(cmd[:, BODY])})
    slip = explain_frequency(got.frequency, setting) if f_err > tol["frequency_rel"] else None
    if slip:
        card.metrics["phase_step_factor"] = round(slip.factor, 3)
    return _Wave(**vars(fit), slip=slip)


def _frequency(card: Scorecard, w: _Wave) -> str | None:
    """The phase update (or a factor on phase inside sin)."""
    got, expected, tol, slip = w.got, w.expected, w.tol, w.slip
    f_err = abs(got.frequency - expected.frequency) / expected.frequency
    cause = (f": {slip.cause}" + (" (sampled every control step it even seems to run "
                                  "backward)" if slip.reverses else "")
             if slip else f", {got.frequency / expected.frequency:.2f} times FREQUENCY")
    if card.check("frequency", f_err <= tol["frequency_rel"], Diagnostic(
            "wrong_frequency",
            f"The body wave beats at {got.frequency:.2f} Hz as sampled every control step; "
            f"expected FREQUENCY = {expected.frequency:.2f} Hz{cause}."
            + ("" if slip and slip.name == "second_robot_step" else
               " The phase update is phase -= FREQUENCY*2*pi*CONTROL_STEP/1000, and sin() "
               "takes phase itself (not a multiple of it)."),
            measured={"frequency_hz": round(got.frequency, 3)},
            expected={"frequency_hz": round(expected.frequency, 3),
                      "tolerance_rel": tol["frequency_rel"]})) is False:
        return "wrong_frequency"
    return None


def _travelling(w: _Wave) -> bool:
    """Whether neighbouring joints lag at all (a wave that travels, either way)."""
    return abs(w.got.mean_lag) >= math.radians(5)


#: a joint whose fitted amplitude is below this (rad) does not move: it has no phase
STILL_JOINT_RAD = 0.02


def _lag_unmeasurable(card: Scorecard, w: _Wave) -> bool:
    """True (direction and wavelength not judged, saying why) when no two neighbouring
    joints both move: there is no phase lag to measure, so no term of the lag is wrong
    for all the numbers show; the amplitudes' findings say what is."""
    amps = w.got.amplitudes
    moving = amps >= STILL_JOINT_RAD
    if bool(np.any(moving[:-1] & moving[1:])):
        return False
    still = [f"motor_{i + 1}" for i in range(6) if not moving[i]]
    parts = ("amplitude", "envelope")
    reason = (f"No phase lag between neighbouring joints can be measured: {', '.join(still)} "
              f"do not move (amplitudes {np.round(amps, 3).tolist()} rad), so the direction "
              "of the wave and its wavelength cannot be judged.")
    credit, cause = card.depends_credit(parts=parts), card.cause(parts=parts)
    card.not_judged("direction", reason, credit, cause)
    card.not_judged("wavelength", reason, credit, cause, said=True)
    return True


def _direction(card: Scorecard, w: _Wave) -> str | None:
    """The sign of the neighbour lag (seen the other way when sampling reverses it)."""
    if _lag_unmeasurable(card, w):
        return None
    lag, exp_lag = w.got.mean_lag, w.expected.mean_lag
    reversed_by_sampling = bool(w.slip and w.slip.reverses)
    head_to_tail = (math.copysign(1, lag) == math.copysign(1, exp_lag)) != reversed_by_sampling
    if not _travelling(w):
        card.check("direction", False, Diagnostic(
            "wrong_wavelength",
            f"All body joints move in phase (mean lag {_deg(lag)} deg between neighbours): "
            "there is no travelling wave. Add the term (2*pi/L)*i inside sin(), with i the "
            "joint index.",
            measured={"mean_lag_deg": _deg(lag)}, expected={"mean_lag_deg": _deg(exp_lag)}))
        return "wrong_wavelength"
    if not card.check("direction", head_to_tail, Diagnostic(
            "wave_reversed",
            "The wave travels from tail to head, which swims the robot backward: each joint "
            f"is {_deg(-lag)} deg ahead of the one before it instead of behind. The phase must "
            "decrease: phase -= FREQUENCY*2*pi*CONTROL_STEP/1000, and use sin((2*pi/L)*i + "
            "phase), not sin((2*pi/L)*i - phase).",
            measured={"mean_lag_deg": _deg(lag)}, expected={"mean_lag_deg": _deg(exp_lag)})):
        return "wave_reversed"
    return None


def _wavelength(card: Scorecard, w: _Wave) -> str | None:
    """The size of the neighbour lag: the (2*pi/L)*i term."""
    lag, exp_lag, tol, c = w.got.mean_lag, w.expected.mean_lag, w.tol, w.c
    if "direction" in card.metrics.get("not_judged", {}):
        return None  # no lag to measure (said once, by the direction)
    if not _travelling(w):
        card.check("wavelength", False)  # said by the direction's finding
        return None
    lag_err = abs(abs(lag) - abs(exp_lag))
    if not card.check("wavelength", lag_err <= math.radians(tol["lag_deg"]), Diagnostic(
            "wrong_wavelength",
            f"Neighbouring joints are {_deg(abs(lag))} deg apart, so the body holds "
            f"{5 * abs(lag) / (2 * math.pi):.2f} wavelengths from motor_1 to motor_6; expected "
            f"{_deg(abs(exp_lag))} deg (the term (2*pi/L)*i with L = {c.L:g}"
            + (f"; {_deg(abs(lag))} deg is 2*pi/{2 * math.pi / abs(lag):.3g}" if abs(lag) > 0
               else "") + ").",
            measured={"mean_lag_deg": _deg(abs(lag))},
            expected={"mean_lag_deg": _deg(abs(exp_lag)), "tolerance_deg": tol["lag_deg"]})):
        return "wrong_wavelength"
    return None


def _amplitude(card: Scorecard, w: _Wave) -> str | None:
    """SWIM_AMPL: the mean amplitude over the joints; the largest one when the envelope
    is wrong (its shape moves the mean: the largest joint's amplitude is SWIM_AMPL times
    the envelope's largest factor whatever the shape, so SWIM_AMPL is not blamed for the
    envelope's mistake)."""
    shape_wrong = card.components.get("envelope", 1.0) < 1.0
    if shape_wrong:
        got_a, exp_a = float(w.got.amplitudes.max()), float(w.expected.amplitudes.max())
        what = "largest amplitude (the envelope aside)"
    else:
        got_a, exp_a = float(w.got.amplitudes.mean()), float(w.expected.amplitudes.mean())
        what = "mean amplitude"
    if not card.check("amplitude", abs(got_a - exp_a) <= w.tol["amplitude_rel"] * exp_a,
                      Diagnostic(
            "wrong_amplitude",
            f"The body wave's {what} is {got_a:.3f} rad; expected {exp_a:.3f} rad "
            f"(SWIM_AMPL = {w.c.SWIM_AMPL:g} times the envelope (i/L+b)/(1+b)).",
            measured={"amplitude_rad": round(got_a, 4), "judged_on": what},
            expected={"amplitude_rad": round(exp_a, 4),
                      "tolerance_rel": w.tol["amplitude_rel"]})):
        return "wrong_amplitude"
    return None


def _envelope(card: Scorecard, w: _Wave) -> str | None:
    """The amplitude's shape along the body: (i/L + b)/(1 + b)."""
    got, expected, c = w.got, w.expected, w.c
    env, exp_env = got.envelope, expected.envelope
    env_err = float(np.max(np.abs(env - exp_env)))
    slope = float(np.polyfit(np.arange(6), got.amplitudes, 1)[0])
    exp_slope = float(np.polyfit(np.arange(6), expected.amplitudes, 1)[0])
    if exp_slope > 0 and slope < -1e-3:
        shape = "it shrinks from head to tail: the envelope is on the wrong end"
    elif exp_slope > 0 and abs(slope) <= 0.2 * exp_slope:
        shape = "it is the same on every joint: the envelope is missing"
    else:
        shape = "its shape along the body differs from the envelope"
    card.metrics["envelope"] = np.round(env, 3).tolist()
    if not card.check("envelope", env_err <= w.tol["envelope_abs"], Diagnostic(
            "wrong_amplitude_envelope",
            f"Amplitude per joint is {np.round(got.amplitudes, 2).tolist()} rad; {shape}. "
            f"Expected {np.round(expected.amplitudes, 2).tolist()}: it must grow from head to "
            f"tail as (i/L + b)/(1 + b) with L = {c.L:g}, b = {c.b:g}.",
            measured={"amplitudes_rad": np.round(got.amplitudes, 4).tolist()},
            expected={"amplitudes_rad": np.round(expected.amplitudes, 4).tolist(),
                      "tolerance": w.tol["envelope_abs"]})):
        return "wrong_amplitude_envelope"
    return None


def _match(card: Scorecard, w: _Wave, found: list[str]) -> None:
    """The waveform as a whole; its own finding only when no term above explains it."""
    aligned, tol = w.aligned, w.tol
    card.check("match", aligned.nrmse <= tol["match_nrmse"], None if found else Diagnostic(
        "waveform_mismatch",
        f"The body commands differ from the reference wave by {aligned.nrmse:.0%} RMS "
        "(after aligning the start phase) although each term is within its tolerance: "
        + _closest_term(w.got, w.expected, tol, clipped=bool(
            np.any(np.abs(w.body) >= BODY_LIMIT_RAD - 1e-6))) + ".",
        measured={"nrmse": round(aligned.nrmse, 4)}, expected={"nrmse_max": tol["match_nrmse"]}))


#: the parts measured on the stand, whose mistakes decide how the robot swims
BENCH_PARTS = ("frequency", "direction", "wavelength", "amplitude", "envelope", "match")


def _swims_forward(ctx: TaskContext, card: Scorecard, world: ScenarioRun,
                   found: list[str]) -> None:
    """Closed loop: does the wave push the robot forward in open water?"""
    tol = ctx.config.tolerances
    speed = world.summary.get("forward_speed_bl_s")
    if speed is None:
        return
    card.metrics[f"{world.name}_forward_speed_bl_s"] = round(float(speed), 4)
    need = tol["min_swim_speed_bl_s"]
    code = "swims_backward" if speed < 0 else "slow_swim"
    wave_ok = card.components.get("direction", 0.0) >= 1.0
    if speed < 0 and not wave_ok:
        because = " (it goes backward: the wave runs tail to head on the stand too)."
    elif found:
        because = "."  # the cause names the bench findings it follows from
    else:
        because = (": the wave on the stand is right, so look at what differs in the water "
                   "(the mode of your commands there, the spine offset).")
    fig = path_figure(world)
    if fig is not None:
        card.figures.append(fig)
    flips = ctx.mode_flips(world)
    if flips and speed < need:
        z = median(world.recording.gps[:, 2]) if world.recording else 0.0
        card.metrics[f"{world.name}_command_mode_switches"] = flips
        card.not_judged("swims_forward", (
            f"In {world.name} your commands switch between walking and swimming {flips} "
            f"times while the robot floats (head at about {z:+.3f} m): how fast it swims "
            "there shows the mode switch, which amphibious_course judges, not the wave "
            f"({speed:+.2f} body lengths/s; at least {need:.2f} expected)."), 0.0)
        return
    card.judge("swims_forward", speed >= need, Diagnostic(
        code,
        f"In {world.name} the robot swims at {speed:+.2f} body lengths/s along its heading; "
        f"at least {need:.2f} is expected" + because,
        measured={"forward_speed_bl_s": round(float(speed), 3)},
        expected={"min_forward_speed_bl_s": need}), parts=BENCH_PARTS)


def grade(ctx: TaskContext) -> TaskResult:
    card = Scorecard(ctx, DESCRIPTION)
    bench = card.opening(SWIM, BODY, "The body joints target_angle[0..5] do not move in swim "
                         "mode: write the swimming body wave "
                         "SWIM_AMPL*((i/L+b)/(1+b))*sin((2*pi/L)*i + phase).")
    if bench is None:
        return card.result()
    run, t, cmd = bench
    wave = _measure(ctx, run, t, cmd, card)
    # the amplitudes before the lags: a joint that does not move has no phase to lag by
    found = [code for code in (check(card, wave) for check in (
        _frequency, _envelope, _amplitude, _direction, _wavelength)) if code is not None]
    _match(card, wave, found)
    card.figures.append(joints_figure(
        "Swim mode: body commands against the reference", t, cmd, wave.aligned.reference,
        list(range(6)), caption=f"{run.name}; reference: {wave.source}, start phase aligned."))
    for world in ctx.world_runs():
        _swims_forward(ctx, card, world, found)
    return card.result()


DEFINITION = TaskDefinition(SPEC, DESCRIPTION, grade, codes=(
    "wrong_frequency",
    "wave_reversed",
    "wrong_wavelength",
    "wrong_amplitude",
    "wrong_amplitude_envelope",
    "waveform_mismatch",
    "swims_backward",
    "slow_swim",
))
