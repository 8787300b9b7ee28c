"""The slip catalogue (grader.analysis.slips) applied to what each task measured.

After a task is graded, each of its measured quantities (read back from the task's own
metrics, and the recording for what the commands' timing shows) is tested against the
catalogue. Where one slip's predicted values match the measured ones, the finding that
quantity failed carries it as its :class:`Cause` (kind "slip") and says it, with the
numbers; where none does, or where slips with different predictions match alike,
nothing is added: the finding keeps its numbers and the term. One declared table
(:data:`READERS`) says which quantity feeds which findings in which task.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from grader.analysis.median import median
from grader.analysis.slips import (
    TO_SWIM_BELOW,
    TO_WALK_BELOW,
    Setting,
    SlipMatch,
    every_other_step,
    named,
    switch_times,
)
from grader.tasks.context import BODY, LEGS, TaskContext
from grader.tasks.result import Cause, Diagnostic, TaskResult
from grader.world.recording import SWIM, WALK

#: (finding codes the quantity explains, the named slip)
Found = list[tuple[tuple[str, ...], SlipMatch]]


def slip_cause(match: SlipMatch) -> Cause:
    """The :class:`Cause` of a named slip, its numbers as evidence."""
    return Cause("slip", f"The numbers match a typical slip: {match.summary}.",
                 match.evidence())


def _setting(ctx: TaskContext, mode: int, columns: slice, **kw: object) -> Setting:
    bench = ctx.clear_bench(mode)
    dt, facts = 0.032, {"every_other_step": False}
    if bench is not None:
        _run, t, cmd = bench
        if len(t) > 1:
            dt = median(np.diff(t))
        facts["every_other_step"] = every_other_step(cmd[:, columns])
    return Setting.of(ctx.assignment.constants, dt=dt, facts=facts, **kw)  # type: ignore[arg-type]


def _add(found: Found, codes: tuple[str, ...], match: SlipMatch | None) -> None:
    if match is not None:
        found.append((codes, match))


def _swim_body(ctx: TaskContext, m: dict) -> Found:
    found: Found = []
    s = _setting(ctx, SWIM, BODY)
    c = ctx.assignment.constants
    if "frequency_hz" in m:
        _add(found, ("wrong_frequency",), named("frequency", [m["frequency_hz"]], s))
    amps = np.asarray(m.get("amplitudes_rad") or [], float)
    if len(amps) == 6:
        _add(found, ("wrong_amplitude_envelope", "wrong_amplitude", "waveform_mismatch"),
             named("amplitudes", amps, s))
        lags = m.get("neighbour_lags_deg") or []
        moving = np.minimum(amps[:-1], amps[1:]) >= 0.05 * c.SWIM_AMPL
        if len(lags) == 5 and moving.all():
            _add(found, ("wrong_wavelength", "wave_reversed", "waveform_mismatch"),
                 named("lags", lags, s))
    return found


def _walk_body(ctx: TaskContext, m: dict) -> Found:
    found: Found = []
    s = _setting(ctx, WALK, BODY)
    if "frequency_hz" in m:
        _add(found, ("wrong_frequency",), named("frequency", [m["frequency_hz"]], s))
    amps = np.asarray(m.get("amplitudes_rad") or [], float)
    if len(amps) == 6:
        _add(found, ("wrong_amplitude", "waveform_mismatch"), named("walk_amplitudes", amps, s))
        phases = np.asarray(m.get("phase_vs_joint_deg") or [], float)
        if len(phases) == 6 and bool(np.all(amps >= 0.05 * s.WALK_AMPL)):
            _add(found, ("travelling_wave_in_walk", "waveform_mismatch"),
                 named("walk_phases", phases - phases[0], s))
    return found


def _walk_legs(ctx: TaskContext, m: dict) -> Found:
    found: Found = []
    rates = m.get("turns_per_s") or []
    shapes = m.get("leg_shapes") or []
    if len(rates) == 4:
        s = _setting(ctx, WALK, LEGS)
        if shapes == ["continuous"] * 4:
            _add(found, ("wrong_frequency", "walks_backward"), named("leg_rates", rates, s))
    jumps = m.get("leg_jumps_per_cycle") or []
    if len(jumps) == 4 and len(shapes) == 4:
        s = _setting(ctx, WALK, LEGS)
        s.facts.update({"legs_staircase": set(shapes) == {"staircase"},
                        "legs_sawtooth": set(shapes) == {"sawtooth"}})
        _add(found, ("legs_not_rotating",), named("leg_jumps", jumps, s))
    return found


def _swim_legs(ctx: TaskContext, m: dict) -> Found:
    found: Found = []
    held = m.get("hold_angle_rad") or []
    if len(held) == 4:
        s = _setting(ctx, SWIM, LEGS)
        _add(found, ("legs_wrong_angle",), named("hold_angles", held, s))
    return found


def _avoidance(ctx: TaskContext, m: dict) -> Found:
    found: Found = []
    segments = m.get("bench_segments") or []
    if not segments:
        return found
    eyes = tuple((float(g["eyeL_val"]), float(g["eyeR_val"])) for g in segments)
    offsets = [float(g["offset_rad"]) for g in segments]
    s = Setting.of(ctx.assignment.constants, open_reading=ctx.open_eye_reading(), eyes=eyes)
    _add(found, ("turns_toward_obstacle", "no_avoidance", "offset_not_growing"),
         named("avoidance", offsets, s))
    return found


def _first_switches(switches: list[dict]) -> list[float]:
    """The time of the first switch to SWIM and of the first switch back to WALK after it."""
    to_swim = next((float(s["t_s"]) for s in switches if s["to"] == "swim"), math.nan)
    to_walk = next((float(s["t_s"]) for s in switches
                    if s["to"] == "walk" and float(s["t_s"]) > to_swim), math.nan)
    return [to_swim, to_walk]


def _switch(ctx: TaskContext, m: dict) -> Found:
    found: Found = []
    run = ctx.runs.get(m.get("switch_scenario", ""))
    if run is None or run.recording is None or not m.get("switches"):
        return found
    rec = run.recording
    s = Setting.of(ctx.assignment.constants, elevation=(rec.t, rec.gps[:, 2]))
    measured = np.array(_first_switches(m["switches"]))
    # the commands answer the elevation read one step before: the same delay as the
    # handout's own switches show against its thresholds on this trace
    handout = switch_times(rec.t, rec.gps[:, 2] - s.WATER_LEVEL, -TO_SWIM_BELOW,
                           -TO_WALK_BELOW)
    expected = np.array(_first_switches(m.get("expected_switches") or []))
    delay = np.nan_to_num(expected - handout)
    _add(found, ("wrong_switch_elevation",), named("switch_times", measured - delay, s))
    return found


#: task id -> what of its metrics the catalogue tests, and which findings it explains
READERS: dict[str, Callable[[TaskContext, dict], Found]] = {
    "swim_body_wave": _swim_body,
    "walk_body": _walk_body,
    "walk_legs": _walk_legs,
    "swim_legs": _swim_legs,
    "obstacle_avoidance": _avoidance,
    "amphibious_course": _switch,
}


def _targets(result: TaskResult, codes: tuple[str, ...]) -> list[Diagnostic]:
    return [d for d in result.diagnostics if d.code in codes and d.severity != "info"
            and (d.cause is None or d.cause.kind != "slip")]


def attach_slips(ctx: TaskContext, result: TaskResult) -> None:
    """Give the findings of ``result`` the slips their measurements name, in place.

    Every finding the quantity explains carries the slip as its cause; the first of them
    (in the task's order) also says it, so that a slip is told once."""
    reader = READERS.get(result.id)
    if reader is None or result.status == "passed":
        return
    for codes, match in reader(ctx, result.metrics):
        targets = _targets(result, codes)
        if not targets:
            continue
        cause = slip_cause(match)
        for diag in targets:
            diag.cause = cause
        first = targets[0]
        if match.summary not in first.message:
            first.message = f"{first.message} {cause.summary}"
