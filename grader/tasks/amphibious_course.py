"""Task amphibious_course: the switch between walking and swimming, and the sample world.

Two kinds of run feed it. On the stand (``bench_mode_switch``) the GPS elevation is
scripted to sink through WATER_LEVEL - 0.015 and rise back through WATER_LEVEL - 0.003:
from the commands alone, the controller must switch at those elevations (the sample's
hysteresis), park the legs at the switch to swimming (0 mod 2*pi, or the sample's -pi/2),
and hand the phase over
to the walking legs at the switch back (the legs carry on without a jump).
In ``webots_world`` (started on the slope, the body held straight while walking: see
docs/grading.md) the robot must walk down to the water, switch to swimming (its commands
become a travelling wave) and swim on without touching the islands or the walls.

Every part is judged on what the run shows; a failure that follows from a failed
prerequisite (the parked legs: swim_legs; the walking legs: walk_legs; the wave:
swim_body_wave) is charged there, and its finding names it.
"""

from __future__ import annotations

import math

import numpy as np

from grader.analysis.legs import TWO_PI, circular_distance
from grader.analysis.median import median
from grader.analysis.mode_switch import (
    Switch,
    command_modes,
    expected_modes,
    parked_rows,
    switches,
)
from grader.analysis.waveform import fit_body
from grader.tasks.context import SAMPLE_PARK_RAD, ScenarioRun, TaskContext
from grader.tasks.definition import TaskDefinition
from grader.tasks.figures import path_figure
from grader.tasks.result import Diagnostic, Figure, Series, TaskResult
from grader.tasks.scoring import Scorecard
from grader.tasks.spec import TaskSpec
from grader.world.gait_mode import TO_SWIM_BELOW_SURFACE, TO_WALK_BELOW_SURFACE
from grader.world.recording import MODE_NAMES, MOTOR_NAMES, SWIM, WALK, Recording

DESCRIPTION = (
    "On the stand, with the GPS elevation scripted to sink below WATER_LEVEL - 0.015 and "
    "rise back above WATER_LEVEL - 0.003, the commands must switch to swimming and back at "
    "those elevations (the given mode switch, with its hysteresis), the legs must be parked "
    "(0 mod 2*pi, or the sample's -pi/2) at the switch to swimming, and at the switch back "
    "the walking legs must carry "
    "on without a jump (phase = target_angle[6]: whichever leg numbering, one leg moves by a "
    "step of phase and none by a whole turn). Every switch counts: one that chatters is "
    "seen. In webots_world, "
    "started on the slope, the robot must walk down to the water within the time limit, "
    "switch to swimming there (a travelling body wave), swim on, and never touch the "
    "islands or the walls. While it walks there the body is held straight by the stand-in "
    "fixture: walking with the handout's C-shaped body is chaotic, and a course equal "
    "controllers pass or fail by chance would be unfair."
)

#: what each part checks, in the handout's terms (the rubric's words)
PART_MEANINGS: dict[str, str] = {
    "switch_elevation": "on the stand, the commands switch to swimming when the GPS elevation "
        "sinks below WATER_LEVEL - 0.015 and back when it rises above WATER_LEVEL - 0.003 "
        "(switch_rows, mode_feature_rad)",
    "legs_parked_at_switch": "at the switch to swimming the legs are parked backward "
        "(park_angle_rad)",
    "phase_handover": "at the switch back to walking the legs carry on without a jump: phase = "
        "target_angle[6] (handover_jump_rad)",
    "reached_water": "started on the slope, the robot reaches the water (reach_water_within_s)",
    "mode_transition": "it switches to swimming once in the water",
    "swims_on": "it swims on in the water (min_swim_s, min_swim_distance_m)",
    "avoids_walls": "it touches no island or wall (max_wall_contacts)",
}
SPEC = TaskSpec(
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
        "park_angle_rad": (0.35, "parked legs' distance from 0 mod 2*pi (or the sample's "
                           "-pi/2)"),
        "handover_jump_rad": (0.2, "leg 1 jump at SWIM->WALK beyond a phase step"),
        "reach_water_within_s": (15.0, "time allowed to reach the water (s)"),
        "min_swim_s": (4.0, "time to spend swimming after the switch (s)"),
        "min_swim_distance_m": (0.5, "distance to swim after the switch (m)"),
        "max_wall_contacts": (0.0, "control steps in contact with a wall or island"),
    },
    world_parts=("reached_water", "mode_transition", "swims_on", "avoids_walls"),
    part_meanings=PART_MEANINGS,
)

#: rows (of the template's 32 ms; the same time at any control step) after the switch to
#: swimming over which the legs must stay parked
PARKED_ROWS = 4
#: the first command row in which a switch can be seen (row 0 holds the targets set
#: before the controller's first step)
FIRST_ROW = 2

def grade(ctx: TaskContext) -> TaskResult:
    card = Scorecard(ctx, DESCRIPTION)
    benches = [r for r in ctx.runs.values()
               if r.scenario.is_bench and r.recording is not None and r.recording.n]
    worlds = [r for r in ctx.world_runs() if r.recording is not None and r.recording.n]
    if not benches and not worlds:
        card.fail_all(Diagnostic("no_motion", "No run to judge the course on."))
        return card.result()
    if benches:
        _bench_switch(ctx, card, benches[0])
    if worlds:
        _course(ctx, card, worlds[0])
    return card.result()


def _switch_text(s: Switch) -> str:
    return (f"to {MODE_NAMES[s.to_mode].upper()} at t = {s.t:.2f} s, elevation "
            f"{s.elevation:+.4f} m")


def _bench_switch(ctx: TaskContext, card: Scorecard, run: ScenarioRun) -> None:
    """The mode switch from the commands, GPS elevation scripted (bench_mode_switch)."""
    tol = ctx.config.tolerances
    c = ctx.assignment.constants
    rec = run.recording
    assert rec is not None
    cmd = rec.commanded
    z = rec.gps[:, 2]
    card.metrics["switch_scenario"] = run.name
    if float(np.max(np.ptp(cmd, axis=0))) < 1e-6:
        diag = Diagnostic("no_motion", f"In {run.name} the commands never change: nothing "
                          "shows a switch between walking and swimming.")
        card.check("switch_elevation", False, diag)
        card.check("legs_parked_at_switch", False)
        card.check("phase_handover", False)
        return
    expected_rows = expected_modes(rec.mode)
    modes, feature = command_modes(cmd, expected_rows, c.WALK_BODY_PROFILE,
                                   tol["mode_feature_rad"])
    wanted = switches(expected_rows, rec.t, z, min_rows=1)
    # every switch counts (a chattering switch must show), after the first rows, which
    # hold the targets set before the controller's first step
    found = switches(modes, rec.t, z, min_rows=1, start=FIRST_ROW)
    card.metrics["switch_feature"] = feature
    card.metrics["expected_switches"] = [
        {"to": MODE_NAMES[s.to_mode], "t_s": round(s.t, 3), "elevation_m": round(s.elevation, 4)}
        for s in wanted]
    card.metrics["switches"] = [
        {"to": MODE_NAMES[s.to_mode], "t_s": round(s.t, 3), "elevation_m": round(s.elevation, 4)}
        for s in found]
    card.figures.append(_switch_figure(run, modes, expected_rows))
    to_swim = f"WATER_LEVEL - {TO_SWIM_BELOW_SURFACE:g}"
    to_walk = f"WATER_LEVEL - {TO_WALK_BELOW_SURFACE:g}"

    matched: dict[int, Switch | None] = {}
    for want in wanted:
        same = [s for s in found if s.to_mode == want.to_mode]
        best = min(same, key=lambda s: abs(s.row - want.row), default=None)
        ok = best is not None and abs(best.row - want.row) <= tol["switch_rows"]
        matched[want.to_mode] = best if ok else None
    card.metrics["switch_count"] = len(found)
    if not found:
        card.check("switch_elevation", False, Diagnostic(
            "no_mode_transition",
            f"In {run.name} the GPS elevation sinks from {z.max():+.3f} m to {z.min():+.3f} m "
            "and rises back, but the commands never change between walking and swimming "
            f"(judged from the {feature}). Keep the given mode switch: SWIM when the "
            f"elevation is below {to_swim}, WALK again when it is above {to_walk}, and "
            "let locomotion choose the swimming or the walking expressions.",
            measured={"switches": []},
            expected={"switches": card.metrics["expected_switches"]}))
    elif len(found) > len(wanted):
        # every switch counts: a switch without (or with swapped) hysteresis chatters
        extra = found[len(wanted):] if len(wanted) else found
        first = min(extra, key=lambda s: s.row)
        card.check("switch_elevation", False, Diagnostic(
            "wrong_switch_elevation",
            f"In {run.name} the commands switch between walking and swimming {len(found)} "
            f"times where the GPS elevation crosses the thresholds {len(wanted)} times "
            f"(first extra switch {_switch_text(first)}): the mode chatters back and forth. "
            f"The given switch has hysteresis: SWIM when the elevation falls below "
            f"{to_swim}, WALK only when it rises above {to_walk}; with the thresholds swapped "
            "or one threshold both ways, a robot at the surface switches at every step. "
            "Keep the given thresholds.",
            measured={"switch_count": len(found), "switches": card.metrics["switches"]},
            expected={"switch_count": len(wanted),
                      "switches": card.metrics["expected_switches"]}))
    else:
        wrong = len(found) != len(wanted) or any(m is None for m in matched.values())
        card.check("switch_elevation", not wrong, Diagnostic(
            "wrong_switch_elevation",
            f"In {run.name} the commands switch "
            + "; ".join(_switch_text(s) for s in found)
            + ". Expected "
            + "; ".join(_switch_text(s) for s in wanted)
            + f": SWIM when the elevation falls below {to_swim}, WALK only when it rises "
            f"above {to_walk} (the hysteresis keeps a robot bobbing at the surface from "
            "switching back and forth). Keep the given thresholds.",
            measured={"switches": card.metrics["switches"]},
            expected={"switches": card.metrics["expected_switches"],
                      "tolerance_rows": tol["switch_rows"]}))
    switch_credit = card.components.get("switch_elevation", 0.0)

    # legs parked at the switch to swimming
    into_swim = matched.get(SWIM)
    if into_swim is None:
        card.not_judged("legs_parked_at_switch",
                        "No switch to swimming at the right elevation to look at the legs.",
                        switch_credit)
    else:
        k = into_swim.row
        rows = slice(k, min(k + rec.rows_spanning(PARKED_ROWS * 0.032), rec.n))
        legs = cmd[rows, 6:]
        held = bool(np.all(parked_rows(cmd[:, 6:], tol["mode_feature_rad"])[rows]))
        # the handout's 0 mod 2*pi (down in Webots) or the sample's -pi/2 (backward)
        away = float(min(np.max(circular_distance(legs, 0.0)),
                         np.max(circular_distance(legs, SAMPLE_PARK_RAD)))
                     ) if len(legs) else math.pi
        card.metrics["legs_at_switch_rad"] = np.round(cmd[k, 6:], 4).tolist()
        card.metrics["legs_at_switch_from_backward_rad"] = round(away, 4)
        card.judge("legs_parked_at_switch", held and away <= tol["park_angle_rad"], Diagnostic(
            "legs_not_parked",
            f"At the switch to swimming (t = {into_swim.t:.2f} s) the leg targets are "
            f"{np.round(cmd[k, 6:], 3).tolist()} rad"
            + ("" if held else ", and they do not stay put")
            + f"; all four must be parked at 0 modulo 2*pi (up to {away:.2f} rad away): "
            "phase - fmod(phase, 2*pi), as the given switch does (or the Webots sample's "
            "- pi/2 on that).",
            measured={"legs_rad": np.round(cmd[k, 6:], 4).tolist(), "held": held,
                      "from_backward_rad": round(away, 4)},
            expected={"from_backward_rad": tol["park_angle_rad"]}), ("swim_legs",))

    # phase handed over to the walking legs at the switch back
    into_walk = matched.get(WALK)
    if into_walk is None:
        card.not_judged("phase_handover",
                        "No switch back to walking at the right elevation to look at the legs.",
                        switch_credit)
    else:
        _handover(ctx, card, rec, into_walk)


def _handover(ctx: TaskContext, card: Scorecard, rec: Recording, into_walk: Switch) -> None:
    """The legs carry on at the switch back to walking, whichever leg carries the phase.

    ``phase = target_angle[6]`` makes the walking phase start where the parked legs are;
    whatever the leg numbering, the leg whose target is ``phase`` itself then moves by
    one step of phase, the others by their constant gait offsets (less than a turn). A
    phase restarted elsewhere makes every leg jump by whole turns, which the motors,
    following the raw targets, spin to catch up.
    """
    tol = ctx.config.tolerances
    c = ctx.assignment.constants
    cmd = rec.commanded
    k = into_walk.row
    jumps = cmd[k, 6:] - cmd[k - 1, 6:]
    # one step of the controller's own phase (its walking legs' step after the switch),
    # so that a wrong frequency costs in the frequency parts only
    nominal = c.FREQUENCY * TWO_PI * float(rec.t[k] - rec.t[k - 1])
    after = np.abs(np.diff(cmd[k:min(k + 8, rec.n), 6:], axis=0))
    own = median(after) if after.size else nominal
    step = own if 0.0 < own < np.pi else nominal
    allowed = step + tol["handover_jump_rad"]
    carrier = int(np.argmin(np.abs(jumps)))
    carried = float(abs(jumps[carrier])) <= allowed
    whole_turns = [MOTOR_NAMES[6 + j] for j in range(4) if abs(jumps[j]) >= TWO_PI]
    card.metrics["handover_steps_rad"] = np.round(jumps, 4).tolist()
    card.metrics["handover_carrier"] = MOTOR_NAMES[6 + carrier]
    legs = ", ".join(f"{MOTOR_NAMES[6 + j]} {jumps[j]:+.2f}" for j in range(4))
    card.judge("phase_handover", carried and not whole_turns, Diagnostic(
        "no_phase_handover",
        f"At the switch back to walking (t = {into_walk.t:.2f} s) the leg targets jump "
        f"({legs} rad): no leg carries on from where it was parked (within one control step "
        f"of phase, {step:.3f} rad)"
        + (f", and {', '.join(whole_turns)} jump by a whole turn or more" if whole_turns else "")
        + ", so the leg motors spin to catch up. Keep phase = target_angle[6] in the given "
        "switch, so that the walking phase starts where the legs are.",
        measured={"steps_rad": np.round(jumps, 4).tolist()},
        expected={"smallest_step_max_rad": round(allowed, 4),
                  "largest_step_below_rad": round(TWO_PI, 4)}), ("walk_legs",))


def _switch_figure(run: ScenarioRun, modes: np.ndarray, expected_rows: np.ndarray) -> Figure:
    rec = run.recording
    assert rec is not None
    return Figure(
        title=f"{run.name}: GPS elevation and the mode switch",
        kind="timeseries",
        panels=[
            [Series("GPS elevation (scripted)", rec.t, rec.gps[:, 2], "other"),
             Series("switch to SWIM below", rec.t, np.full(rec.n, -TO_SWIM_BELOW_SURFACE),
                    "reference"),
             Series("switch to WALK above", rec.t, np.full(rec.n, -TO_WALK_BELOW_SURFACE),
                    "reference")],
            [Series("mode of your commands (1 = swim)", rec.t, modes.astype(float), "student"),
             Series("expected mode", rec.t, expected_rows.astype(float), "reference")],
            [Series("target_angle[6] (yours)", rec.t, rec.commanded[:, 6], "student")],
        ],
        panel_titles=["elevation (m)", "mode", "motor_leg_1 target (rad)"],
    )


#: returns to walk mode after reaching the water that make a robot "caught at the shore"
SHORE_RETURNS = 3
#: highest GPS elevation (m) of a robot still at the water's edge. Standing in the
#: shallows on legs pointing down, its feet under water, puts the head about 1 cm above
#: the surface (the handout's formulas from the course's start, under nudges of 0 and
#: 1e-12 to 1e-3 rad: at most 0.011 m; the reference in webots_world: 0.011 m);
#: standing on dry land the head is 0.040 m up or more.
SHORE_ELEVATION = 0.03


def _caught_at_shore(rec: Recording, k: int, swim_rows: np.ndarray,
                     tol: dict[str, float]) -> int | None:
    """How many times the GPS rule went back to walking after row ``k`` (the first in
    the water), if the robot is caught at the water's edge by legs parked pointing down;
    None if it is not.

    In Webots' leg frame the handout's ``phase - fmod(phase, 2*pi)`` (0 mod 2*pi) points
    the legs down: where the pool is shallower than the legs are long the robot stands
    on them, its head rises above WATER_LEVEL - 0.003, the GPS rule switches it back to
    walking, the walking legs carry it back up, and so on: a consequence of the
    handout's formula (graded, and accepted, by swim_legs), not of the swimming.
    """
    if not len(swim_rows):
        return None
    # (not the first row of each stretch in swim mode: it still holds the walking
    # commands, the controller seeing the GPS one step later)
    held = swim_rows[rec.mode[swim_rows - 1] == SWIM]
    legs = rec.commanded[held, 6:]
    down = len(held) > 0 and bool(np.all(circular_distance(legs, 0.0) <= tol["park_angle_rad"]))
    returns = int(np.sum((rec.mode[k:-1] == SWIM) & (rec.mode[k + 1:] == WALK)))
    at_edge = float(np.max(rec.gps[k:, 2])) <= SHORE_ELEVATION
    return returns if down and at_edge and returns >= SHORE_RETURNS else None


def _held_rows(run: ScenarioRun) -> np.ndarray:
    """Rows whose step the fixture drove with the body joints held straight (hold_body):
    by the GPS rule's mode as the step began (the row before's), as the world holds it."""
    rec = run.recording
    assert rec is not None
    hold = run.scenario.hold_body
    if hold == "always":
        return np.ones(rec.n, dtype=bool)
    if hold != "walking":
        return np.zeros(rec.n, dtype=bool)
    before = np.concatenate((rec.mode[:1], rec.mode[:-1]))
    return before == WALK


def _steps(n: int) -> str:
    return f"{n} control step" + ("" if n == 1 else "s")


def _steered(run: ScenarioRun, k: int, caught_at_shore: bool) -> np.ndarray:
    """Rows where where the robot went was its controller's steering: not while the
    fixture held its body straight (its eyes' offset then moves nothing), and, once it is
    caught at the shore (see :func:`_caught_at_shore`), not after it reached the water,
    where the switching back and forth moves it."""
    rec = run.recording
    assert rec is not None
    steered = ~_held_rows(run)
    if caught_at_shore:
        steered &= np.arange(rec.n) < k
    return steered


def _course(ctx: TaskContext, card: Scorecard, run: ScenarioRun) -> None:
    """webots_world: down the slope, into the water, swimming on, no contact."""
    tol = ctx.config.tolerances
    rec = run.recording
    assert rec is not None
    card.metrics["scenario"] = run.name
    card.metrics["hold_body"] = run.scenario.hold_body
    swim = rec.mode == SWIM
    dist_total = float(np.linalg.norm(rec.base_pos[-1, :2] - rec.base_pos[0, :2]))
    card.metrics["displacement_m"] = round(dist_total, 3)
    fig = path_figure(run)
    if fig is not None:
        card.figures.append(fig)
    reached = swim.any() and float(rec.t[int(np.argmax(swim))]) <= tol["reach_water_within_s"]
    after_water = ("mode_transition", "swims_on", "avoids_walls")
    if not reached:
        where = rec.base_pos[-1]
        card.judge("reached_water", False, Diagnostic(
            "never_reached_water" if dist_total >= 0.1 else "no_motion",
            f"The robot did not reach the water within {tol['reach_water_within_s']:g} s: it "
            f"ended at x = {where[0]:.2f}, y = {where[1]:.2f} m, "
            f"elevation {rec.gps[-1, 2]:+.3f} m, "
            f"{dist_total:.2f} m from its start. Walking must carry it down the slope.",
            measured={"final_position": np.round(where, 3).tolist(),
                      "displacement_m": round(dist_total, 3)},
            expected={"reach_water_within_s": tol["reach_water_within_s"]}), ("walk_legs",))
        for name in after_water:
            card.not_shown(name, (
                f"the robot never reached the water (it ended {dist_total:.2f} m from its "
                f"start, at elevation {rec.gps[-1, 2]:+.3f} m)."),
                ("walk_legs",), ("reached_water",))
        return
    card.check("reached_water", True)
    k = int(np.argmax(swim))
    t_water = float(rec.t[k])
    card.metrics["reached_water_s"] = round(t_water, 3)
    swimming = ("swim_body_wave",)
    after = np.arange(rec.n) > k
    swim_rows = np.nonzero(after & swim)[0]
    swim_time = float(np.sum(np.diff(rec.t)[swim_rows - 1])) if len(swim_rows) else 0.0
    left_water = float(rec.t[-1] - t_water) - swim_time
    card.metrics["swim_time_s"] = round(swim_time, 3)
    card.metrics["out_of_water_after_switch_s"] = round(left_water, 3)

    # switched: the commands while the GPS rule says swim form a travelling wave
    # (not the first row of a stretch in swim mode: the controller sees the GPS one step
    # later, so that row still holds its walking commands; it matters for a robot that
    # switches back and forth at the shore)
    settled = swim_rows[(rec.t[swim_rows] >= t_water + 1.0) & (rec.mode[swim_rows - 1] == SWIM)]
    lag_deg, amp = 0.0, 0.0
    if len(settled) > 16:
        wave = fit_body(rec.t[settled], rec.commanded[settled, :6])
        lag_deg = math.degrees(abs(wave.mean_lag))
        amp = float(wave.amplitudes.mean())
    ok_switch = lag_deg >= 20 and amp > 0.05
    card.metrics["lag_after_switch_deg"] = round(lag_deg, 1)
    bench_ok = card.components.get("switch_elevation", 0.0) >= 1.0
    if len(settled) <= 16:
        why = (f"it was in swim mode for only {swim_time:.1f} s after reaching the water (the "
               "GPS elevation rose back above WATER_LEVEL - 0.003): it did not stay in the water")
    elif bench_ok:
        why = (f"the mode switch works on the stand, but in the water the body commands are "
               f"not the swimming wave (neighbour lag {lag_deg:.0f} deg, amplitude {amp:.2f} "
               "rad): look at the swim_wall and swim_pool runs and the spine offset there")
    else:
        why = (f"the body commands in the water are not a swimming wave (neighbour lag "
               f"{lag_deg:.0f} deg), and the mode switch fails on the stand too: keep the given "
               "mode switch")
    shore = _caught_at_shore(rec, k, swim_rows, tol)
    at_shore = None if shore is None else (
        f"in swim mode the legs are held at 0 modulo 2*pi (the handout's phase - "
        f"fmod(phase, 2*pi)), which in Webots points them down, so in the shallows the robot "
        f"stands on them: its GPS elevation rose back above WATER_LEVEL - 0.003 {shore} times "
        f"after t = {t_water:.1f} s and it stayed at the water's edge, switching between "
        f"walking and swimming, as it does in Webots. Parked at the Webots sample's -pi/2 "
        f"(phase - fmod(phase, 2*pi) - pi/2) the legs point backward and it swims off")
    if shore is not None:
        card.metrics["returns_to_walk_at_shore"] = shore
    if at_shore is not None and not ok_switch:
        # a few rows at a time in swim mode: too little of the wave to fit; the bench
        # (swim_body_wave) judges the wave
        card.not_judged("mode_transition", f"'mode_transition' is not judged: {at_shore}; "
                        "swim_body_wave judges the swimming wave on the stand.",
                        ctx.earned(["swim_body_wave", *ctx.failed_prerequisites]))
    else:
        card.judge("mode_transition", ok_switch, Diagnostic(
            "no_mode_transition",
            f"In {run.name} the GPS elevation fell below WATER_LEVEL - 0.015 at t = "
            f"{t_water:.1f} s, but {why}.",
            measured={"lag_deg": round(lag_deg, 1), "swim_time_s": round(swim_time, 2)},
            expected={"min_lag_deg": 20}), swimming, ("switch_elevation",))

    last = int(swim_rows[-1]) if len(swim_rows) else k
    swim_dist = float(np.linalg.norm(rec.base_pos[last, :2] - rec.base_pos[k, :2]))
    card.metrics["swim_distance_m"] = round(swim_dist, 3)
    short_time = swim_time < tol["min_swim_s"]
    short_dist = swim_dist < tol["min_swim_distance_m"]
    if short_time:
        what = (f"after reaching the water at t = {t_water:.1f} s the robot was in swim mode "
                f"for only {swim_time:.1f} s (at least {tol['min_swim_s']:g} s expected): it "
                "came back out of the water"
                + (f" and spent {left_water:.1f} s out of it" if left_water > 0 else ""))
    else:
        what = (f"in {swim_time:.1f} s of swim mode after reaching the water the robot swam "
                f"only {swim_dist:.2f} m (at least {tol['min_swim_distance_m']:g} m expected)")
    if at_shore is not None and (short_time or short_dist):
        # (never more than a failed prerequisite earned: where it went decides the rest)
        card.not_judged("swims_on", f"'swims_on' is not judged: {at_shore}; swim_legs grades "
                        "the legs.", ctx.earned(["swim_legs", *ctx.failed_prerequisites]))
    else:
        card.judge("swims_on", not short_time and not short_dist, Diagnostic(
            "slow_swim", f"In {run.name}, {what}.",
            measured={"swim_distance_m": round(swim_dist, 3),
                      "swim_time_s": round(swim_time, 2)},
            expected={"min_swim_distance_m": tol["min_swim_distance_m"],
                      "min_swim_s": tol["min_swim_s"]}), swimming, ("mode_transition",))
    touching = rec.wall_contacts > 0
    excused = touching & ~_steered(run, k, at_shore is not None)
    contacts = int(np.sum(touching & ~excused))
    card.metrics["wall_contact_steps"] = contacts
    if int(np.sum(excused)):
        card.metrics["wall_contact_steps_not_steered"] = int(np.sum(excused))
    if not contacts and excused.any():
        when = float(rec.t[int(np.argmax(excused))])
        held = excused & _held_rows(run)
        reasons = []
        if held.any():
            reasons.append(f"while the fixture held its body straight (hold_body: "
                           f"{run.scenario.hold_body}; {_steps(int(held.sum()))}), so that its "
                           "eyes could not steer it")
        if (excused & ~held).any():
            reasons.append("while it stayed at the water's edge, switching between walking "
                           f"and swimming ({_steps(int((excused & ~held).sum()))}), where the "
                           "switching moves it")
        card.not_judged("avoids_walls", (
            f"'avoids_walls' is not judged: the robot touched a wall or island (first at "
            f"t = {when:.1f} s), but only {' and '.join(reasons)}; obstacle_avoidance judges "
            "the eyes."), ctx.earned(["obstacle_avoidance", *ctx.failed_prerequisites]))
        return
    first = float(rec.t[int(np.argmax(touching & ~excused))]) if contacts else None
    card.judge("avoids_walls", contacts <= tol["max_wall_contacts"], Diagnostic(
        "wall_contact",
        f"The robot touched an island or a wall ({contacts} control steps, first at "
        f"t = {first if first is None else round(first, 1)} s).",
        measured={"wall_contact_steps": contacts},
        expected={"max_wall_contact_steps": tol["max_wall_contacts"]}),
        (*swimming, "walk_legs", "obstacle_avoidance"))


DEFINITION = TaskDefinition(SPEC, DESCRIPTION, grade, codes=(
    "wrong_switch_elevation",
    "legs_not_parked",
    "no_phase_handover",
    "never_reached_water",
    "slow_swim",
    "wall_contact",
))
