"""Task walk_body: a standing wave in walk mode, ``WALK_AMPL * profile[i] * sin(phase)``."""

from __future__ import annotations

import math

import numpy as np

from grader.analysis.waveform import wrap
from grader.tasks.body_fit import BodyFit, fit_bench
from grader.tasks.context import BODY, ScenarioRun, TaskContext
from grader.tasks.definition import TaskDefinition
from grader.tasks.figures import joints_figure
from grader.tasks.result import Diagnostic, TaskResult
from grader.tasks.scoring import Scorecard
from grader.tasks.spec import TaskSpec
from grader.world.recording import MOTOR_NAMES, WALK

DESCRIPTION = (
    "In walk mode (on the stand, GPS elevation above WATER_LEVEL, nothing in sight) the body "
    "commands must be a standing wave WALK_AMPL*sin(phase) (times the walking profile): all "
    "joints in phase (no (2*pi/L)*i term), amplitude WALK_AMPL, frequency FREQUENCY."
)

#: what each part checks, in the handout's terms (the rubric's words)
PART_MEANINGS: dict[str, str] = {
    "match": "the six body commands follow the reference standing wave point by point "
        "(match_nrmse)",
    "frequency": "the body moves at FREQUENCY (frequency_rel)",
    "in_phase": "all six joints move in phase: a standing wave (phase_deg)",
    "amplitude": "each joint's amplitude is WALK_AMPL times its WALK_BODY_PROFILE factor "
        "(amplitude_rel)",
}
SPEC = TaskSpec(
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
    part_meanings=PART_MEANINGS,
)


def _measure(ctx: TaskContext, run: ScenarioRun, t: np.ndarray, cmd: np.ndarray,
             card: Scorecard) -> BodyFit:
    fit = fit_bench(ctx, WALK, run, t, cmd)
    card.metrics.update({
        "frequency_hz": round(fit.got.frequency, 4),
        "amplitudes_rad": np.round(fit.got.amplitudes, 4).tolist(),
        "expected_amplitudes_rad": np.round(fit.expected.amplitudes, 4).tolist(),
        "nrmse": round(fit.aligned.nrmse, 4),
        "reference": fit.source,
    })
    return fit


def _frequency(card: Scorecard, w: BodyFit) -> str | None:
    """The phase update: one beat per cycle of phase, at FREQUENCY."""
    got, expected = w.got, w.expected
    f_err = abs(got.frequency - expected.frequency) / expected.frequency
    if not card.check("frequency", f_err <= w.tol["frequency_rel"], Diagnostic(
            "wrong_frequency",
            f"The walking body moves at {got.frequency:.2f} Hz; expected FREQUENCY = "
            f"{expected.frequency:.2f} Hz ({got.frequency / expected.frequency:.2f} times it; "
            "sin(phase) with phase -= FREQUENCY*2*pi*CONTROL_STEP/1000 at every step beats "
            "once per cycle).",
            measured={"frequency_hz": round(got.frequency, 3)},
            expected={"frequency_hz": round(expected.frequency, 3)})):
        return "wrong_frequency"
    return None


def _in_phase(card: Scorecard, w: BodyFit) -> str | None:
    """A standing wave: every joint's phase relative to the joint that moves most."""
    got, expected, tol = w.got, w.expected, w.tol
    moving = [i for i in range(6) if expected.amplitudes[i] > 1e-6]
    k0 = max(moving, key=lambda i: expected.amplitudes[i])
    rel = np.asarray(wrap(got.phases - got.phases[k0]))
    exp_rel = np.asarray(wrap(expected.phases - expected.phases[k0]))
    err = np.abs(np.asarray(wrap(rel - exp_rel)))[moving]
    card.metrics["phase_vs_joint_deg"] = np.round(np.degrees(rel), 1).tolist()
    if not card.check("in_phase", float(err.max()) <= math.radians(tol["phase_deg"]), Diagnostic(
            "travelling_wave_in_walk",
            f"The walking body joints are not in phase: relative to {MOTOR_NAMES[k0]} they "
            f"are at {np.round(np.degrees(rel), 0).tolist()} deg (expected "
            f"{np.round(np.degrees(exp_rel), 0).tolist()}). Walking uses a standing wave "
            "WALK_AMPL*sin(phase): leave out the (2*pi/L)*i term of the swimming wave.",
            measured={"phase_deg": np.round(np.degrees(rel), 1).tolist()},
            expected={"phase_deg": np.round(np.degrees(exp_rel), 1).tolist(),
                      "tolerance_deg": tol["phase_deg"]})):
        return "travelling_wave_in_walk"
    return None


def _amplitude(card: Scorecard, w: BodyFit) -> str | None:
    """Each joint's amplitude: WALK_AMPL times the walking profile."""
    got, expected, c = w.got, w.expected, w.c
    a_err = np.abs(got.amplitudes - expected.amplitudes)
    limit = w.tol["amplitude_rel"] * np.maximum(expected.amplitudes, c.WALK_AMPL * 0.25)
    if not card.check("amplitude", bool(np.all(a_err <= limit)), Diagnostic(
            "wrong_amplitude",
            f"Walking body amplitudes are {np.round(got.amplitudes, 3).tolist()} rad; expected "
            f"{np.round(expected.amplitudes, 3).tolist()} (WALK_AMPL = {c.WALK_AMPL:g}).",
            measured={"amplitudes_rad": np.round(got.amplitudes, 4).tolist()},
            expected={"amplitudes_rad": np.round(expected.amplitudes, 4).tolist()})):
        return "wrong_amplitude"
    return None


def _match(card: Scorecard, w: BodyFit, found: list[str]) -> None:
    """The waveform as a whole; its own finding only when no part above explains it."""
    nrmse, limit = w.aligned.nrmse, w.tol["match_nrmse"]
    card.check("match", nrmse <= limit, None if found else Diagnostic(
        "waveform_mismatch",
        f"The walking body commands differ from the reference by {nrmse:.0%} RMS "
        "although frequency, phases and amplitudes fit: see the plot.",
        measured={"nrmse": round(nrmse, 4)}, expected={"nrmse_max": limit}))


def grade(ctx: TaskContext) -> TaskResult:
    card = Scorecard(ctx, DESCRIPTION)
    bench = card.opening(WALK, BODY, "The body joints do not move in walk mode: write "
                         "target_angle[i] = WALK_AMPL*sin(phase) + spine_offset for i = 0..5.")
    if bench is None:
        return card.result()
    run, t, cmd = bench
    fit = _measure(ctx, run, t, cmd, card)
    found = [code for code in (check(card, fit) for check in (
        _frequency, _in_phase, _amplitude)) if code is not None]
    _match(card, fit, found)
    card.figures.append(joints_figure(
        "Walk mode: body commands against the reference", t, cmd, fit.aligned.reference,
        list(range(6)), caption=f"{run.name}; reference: {fit.source}, start phase aligned."))
    return card.result()


DEFINITION = TaskDefinition(SPEC, DESCRIPTION, grade, codes=(
    "wrong_frequency",
    "travelling_wave_in_walk",
    "wrong_amplitude",
    "waveform_mismatch",
))
